#include "guarded_server.hpp"

#include <arpa/inet.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <string>

namespace fbsched::ops {
namespace {

using Clock = std::chrono::steady_clock;

int ms_until(Clock::time_point t) {
  const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(t - Clock::now()).count();
  return left <= 0 ? 0 : static_cast<int>(std::min<long long>(left, 1 << 30));
}

// poll() for one event until a deadline (EINTR resumed with the time left).
bool wait_for(socket_t sock, short events, Clock::time_point deadline) {
  for (;;) {
    pollfd p{sock, events, 0};
    const int rc = ::poll(&p, 1, ms_until(deadline));
    if (rc > 0) return (p.revents & (events | POLLHUP | POLLERR)) != 0;
    if (rc == 0) return false;
    if (errno != EINTR) return false;
  }
}

void address_of(socket_t sock, bool peer, std::string& ip, int& port) {
  sockaddr_storage a{};
  socklen_t n = sizeof(a);
  const int rc = peer ? getpeername(sock, reinterpret_cast<sockaddr*>(&a), &n)
                      : getsockname(sock, reinterpret_cast<sockaddr*>(&a), &n);
  ip.clear();
  port = 0;
  if (rc != 0) return;
  char buf[INET6_ADDRSTRLEN] = {0};
  if (a.ss_family == AF_INET) {
    const auto* s = reinterpret_cast<const sockaddr_in*>(&a);
    inet_ntop(AF_INET, &s->sin_addr, buf, sizeof(buf));
    port = ntohs(s->sin_port);
  } else if (a.ss_family == AF_INET6) {
    const auto* s = reinterpret_cast<const sockaddr_in6*>(&a);
    inet_ntop(AF_INET6, &s->sin6_addr, buf, sizeof(buf));
    port = ntohs(s->sin6_port);
  }
  ip = buf;
}

// A connection's stream: reads end at the request's deadline, writes at the write timeout.
class DeadlineStream : public httplib::Stream {
 public:
  DeadlineStream(socket_t sock, std::chrono::milliseconds write_timeout)
      : sock_(sock), write_timeout_(write_timeout) {}
  void set_read_deadline(Clock::time_point t) {
    deadline_ = t;
    expired_ = false;
  }
  bool expired() const { return expired_; }

  bool is_readable() const override { return wait_for(sock_, POLLIN, deadline_); }
  bool is_writable() const override { return wait_for(sock_, POLLOUT, Clock::now() + write_timeout_); }
  ssize_t read(char* ptr, size_t size) override {
    if (!wait_for(sock_, POLLIN, deadline_)) {
      expired_ = Clock::now() >= deadline_;
      return -1;
    }
    for (;;) {
      const ssize_t n = ::recv(sock_, ptr, size, 0);
      if (n >= 0 || errno != EINTR) return n;
    }
  }
  ssize_t write(const char* ptr, size_t size) override {
    if (!is_writable()) return -1;
    for (;;) {
      const ssize_t n = ::send(sock_, ptr, size, MSG_NOSIGNAL);
      if (n >= 0 || errno != EINTR) return n;
    }
  }
  void get_remote_ip_and_port(std::string& ip, int& port) const override {
    address_of(sock_, true, ip, port);
  }
  void get_local_ip_and_port(std::string& ip, int& port) const override {
    address_of(sock_, false, ip, port);
  }
  socket_t socket() const override { return sock_; }

 private:
  socket_t sock_;
  std::chrono::milliseconds write_timeout_;
  Clock::time_point deadline_ = Clock::now();
  bool expired_ = false;
};

}  // namespace

GuardedServer::GuardedServer(ConnectionLimits limits) : limits_(limits) {}

bool GuardedServer::process_and_close_socket(socket_t sock) {
  struct Count {
    std::atomic<int>& n;
    ~Count() { --n; }
  } count{active_};
  bool ok = true;
  if (++active_ > limits_.max_connections) {
    ++refused_;
    static constexpr char kBusy[] =
        "HTTP/1.1 503 Service Unavailable\r\nContent-Type: application/json\r\nConnection: close\r\n"
        "Retry-After: 1\r\nContent-Length: 68\r\n\r\n"
        "{\"error\":\"too many connections at once: the service is at its bound\"}";
    (void)::send(sock, kBusy, sizeof(kBusy) - 1, MSG_NOSIGNAL | MSG_DONTWAIT);
    ok = false;
  } else {
    DeadlineStream strm(sock, limits_.write_timeout);
    for (std::size_t served = 0; served < keep_alive_max_count_; ++served) {
      // Idle between requests (the first one included) up to idle_timeout; then the whole request must
      // arrive within request_timeout.
      if (svr_sock_ == INVALID_SOCKET || !wait_for(sock, POLLIN, Clock::now() + limits_.idle_timeout)) break;
      strm.set_read_deadline(Clock::now() + limits_.request_timeout);
      bool closed = false;
      const bool last = served + 1 == keep_alive_max_count_;
      ok = process_request(strm, last, closed, nullptr);
      if (strm.expired()) ++timed_out_;
      if (!ok || closed || strm.expired()) break;
    }
  }
  ::shutdown(sock, SHUT_RDWR);
  ::close(sock);
  return ok;
}

}  // namespace fbsched::ops
