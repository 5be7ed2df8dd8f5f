#pragma once
// Slow clients for the studio's tests (docs/studio.md, "Slow clients"):
// raw loopback connections that trickle a request and never finish it.
#include <arpa/inet.h>
#include <atomic>
#include <cerrno>
#include <chrono>
#include <functional>
#include <netinet/in.h>
#include <poll.h>
#include <string>
#include <sys/socket.h>
#include <thread>
#include <unistd.h>
#include <vector>

namespace handshape::testing {

/// A connected socket to 127.0.0.1:port, or -1 (after at most 2 s).
inline int connectTo(int port) {
  const int fd = socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in addr{};
  addr.sin_family = AF_INET;
  addr.sin_port = htons(static_cast<std::uint16_t>(port));
  addr.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  // Bounds connect() too (Linux): a full accept queue drops the handshake's
  // packets and a blocking connect would retry them for minutes.
  timeval timeout{2, 0};
  setsockopt(fd, SOL_SOCKET, SO_SNDTIMEO, &timeout, sizeof timeout);
  if (connect(fd, reinterpret_cast<sockaddr*>(&addr), sizeof addr) != 0) {
    close(fd);
    return -1;
  }
  return fd;
}

/// Everything the server sends on fd until it closes the connection (or 10 s
/// pass with nothing new); closes fd.
inline std::string readUntilClosed(int fd) {
  timeval timeout{10, 0};
  setsockopt(fd, SOL_SOCKET, SO_RCVTIMEO, &timeout, sizeof timeout);
  std::string reply;
  char buffer[1024];
  for (ssize_t n; (n = recv(fd, buffer, sizeof buffer, 0)) > 0;)
    reply.append(buffer, static_cast<std::size_t>(n));
  close(fd);
  return reply;
}

/// True if the server has closed (or reset) fd; drains what it sent.
inline bool closedByPeer(int fd) {
  pollfd p{fd, POLLIN, 0};
  if (poll(&p, 1, 0) <= 0) return false;
  char buffer[1024];
  const ssize_t n = recv(fd, buffer, sizeof buffer, MSG_DONTWAIT);
  return n == 0 || (n < 0 && errno != EAGAIN && errno != EWOULDBLOCK) ||
         (p.revents & (POLLHUP | POLLERR)) != 0;
}

/// `count` connections that each send the start of a request and then one
/// byte of a header every `interval`, never finishing it. A connection the
/// server closes is opened again at once, as an attacker would.
class Tricklers {
 public:
  // `port` is asked each time a connection is opened (a restarted server
  // may listen elsewhere).
  Tricklers(std::function<int()> port, int count, std::chrono::milliseconds interval)
      : port_(std::move(port)), fds_(static_cast<std::size_t>(count), -1) {
    for (int& fd : fds_) fd = open();
    thread_ = std::thread([this, interval] {
      while (!stop_) {
        for (int& fd : fds_) {
          if (fd < 0 || closedByPeer(fd) || send(fd, "a", 1, MSG_NOSIGNAL) != 1) {
            if (fd >= 0) close(fd);
            ++dropped_;
            fd = open();
          }
        }
        std::this_thread::sleep_for(interval);
      }
    });
  }
  Tricklers(const Tricklers&) = delete;
  Tricklers& operator=(const Tricklers&) = delete;
  ~Tricklers() {
    stop_ = true;
    thread_.join();
    for (int fd : fds_)
      if (fd >= 0) close(fd);
  }
  int dropped() const { return dropped_; }

 private:
  int open() const {
    const int fd = connectTo(port_());
    const std::string start = "GET /api/health HTTP/1.1\r\nHost: localhost\r\nX-Slow: ";
    if (fd >= 0) (void)send(fd, start.data(), start.size(), MSG_NOSIGNAL);
    return fd;
  }
  std::function<int()> port_;
  std::vector<int> fds_;
  std::atomic<bool> stop_{false};
  std::atomic<int> dropped_{0};
  std::thread thread_;
};

}  // namespace handshape::testing
