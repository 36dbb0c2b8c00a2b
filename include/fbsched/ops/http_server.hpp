#pragma once
// `fbsched serve`'s HTTP face (issue 15), on cpp-httplib (Debian libcpp-httplib-dev): JSON in and out,
// routes /v1/next, /v1/observed, /v1/too, /v1/prenight, /v1/status, /v1/health, /v1/explain/{visit}. Writes
// need the bearer token; bodies are size-limited; every bad request gets a 4xx with {"error": one line naming
// the field}; nothing a client sends reaches the service unparsed or unchecked.
#include <atomic>
#include <chrono>
#include <cstddef>
#include <memory>
#include <string>

#include "fbsched/ops/service.hpp"

namespace httplib {
class Server;
}

namespace fbsched::ops {

struct ServerOptions {
  std::string host = "127.0.0.1";
  int port = 8080;    // 0: any free port (see HttpServer::port)
  std::string token;  // "" : writes are refused
  std::size_t max_body_bytes = 64 * 1024;
  // Connections served at once (a keep-alive client holds one); beyond it a connection gets 503 at once.
  int threads = 256;
  // A whole request (line, headers, body) must arrive within this of its first byte (issue 23: slow
  // clients held threads for ever); a kept-alive connection may idle this long between requests.
  double request_timeout_s = 2.0, idle_timeout_s = 5.0;
  bool log = true;  // one line per request on stderr (never the token)
};

class GuardedServer;

class HttpServer {
 public:
  // Without a service: bind first (issue 23: a service that could not bind left an empty database behind),
  // then attach the service and serve.
  explicit HttpServer(ServerOptions options);
  HttpServer(Service& service, ServerOptions options);
  ~HttpServer();
  // Binds (throws Error naming the address when it cannot), then serves until stop().
  void bind();
  void attach(Service& service) { service_ = &service; }
  void serve();
  void stop();
  int port() const { return port_; }

 private:
  Service& service();
  Service* service_ = nullptr;
  ServerOptions o_;
  std::unique_ptr<GuardedServer> server_;
  int port_ = 0;
};

// "host:port" (host defaults to 127.0.0.1 when only ":port" or "port" is given).
void parse_listen(const std::string& text, std::string& host, int& port);
// One line of the request log (stderr, with ServerOptions::log): the UTC time to the millisecond, the
// request, its status and time, and what was answered (the decision, the visit stored, the event, or the
// error).
std::string request_log_line(std::chrono::system_clock::time_point when, const std::string& method,
                             const std::string& path, int status, double ms, const std::string& reply);

// The bearer token in a file: its first line, trimmed; an error when missing or empty.
std::string read_token_file(const std::string& path);

}  // namespace fbsched::ops
