#include "guarded_http.h"

#include <algorithm>
#include <arpa/inet.h>
#include <array>
#include <cerrno>
#include <condition_variable>
#include <cstring>
#include <deque>
#include <functional>
#include <mutex>
#include <netinet/in.h>
#include <poll.h>
#include <string>
#include <string_view>
#include <sys/socket.h>
#include <thread>
#include <unistd.h>
#include <vector>

namespace handshape::studio_detail {
namespace {

using Clock = std::chrono::steady_clock;
using std::chrono::milliseconds;

// Set on the accepting thread while it runs a connection the pool has no room
// for: the connection is answered 503 and closed without being read.
thread_local bool t_refuse = false;

// Set on a worker while it counts as working: from taking a connection until
// just before that connection's socket is closed (Pool::release), so a client
// that sends its next connection as soon as it sees the close never finds the
// worker still counted busy.
thread_local bool t_working = false;

// How often a waiting worker looks again at the deadlines and at whether
// others wait for it.
constexpr milliseconds kSlice{100};

void peerName(socket_t sock, bool local, std::string& ip, int& port) {
  sockaddr_storage addr{};
  socklen_t len = sizeof addr;
  auto* sa = reinterpret_cast<sockaddr*>(&addr);
  if ((local ? getsockname(sock, sa, &len) : getpeername(sock, sa, &len)) != 0) return;
  std::array<char, INET6_ADDRSTRLEN> text{};
  if (addr.ss_family == AF_INET) {
    const auto* in = reinterpret_cast<const sockaddr_in*>(&addr);
    inet_ntop(AF_INET, &in->sin_addr, text.data(), text.size());
    port = ntohs(in->sin_port);
  } else if (addr.ss_family == AF_INET6) {
    const auto* in = reinterpret_cast<const sockaddr_in6*>(&addr);
    inet_ntop(AF_INET6, &in->sin6_addr, text.data(), text.size());
    port = ntohs(in->sin6_port);
  }
  ip = text.data();
}

// Waits until `sock` is ready for `events` or `for_at_most` has passed.
bool ready(socket_t sock, short events, milliseconds for_at_most) {
  pollfd p{sock, events, 0};
  const int ms = static_cast<int>(std::max<milliseconds::rep>(0, for_at_most.count()));
  int r = 0;
  do {
    r = poll(&p, 1, ms);
  } while (r < 0 && errno == EINTR);
  return r > 0;
}

milliseconds until(Clock::time_point t, Clock::time_point now) {
  return std::chrono::duration_cast<milliseconds>(t - now);
}

// One connection, as cpp-httplib reads and writes it. Buffered: httplib
// reads the request line and headers one byte at a time.
class GuardedStream final : public httplib::Stream {
 public:
  GuardedStream(socket_t sock, const ConnectionLimits& limits, const std::atomic<bool>& busy,
                const std::atomic<socket_t>& listening)
      : sock_(sock),
        limits_(limits),
        busy_(busy),
        listening_(listening),
        picked_up_(Clock::now()) {}

  bool is_readable() const override {
    return begin_ < end_ || ready(sock_, POLLIN, limits_.io_timeout);
  }
  bool is_writable() const override { return ready(sock_, POLLOUT, limits_.io_timeout); }

  ssize_t read(char* ptr, size_t size) override {
    if (framing_ == Framing::NoBody) return 0;  // the end of this request
    if (begin_ == end_) {
      const ssize_t n = fill();
      if (n <= 0) return n;
    }
    std::size_t n = std::min(size, end_ - begin_);
    if (framing_ == Framing::Headers) n = scanHeaders(n);
    std::memcpy(ptr, buffer_.data() + begin_, n);
    begin_ += n;
    return static_cast<ssize_t>(n);
  }

  ssize_t write(const char* ptr, size_t size) override {
    const Clock::time_point start = Clock::now();
    if (!writing_) {
      writing_ = true;
      write_start_ = start;
    }
    for (;;) {
      const Clock::time_point now = Clock::now();
      const milliseconds left = std::min(until(write_start_ + limits_.response_timeout, now),
                                         until(start + limits_.io_timeout, now));
      if (left.count() <= 0) return -1;
      if (!ready(sock_, POLLOUT, std::min(left, kSlice))) continue;
      const ssize_t n = send(sock_, ptr, size, MSG_NOSIGNAL);
      if (n >= 0) return n;
      if (errno != EINTR && errno != EAGAIN && errno != EWOULDBLOCK) return -1;
    }
  }

  void get_remote_ip_and_port(std::string& ip, int& port) const override {
    peerName(sock_, false, ip, port);
  }
  void get_local_ip_and_port(std::string& ip, int& port) const override {
    peerName(sock_, true, ip, port);
  }
  socket_t socket() const override { return sock_; }

  // Waits for the next request to start. False: close the connection (the
  // server stops, the client stays idle past the keep-alive timeout, or
  // others wait for this worker).
  bool awaitRequest() {
    const Clock::time_point start = Clock::now();
    // The first request's time starts when a worker takes the connection.
    request_start_ = served_ == 0 ? picked_up_ : start;
    if (begin_ < end_) return true;  // pipelined
    const milliseconds grace = served_ == 0 ? limits_.busy_grace : milliseconds(0);
    for (;;) {
      if (listening_ == INVALID_SOCKET) return false;  // the server stops
      const Clock::time_point now = Clock::now();
      if (busy_ && now - request_start_ >= grace) return false;
      const milliseconds left = until(start + limits_.keep_alive_timeout, now);
      if (left.count() <= 0) return false;
      if (ready(sock_, POLLIN, std::min(left, kSlice))) return true;
    }
  }

  void beginRequest() {
    framing_ = Framing::Headers;
    line_.clear();
    seen_line_ = false;
    has_length_ = false;
    writing_ = false;
  }
  void endRequest() { ++served_; }
  // A request came too slowly: httplib may have answered 400, but the
  // connection is not worth keeping.
  bool timedOut() const { return timed_out_; }

 private:
  enum class Framing { Headers, Body, NoBody };

  // Reads more bytes into the (empty) buffer: > 0 bytes read, 0 the client
  // closed, -1 a deadline passed or the socket failed.
  ssize_t fill() {
    begin_ = end_ = 0;
    const Clock::time_point start = Clock::now();
    for (;;) {
      if (listening_ == INVALID_SOCKET) return -1;  // the server stops
      const Clock::time_point now = Clock::now();
      Clock::time_point deadline = request_start_ + limits_.request_timeout;
      if (busy_) deadline = std::min(deadline, request_start_ + limits_.busy_grace);
      const milliseconds left =
          std::min(until(deadline, now), until(start + limits_.io_timeout, now));
      if (left.count() <= 0) {
        timed_out_ = true;
        return -1;
      }
      if (!ready(sock_, POLLIN, std::min(left, kSlice))) continue;
      const ssize_t n = recv(sock_, buffer_.data(), buffer_.size(), 0);
      if (n >= 0) {
        end_ = static_cast<std::size_t>(n);
        return n;
      }
      if (errno != EINTR && errno != EAGAIN && errno != EWOULDBLOCK) return -1;
    }
  }

  // Of the next n buffered bytes, how many belong to the header section; notes
  // whether it names a body length and, at its end, whether a body follows.
  std::size_t scanHeaders(std::size_t n) {
    for (std::size_t i = 0; i < n; ++i) {
      const char c = buffer_[begin_ + i];
      if (c != '\n') {
        // Only a line's start matters (the header's name).
        if (c != '\r' && line_.size() < 32)
          line_.push_back(static_cast<char>(c >= 'A' && c <= 'Z' ? c - 'A' + 'a' : c));
        continue;
      }
      if (line_.empty() && seen_line_) {
        framing_ = has_length_ ? Framing::Body : Framing::NoBody;
        return i + 1;
      }
      const std::string_view line(line_);
      has_length_ = has_length_ || line.starts_with("content-length:") ||
                    line.starts_with("transfer-encoding:");
      seen_line_ = seen_line_ || !line.empty();
      line_.clear();
    }
    return n;
  }

  socket_t sock_;
  const ConnectionLimits& limits_;
  const std::atomic<bool>& busy_;
  const std::atomic<socket_t>& listening_;
  Clock::time_point picked_up_;
  Clock::time_point request_start_;
  Clock::time_point write_start_;
  bool writing_ = false;
  std::size_t served_ = 0;
  std::array<char, 4096> buffer_{};
  std::size_t begin_ = 0, end_ = 0;
  Framing framing_ = Framing::Headers;
  std::string line_;
  bool seen_line_ = false;  // the request line (blank lines before it are skipped)
  bool has_length_ = false;
  bool timed_out_ = false;
};

void closeSocket(socket_t sock) {
  shutdown(sock, SHUT_RDWR);
  close(sock);
}

}  // namespace

// Workers and a bounded queue of the connections waiting for one. Unlike
// httplib's ThreadPool it tells the connections when others wait (busy_),
// and refuses connections beyond max_waiting instead of queueing them all.
class GuardedServer::Pool final : public httplib::TaskQueue {
 public:
  explicit Pool(GuardedServer& server)
      : server_(server), workers_(std::max<std::size_t>(1, server.limits_.threads)) {
    for (std::size_t i = 0; i < workers_; ++i) threads_.emplace_back([this] { work(); });
  }
  Pool(const Pool&) = delete;
  Pool& operator=(const Pool&) = delete;
  ~Pool() override { shutdown(); }

  void enqueue(std::function<void()> fn) override {
    {
      std::lock_guard lock(mutex_);
      // Queued jobs that idle workers are about to take are not waiting for
      // a worker: without them in the sum, a burst of connections arriving
      // before the idle workers wake would be refused while workers are free.
      const std::size_t idle = workers_ - std::min(working_, workers_);
      if (jobs_.size() < server_.limits_.max_waiting + idle) {
        jobs_.push_back(std::move(fn));
        update();
        wake_.notify_one();
        return;
      }
    }
    // No room: fn() runs here, on the accepting thread, and only answers 503.
    t_refuse = true;
    fn();
    t_refuse = false;
  }

  /// The connection this worker serves is about to be closed: the worker is
  /// free from now on, though it still has to return from the job.
  void release() {
    if (!t_working) return;
    std::lock_guard lock(mutex_);
    t_working = false;
    --working_;
    update();
  }

  void shutdown() override {
    {
      std::lock_guard lock(mutex_);
      stopping_ = true;
    }
    wake_.notify_all();
    for (std::thread& t : threads_)
      if (t.joinable()) t.join();
  }

 private:
  void work() {
    for (;;) {
      std::function<void()> fn;
      {
        std::unique_lock lock(mutex_);
        wake_.wait(lock, [this] { return stopping_ || !jobs_.empty(); });
        if (jobs_.empty()) return;  // stopping, and every accepted connection served
        fn = std::move(jobs_.front());
        jobs_.pop_front();
        ++working_;
        t_working = true;
        update();
      }
      fn();
      release();  // when the job did not release it itself
    }
  }
  // Under mutex_.
  void update() { server_.busy_ = !jobs_.empty() && working_ >= workers_; }

  GuardedServer& server_;
  const std::size_t workers_;
  std::vector<std::thread> threads_;
  std::mutex mutex_;
  std::condition_variable wake_;
  std::deque<std::function<void()>> jobs_;
  std::size_t working_ = 0;
  bool stopping_ = false;
};

GuardedServer::GuardedServer(ConnectionLimits limits) : limits_(limits) {
  new_task_queue = [this] {
    pool_ = new Pool(*this);
    return pool_;
  };
}

bool GuardedServer::process_and_close_socket(socket_t sock) {
  if (t_refuse) {
    static constexpr std::string_view kBody =
        R"({"error":"the studio is busy: too many connections wait; try again"})";
    const std::string reply =
        "HTTP/1.1 503 Service Unavailable\r\nContent-Type: application/json; "
        "charset=utf-8\r\nRetry-After: 1\r\nConnection: close\r\nContent-Length: " +
        std::to_string(kBody.size()) + "\r\n\r\n" + std::string(kBody);
    (void)send(sock, reply.data(), reply.size(), MSG_NOSIGNAL | MSG_DONTWAIT);
    closeSocket(sock);
    return false;
  }
  GuardedStream stream(sock, limits_, busy_, svr_sock_);
  bool ok = false;
  for (std::size_t left = std::max<std::size_t>(1, limits_.keep_alive_max_requests);
       left > 0 && stream.awaitRequest(); --left) {
    stream.beginRequest();
    bool closed = false;
    ok = process_request(stream, left == 1, closed, nullptr);
    stream.endRequest();
    if (!ok || closed || stream.timedOut()) break;
  }
  if (pool_ != nullptr) pool_->release();
  closeSocket(sock);
  return ok;
}

}  // namespace handshape::studio_detail
