#include "fbsched/ops/http_server.hpp"

#include <fmt/format.h>
#include <httplib.h>
#include <sys/socket.h>

#include <chrono>
#include <cstdio>
#include <fstream>

#include "fbsched/ops/request.hpp"
#include "guarded_server.hpp"

namespace fbsched::ops {
namespace {

using nlohmann::json;

void reply(httplib::Response& res, int status, const json& body) {
  res.status = status;
  res.set_content(body.dump(-1, ' ', false, json::error_handler_t::replace) + "\n", "application/json");
}

void error(httplib::Response& res, int status, const std::string& message) {
  reply(res, status, {{"error", message}});
}

// Equal without an early exit, so a wrong token's timing says nothing about the right one.
bool same(const std::string& a, const std::string& b) {
  unsigned char d = a.size() == b.size() ? 0 : 1;
  for (std::size_t i = 0; i < a.size(); ++i)
    d |= static_cast<unsigned char>(a[i] ^ (i < b.size() ? b[i] : 0));
  return d == 0;
}

}  // namespace

void parse_listen(const std::string& text, std::string& host, int& port) {
  const std::size_t colon = text.rfind(':');
  const std::string h = colon == std::string::npos ? "" : text.substr(0, colon);
  const std::string p = colon == std::string::npos ? text : text.substr(colon + 1);
  int v = -1;
  try {
    std::size_t used = 0;
    v = std::stoi(p, &used);
    if (used != p.size()) v = -1;
  } catch (const std::exception&) {
    v = -1;
  }
  if (v < 0 || v > 65535)
    throw Error(fmt::format("--listen {}: expected host:port with a port 0-65535", text));
  host = h.empty() ? "127.0.0.1" : h;
  port = v;
}

std::string read_token_file(const std::string& path) {
  std::ifstream f(path);
  if (!f) throw Error(fmt::format("--token-file {}: cannot be read", path));
  std::string line;
  std::getline(f, line);
  const auto b = line.find_first_not_of(" \t\r");
  const auto e = line.find_last_not_of(" \t\r");
  const std::string token = b == std::string::npos ? "" : line.substr(b, e - b + 1);
  if (token.size() < 8)
    throw Error(fmt::format("--token-file {}: the token must be 8 characters or more", path));
  return token;
}

namespace {
ConnectionLimits limits_of(const ServerOptions& o) {
  if (!(o.request_timeout_s > 0.0 && o.request_timeout_s <= 3600.0 && o.idle_timeout_s > 0.0 &&
        o.idle_timeout_s <= 3600.0))
    throw Error("the service's request and idle timeouts must be in (0, 3600] s");
  if (o.threads < 1 || o.threads > 4096)
    throw Error(fmt::format("--threads {} is out of range [1, 4096]", o.threads));
  ConnectionLimits l;
  l.max_connections = o.threads;
  l.request_timeout = std::chrono::milliseconds(static_cast<long>(o.request_timeout_s * 1000.0));
  l.idle_timeout = std::chrono::milliseconds(static_cast<long>(o.idle_timeout_s * 1000.0));
  return l;
}
}  // namespace

HttpServer::HttpServer(Service& service, ServerOptions options) : HttpServer(std::move(options)) {
  service_ = &service;
}

Service& HttpServer::service() {
  if (!service_) throw Error("the service is not attached yet");
  return *service_;
}

HttpServer::HttpServer(ServerOptions options)
    : o_(std::move(options)), server_(std::make_unique<GuardedServer>(limits_of(o_))) {
  httplib::Server& s = *server_;
  s.set_payload_max_length(o_.max_body_bytes);
  s.set_tcp_nodelay(true);  // a request and its answer are one small write each: no Nagle delay
  s.set_keep_alive_max_count(100000);
  // Threads beyond the bound answer "503, at the bound" at once instead of queueing connections.
  const int threads = o_.threads + 16;
  s.new_task_queue = [threads] { return new httplib::ThreadPool(static_cast<std::size_t>(threads)); };

  // Every handler: parse, call, and turn every failure into a one-line JSON error.
  auto handle = [this](auto&& f) {
    return [this, f](const httplib::Request& req, httplib::Response& res) {
      const auto t0 = std::chrono::steady_clock::now();
      try {
        f(req, res);
      } catch (const RequestError& e) {
        error(res, e.status(), e.what());
      } catch (const Error& e) {
        error(res, 500, e.what());
      } catch (const std::exception& e) {
        error(res, 500, fmt::format("internal error: {}", e.what()));
      }
      if (o_.log)
        std::fprintf(
            stderr, "%s %s %d %.2f ms\n", req.method.c_str(), req.path.c_str(), res.status,
            std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
    };
  };
  auto body = [](const httplib::Request& req) { return parse_body(req.body); };
  auto authorised = [this](const httplib::Request& req) {
    if (o_.token.empty())
      throw RequestError(403, "writes are disabled: the service was started without --token-file");
    const std::string h = req.get_header_value("Authorization");
    if (h.empty()) throw RequestError(401, "missing bearer token (header Authorization: Bearer TOKEN)");
    if (h.rfind("Bearer ", 0) != 0 || !same(h.substr(7), o_.token))
      throw RequestError(403, "wrong bearer token");
  };

  s.Post("/v1/next", handle([this, body](const httplib::Request& req, httplib::Response& res) {
           reply(res, 200, service().next(body(req)));
         }));
  s.Post("/v1/observed",
         handle([this, body, authorised](const httplib::Request& req, httplib::Response& res) {
           authorised(req);
           reply(res, 200, service().observed(body(req)));
         }));
  s.Get("/v1/status", handle([this](const httplib::Request&, httplib::Response& res) {
          reply(res, 200, service().status());
        }));
  s.Get("/v1/health", handle([](const httplib::Request&, httplib::Response& res) {
          reply(res, 200, {{"ok", true}});
        }));
  s.Get(R"(/v1/explain/(-?\d{1,18}))", handle([this](const httplib::Request& req, httplib::Response& res) {
          reply(res, 200, service().explain(std::stoll(req.matches[1].str())));
        }));
  // What no route took: a JSON error (and for an oversized body, the limit).
  s.set_error_handler([this](const httplib::Request& req, httplib::Response& res) {
    if (!res.body.empty()) return;
    // cpp-httplib 0.11 answers a chunked body of any size with 413: said as it is (a 9 KB chunked body was
    // told it was over the 64 KB limit).
    if (res.status == 413 && req.get_header_value("Transfer-Encoding").find("chunked") != std::string::npos)
      error(res, 411,
            fmt::format("chunked request bodies are not accepted: send the body with a "
                        "Content-Length (up to {} bytes)",
                        o_.max_body_bytes));
    else if (res.status == 413)
      error(res, 413,
            fmt::format("request body of {} bytes is over the limit of {} bytes",
                        req.get_header_value("Content-Length"), o_.max_body_bytes));
    else if (res.status == 400)
      error(res, 400, "malformed HTTP request (a request line or header over 8 KB, or not HTTP/1.1)");
    else if (res.status == 404)
      error(res, 404, fmt::format("no such endpoint: {} {}", req.method, req.path));
    else
      error(res, res.status, fmt::format("HTTP {}", res.status));
  });
}

HttpServer::~HttpServer() = default;

void HttpServer::bind() {
  httplib::Server& s = *server_;
  // Debian's cpp-httplib is built with a listen backlog of 5: 64 clients connecting at once overflowed it and
  // the kernel dropped their SYNs, which cost them a 1 s retransmission. The socket is kept here so that the
  // backlog can be raised after the bind (listen() on a listening socket updates it).
  int fd = -1;
  s.set_socket_options([&fd](socket_t sock) {
    int yes = 1;
    setsockopt(sock, SOL_SOCKET, SO_REUSEADDR, &yes, sizeof(yes));
    fd = sock;
  });
  if (o_.port == 0) {
    port_ = s.bind_to_any_port(o_.host.c_str());
    if (port_ < 0) throw Error(fmt::format("cannot listen on {}: no free port", o_.host));
  } else {
    if (!s.bind_to_port(o_.host.c_str(), o_.port))
      throw Error(fmt::format("cannot listen on {}:{} (in use, or not an address of this machine)", o_.host,
                              o_.port));
    port_ = o_.port;
  }
  if (fd >= 0) ::listen(fd, 256);
}

void HttpServer::serve() {
  server_->listen_after_bind();
}

void HttpServer::stop() {
  server_->stop();
}

}  // namespace fbsched::ops
