#pragma once
// cpp-httplib's server with connections that cannot stall the service (issue 23). Debian's cpp-httplib 0.11
// serves one connection per pool thread and times out each read, not a request: a client trickling one
// byte every 2 s held a thread for ever, and 100 of them left /v1/next unanswered for over 20 s. This server
// runs each connection's keep-alive loop itself (over httplib's own request parser) with
//  - a deadline for a whole request: its line, headers and body must arrive within request_timeout of its
//    first byte, or the connection is closed;
//  - a bound on connections served at once: over it, a new connection gets 503 and is closed at once (the
//    pool has threads beyond the bound for exactly that, so an answer never waits behind slow clients).
#include <httplib.h>

#include <atomic>
#include <chrono>

namespace fbsched::ops {

struct ConnectionLimits {
  int max_connections = 256;
  std::chrono::milliseconds request_timeout{2000};  // first byte to last of one request
  std::chrono::milliseconds idle_timeout{5000};     // between requests on a kept-alive connection
  std::chrono::milliseconds write_timeout{5000};    // per write of an answer
};

class GuardedServer : public httplib::Server {
 public:
  explicit GuardedServer(ConnectionLimits limits);
  int active_connections() const { return active_.load(); }
  long refused_connections() const { return refused_.load(); }
  long timed_out_requests() const { return timed_out_.load(); }

 private:
  bool process_and_close_socket(socket_t sock) override;
  ConnectionLimits limits_;
  std::atomic<int> active_{0};
  std::atomic<long> refused_{0}, timed_out_{0};
};

}  // namespace fbsched::ops
