#pragma once
// The studio's HTTP server: cpp-httplib's Server with its own connection
// handling, so that slow clients cannot hold every worker (docs/studio.md,
// "Slow clients").
//
// cpp-httplib 0.11 (Debian 12) bounds each read and write separately: a
// client that sends a byte every second never times out, and a few dozen of
// them take every worker while the connections behind them wait in an
// unbounded queue. GuardedServer serves each connection itself (through the
// Server's protected process_request, with its own Stream) and adds:
//   - a deadline for the whole request (line, headers, body) from its start;
//   - while connections wait for a worker: idle keep-alive connections are
//     closed, and a request still arriving after a short grace is dropped;
//   - a bound on the connections waiting for a worker, beyond which a new
//     connection gets 503 at once;
//   - a request without Content-Length or Transfer-Encoding has no body
//     (RFC 9112 section 6.3, rule 7); cpp-httplib 0.11 would read such a POST
//     until the client closes the connection.

#include <atomic>
#include <chrono>
#include <cstddef>
#include <httplib.h>

namespace handshape::studio_detail {

/// How connections are served. Durations in milliseconds.
struct ConnectionLimits {
  std::size_t threads = 32;       ///< workers; each serves one connection at a time
  std::size_t max_waiting = 128;  ///< connections waiting for a worker; beyond: 503
  std::chrono::milliseconds request_timeout{10'000};  ///< a whole request must arrive in this
  /// While connections wait for a worker, a request still arriving after
  /// this long (and a connection idle between requests) is dropped.
  std::chrono::milliseconds busy_grace{1'000};
  std::chrono::milliseconds io_timeout{5'000};          ///< no progress on a read or write
  std::chrono::milliseconds keep_alive_timeout{2'000};  ///< idle wait for the next request
  std::chrono::milliseconds response_timeout{60'000};   ///< writing one response
  std::size_t keep_alive_max_requests = 100;            ///< requests per connection
};

class GuardedServer : public httplib::Server {
 public:
  explicit GuardedServer(ConnectionLimits limits);

 private:
  class Pool;
  // httplib calls this (virtual, private in the base) on a worker for every
  // accepted connection; this one does not call the base's.
  bool process_and_close_socket(socket_t sock) override;

  ConnectionLimits limits_;
  // True while a connection waits for a worker and none is free.
  std::atomic<bool> busy_{false};
  // The worker pool httplib made through new_task_queue (it owns it).
  Pool* pool_ = nullptr;
};

}  // namespace handshape::studio_detail
