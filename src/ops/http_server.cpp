#include "fbsched/ops/http_server.hpp"

#include <fmt/format.h>
#include <httplib.h>
#include <sys/socket.h>

#include <chrono>
#include <cstdio>
#include <ctime>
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

std::string request_log_line(std::chrono::system_clock::time_point when, const std::string& method,
                             const std::string& path, int status, double ms, const std::string& reply) {
  const std::time_t t = std::chrono::system_clock::to_time_t(when);
  std::tm utc{};
  gmtime_r(&t, &utc);
  const long millis =
      std::chrono::duration_cast<std::chrono::milliseconds>(when.time_since_epoch()).count() % 1000;
  std::string line = fmt::format("{:04d}-{:02d}-{:02d}T{:02d}:{:02d}:{:02d}.{:03d}Z {} {} {} {:.2f} ms",
                                 utc.tm_year + 1900, utc.tm_mon + 1, utc.tm_mday, utc.tm_hour, utc.tm_min,
                                 utc.tm_sec, millis, method, path, status, ms);
  // What was answered, in a few words: the decision, the stored visit, the event, or the error.
  const nlohmann::json j = nlohmann::json::parse(reply, nullptr, false);
  if (j.is_discarded() || !j.is_object()) return line;
  if (status >= 400 && j.contains("error") && j["error"].is_string())
    return line + ": " + j["error"].get<std::string>().substr(0, 200);
  if (path == "/v1/next" && j.contains("visit")) {
    const nlohmann::json& v = j["visit"];
    if (v.is_null())
      return line + ": no visit (" +
             (j.contains("reason") && j["reason"].is_string() ? j["reason"].get<std::string>().substr(0, 120)
                                                              : std::string()) +
             ")";
    return line + fmt::format(": {} {} at ({:.4f}, {:.4f}){}", v.value("kind", std::string()),
                              v.value("band", std::string()), v.value("fieldRA", 0.0),
                              v.value("fieldDec", 0.0),
                              v.value("target_name", std::string()).empty()
                                  ? std::string()
                                  : " " + v.value("target_name", std::string()));
  }
  if (path == "/v1/observed" && j.contains("observationId"))
    return line + fmt::format(": visit {} {}", j["observationId"].dump(),
                              j.value("stored", false) ? "stored" : "already stored");
  if (path == "/v1/too" && j.contains("id"))
    return line + fmt::format(": event {} {} ({})", j.value("id", std::string()),
                              j.value("stored", false) ? "stored" : "already stored",
                              j.value("outlook", std::string()));
  return line;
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
      if (o_.log) {
        const std::string line = request_log_line(
            std::chrono::system_clock::now(), req.method, req.path, res.status,
            std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count(),
            res.body);
        std::fprintf(stderr, "%s\n", line.c_str());
      }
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
  s.Post("/v1/too", handle([this, body, authorised](const httplib::Request& req, httplib::Response& res) {
           authorised(req);
           reply(res, 200, service().too(body(req)));
         }));
  s.Get("/v1/prenight", handle([this](const httplib::Request& req, httplib::Response& res) {
          if (!req.has_param("night"))
            throw RequestError(400, "missing parameter 'night' (a night index or a date, e.g. 2026-01-15)");
          const std::string night = req.get_param_value("night");
          int realisations = 8;
          if (req.has_param("realisations")) {
            const std::string r = req.get_param_value("realisations");
            if (r.empty() || r.size() > 3 || r.find_first_not_of("0123456789") != std::string::npos)
              throw RequestError(422, fmt::format("field 'realisations': '{:.10}' is not a count", r));
            realisations = std::stoi(r);
          }
          reply(res, 200, service().prenight(night, realisations));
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
