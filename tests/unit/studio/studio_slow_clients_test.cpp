// The studio under slow clients, over real sockets: connections that trickle
// their request a byte at a time must not keep others from being answered
// (docs/studio.md, "Slow clients"), and a body's end is where HTTP says it is.
#include "handshape/studio/studio_server.h"

#include <gtest/gtest.h>

#include "support/slow_clients.h"
#include "support/temp_dir.h"
#include <arpa/inet.h>
#include <atomic>
#include <cerrno>
#include <chrono>
#include <cstdio>
#include <httplib.h>
#include <netinet/in.h>
#include <poll.h>
#include <string>
#include <sys/socket.h>
#include <thread>
#include <unistd.h>
#include <vector>

namespace handshape {
namespace {

using nlohmann::json;
using testing::closedByPeer;
using testing::connectTo;
using testing::readUntilClosed;
using testing::TempDir;
using testing::Tricklers;

class StudioSlowClients : public ::testing::Test {
 protected:
  void start(StudioSettings settings = {}) {
    LexiconResult<Lexicon> l = Lexicon::open({.path = dir_.file("lex.sqlite")});
    ASSERT_TRUE(l.ok()) << l.error();
    lexicon_ = std::make_unique<Lexicon>(std::move(l).value());
    settings.port = 0;
    server_ = std::make_unique<StudioServer>(*lexicon_, settings);
    ASSERT_TRUE(server_->start().ok());
  }
  // GET /api/health from a fresh client that gives up after `patience`.
  int health(std::chrono::seconds patience) const {
    httplib::Client c("127.0.0.1", server_->port());
    c.set_connection_timeout(patience);
    c.set_read_timeout(patience);
    c.set_write_timeout(patience);
    httplib::Result r = c.Get("/api/health");
    return r ? r->status : -1;
  }

  TempDir dir_;
  std::unique_ptr<Lexicon> lexicon_;
  std::unique_ptr<StudioServer> server_;
};

// Twice as many tricklers as workers (32), each sending a byte every 200 ms,
// which no per-read timeout ever ends: a fresh client is still answered, and
// long before the 10 s request deadline (while it waits, tricklers past the
// 1 s grace are dropped). On cpp-httplib's own connection handling the
// health check waited for ever.
TEST_F(StudioSlowClients, TricklersDoNotKeepOthersWaiting) {
  start();
  Tricklers tricklers([port = server_->port()] { return port; }, 64,
                      std::chrono::milliseconds(200));
  std::this_thread::sleep_for(std::chrono::seconds(1));  // every worker taken
  for (int i = 0; i < 3; ++i) EXPECT_EQ(health(std::chrono::seconds(6)), 200) << "check " << i;
  EXPECT_GT(tricklers.dropped(), 0);
}

// With nobody waiting, a trickler is dropped when its request deadline passes.
TEST_F(StudioSlowClients, ARequestMustArriveWithinItsDeadline) {
  StudioSettings s;
  s.request_timeout_seconds = 1;
  start(s);
  const int fd = connectTo(server_->port());
  ASSERT_GE(fd, 0);
  const std::string start = "GET /api/health HTTP/1.1\r\nHost: localhost\r\nX-Slow: ";
  ASSERT_EQ(send(fd, start.data(), start.size(), MSG_NOSIGNAL), static_cast<ssize_t>(start.size()));
  bool dropped = false;
  // Up to 20 s of a byte every 200 ms: far past the 1 s deadline.
  for (int i = 0; i < 100 && !dropped; ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
    dropped = closedByPeer(fd) || send(fd, "a", 1, MSG_NOSIGNAL) != 1;
  }
  close(fd);
  EXPECT_TRUE(dropped);
  EXPECT_EQ(health(std::chrono::seconds(10)), 200);
}

// A request that trickles but arrives within its deadline is answered: only
// requests that outlast it, or the grace while others wait, are dropped.
TEST_F(StudioSlowClients, ASlowRequestWithinItsDeadlineIsAnswered) {
  start();
  const int fd = connectTo(server_->port());
  ASSERT_GE(fd, 0);
  const std::string request = "GET /api/health HTTP/1.1\r\nHost: localhost\r\n\r\n";
  for (char c : request) {
    ASSERT_EQ(send(fd, &c, 1, MSG_NOSIGNAL), 1);
    std::this_thread::sleep_for(std::chrono::milliseconds(40));  // ~1.8 s in all
  }
  timeval timeout{10, 0};
  setsockopt(fd, SOL_SOCKET, SO_RCVTIMEO, &timeout, sizeof timeout);
  char buffer[256];
  const ssize_t n = recv(fd, buffer, sizeof buffer, 0);
  close(fd);
  ASSERT_GT(n, 0);
  EXPECT_TRUE(std::string(buffer, static_cast<std::size_t>(n)).starts_with("HTTP/1.1 200"));
}

// Beyond the connections allowed to wait for a worker, a new one gets 503 at
// once rather than joining an ever longer queue.
TEST_F(StudioSlowClients, ConnectionsBeyondTheWaitingBoundGet503) {
  StudioSettings s;
  s.threads = 2;
  s.max_waiting_connections = 2;
  s.busy_grace_ms = 60'000;  // keep the holders while this test looks
  s.request_timeout_seconds = 60;
  start(s);
  std::vector<int> holders;
  for (int i = 0; i < 4; ++i) {  // two on the workers, two waiting
    holders.push_back(connectTo(server_->port()));
    ASSERT_GE(holders.back(), 0);
    ASSERT_EQ(send(holders.back(), "GET", 3, MSG_NOSIGNAL), 3);
  }
  const int fd = connectTo(server_->port());
  ASSERT_GE(fd, 0);
  const std::string reply = readUntilClosed(fd);
  for (int h : holders) close(h);
  EXPECT_TRUE(reply.starts_with("HTTP/1.1 503")) << reply;
  const auto body = reply.find("\r\n\r\n");
  ASSERT_NE(body, std::string::npos);
  EXPECT_NE(json::parse(reply.substr(body + 4), nullptr, false).value("error", "").find("busy"),
            std::string::npos)
      << reply;
}

// The bound counts connections waiting for a worker, not those an idle
// worker is about to take: with no connection allowed to wait, each still
// reaches a free worker (a burst arriving before the idle workers wake was
// once refused with 503 while workers were free).
TEST_F(StudioSlowClients, ConnectionsForIdleWorkersAreNeverRefused) {
  StudioSettings s;
  s.threads = 2;
  s.max_waiting_connections = 0;
  start(s);
  for (int i = 0; i < 20; ++i) {
    const int fd = connectTo(server_->port());
    ASSERT_GE(fd, 0);
    const std::string request =
        "GET /api/health HTTP/1.1\r\nHost: localhost\r\nConnection: close\r\n\r\n";
    ASSERT_EQ(send(fd, request.data(), request.size(), MSG_NOSIGNAL),
              static_cast<ssize_t>(request.size()));
    const std::string reply = readUntilClosed(fd);
    EXPECT_TRUE(reply.starts_with("HTTP/1.1 200")) << "connection " << i << ": " << reply;
  }
}

// Reads replies from fd until `count` complete ones (by Content-Length) or
// the connection ends.
std::vector<std::string> readReplies(int fd, std::size_t count) {
  timeval timeout{10, 0};
  setsockopt(fd, SOL_SOCKET, SO_RCVTIMEO, &timeout, sizeof timeout);
  std::string data;
  std::vector<std::string> replies;
  char buffer[4096];
  while (replies.size() < count) {
    const auto end = data.find("\r\n\r\n");
    const auto length = data.find("Content-Length: ");
    if (end != std::string::npos && length != std::string::npos && length < end) {
      const std::size_t size = end + 4 + std::stoul(data.substr(length + 16));
      if (data.size() >= size) {
        replies.push_back(data.substr(0, size));
        data.erase(0, size);
        continue;
      }
    }
    const ssize_t n = recv(fd, buffer, sizeof buffer, 0);
    if (n <= 0) break;
    data.append(buffer, static_cast<std::size_t>(n));
  }
  return replies;
}

// A POST without Content-Length (or Transfer-Encoding) has no body (RFC 9112
// section 6.3): restore answers at once, and the next request on the same
// connection is read as a request. cpp-httplib 0.11 read such a body until
// the client closed the connection.
TEST_F(StudioSlowClients, APostWithoutContentLengthHasAnEmptyBody) {
  start();
  SignContent one;
  one.gloss = "ONE";
  const Revision first = lexicon_->createSign(one).value();
  SignContent two = one;
  two.gloss = "TWO";
  ASSERT_TRUE(lexicon_->reviseSign(first.sign_id, two).ok());
  const std::string path = "/api/signs/" + std::to_string(first.sign_id) + "/revisions/1/restore";
  const int fd = connectTo(server_->port());
  ASSERT_GE(fd, 0);
  const std::string requests = "POST " + path +
                               " HTTP/1.1\r\nHost: localhost\r\n\r\n"
                               "GET /api/health HTTP/1.1\r\nHost: localhost\r\n\r\n";
  ASSERT_EQ(send(fd, requests.data(), requests.size(), MSG_NOSIGNAL),
            static_cast<ssize_t>(requests.size()));
  const std::vector<std::string> replies = readReplies(fd, 2);
  close(fd);
  ASSERT_EQ(replies.size(), 2u);
  EXPECT_TRUE(replies[0].starts_with("HTTP/1.1 201")) << replies[0];
  EXPECT_NE(replies[0].find("\"gloss\":\"ONE\""), std::string::npos) << replies[0];
  EXPECT_TRUE(replies[1].starts_with("HTTP/1.1 200")) << replies[1];
  EXPECT_EQ(lexicon_->current(first.sign_id).value().number, 3);
  EXPECT_EQ(lexicon_->current(first.sign_id).value().content.gloss, "ONE");
}

// Bodies with a length are still read whole, on the same connection too.
TEST_F(StudioSlowClients, BodiesWithALengthAreReadWhole) {
  start();
  const std::string body = json{{"gloss", "KEPT"}, {"dominant", toJson(Handshape{})}}.dump();
  const std::string post =
      "POST /api/signs HTTP/1.1\r\nHost: localhost\r\n"
      "Content-Type: application/json\r\nContent-Length: " +
      std::to_string(body.size()) + "\r\n\r\n" + body;
  const std::string chunked =
      "POST /api/signs HTTP/1.1\r\nHost: localhost\r\n"
      "Content-Type: application/json\r\nTransfer-Encoding: chunked"
      "\r\n\r\n" +
      [&] {
        char size[16];
        std::snprintf(size, sizeof size, "%zx", body.size());
        return std::string(size);
      }() +
      "\r\n" + body + "\r\n0\r\n\r\n";
  const int fd = connectTo(server_->port());
  ASSERT_GE(fd, 0);
  const std::string both = post + chunked;
  ASSERT_EQ(send(fd, both.data(), both.size(), MSG_NOSIGNAL), static_cast<ssize_t>(both.size()));
  const std::vector<std::string> replies = readReplies(fd, 2);
  close(fd);
  ASSERT_EQ(replies.size(), 2u);
  EXPECT_TRUE(replies[0].starts_with("HTTP/1.1 201")) << replies[0];
  EXPECT_TRUE(replies[1].starts_with("HTTP/1.1 201")) << replies[1];
  EXPECT_EQ(lexicon_->signCount().value(), 2);
}

}  // namespace
}  // namespace handshape
