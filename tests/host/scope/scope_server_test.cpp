// The scope's HTTP server end to end over loopback, with cpp-httplib's client and a raw
// socket for a page that never reads.
#include <gtest/gtest.h>

#include <arpa/inet.h>
#include <httplib.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <atomic>
#include <thread>

#include "scope/scope_server.hpp"
#include "spec/input_error.hpp"

namespace {

using namespace std::chrono_literals;
using namespace obsctl::scope;

obsctl::trajectory::Sample row(std::uint32_t k) {
  obsctl::trajectory::Sample s;
  s.seq = k;
  s.step = 10 * k;
  s.t = 0.01 * k;
  s.x = {0.1 * k, 0.2, 0.3, 0.4};
  s.xhat = {0.5, 0.6, 0.7, 1.0 / 3.0};
  s.u = {-1.5};
  s.y = {0.25, 0.5};
  return s;
}

ServerOptions loopback() {
  ServerOptions o;
  o.bind.host = "127.0.0.1";
  o.bind.port = 0;
  return o;
}

// The logger's side in a test: serves the page's commands until stopped.
class CommandServer {
 public:
  explicit CommandServer(ScopeFeed& feed) : thread_([this, &feed] {
    while (!stop_) {
      feed.serveCommands([](const std::string& text) { return CommandReply{text, "ACK", true, false}; });
      std::this_thread::sleep_for(5ms);
    }
  }) {}
  ~CommandServer() {
    stop_ = true;
    thread_.join();
  }

 private:
  std::atomic<bool> stop_{false};
  std::thread thread_;
};

TEST(ScopeServer, ServesThePageOnlyToRequestsNamingIt) {
  ScopeFeed feed;
  ScopeServer server(feed, loopback());
  ASSERT_GT(server.port(), 0);
  EXPECT_EQ(server.url(), "http://127.0.0.1:" + std::to_string(server.port()) + "/");
  httplib::Client client("127.0.0.1", server.port());
  auto page = client.Get("/");
  ASSERT_TRUE(page);
  EXPECT_EQ(page->status, 200);
  EXPECT_NE(page->body.find("<script src=\"chart.js\"></script>"), std::string::npos);
  auto chart = client.Get("/chart.js");
  ASSERT_TRUE(chart);
  EXPECT_NE(chart->body.find("Chart.js v"), std::string::npos);
  // A page elsewhere whose name resolves to 127.0.0.1 (DNS rebinding) sends its own Host.
  auto rebound = client.Get("/", httplib::Headers{{"Host", "attacker.example:" + std::to_string(server.port())}});
  ASSERT_TRUE(rebound);
  EXPECT_EQ(rebound->status, 403);
}

TEST(ScopeServer, CommandsNeedTheHeaderAreCheckedAndGetTheLoggersReply) {
  ScopeFeed feed;
  ScopeServer server(feed, loopback());
  CommandServer logger(feed);
  httplib::Client client("127.0.0.1", server.port());
  auto bare = client.Post("/command", "stop", "text/plain");
  ASSERT_TRUE(bare);
  EXPECT_EQ(bare->status, 403);  // what a form on another site could send
  const httplib::Headers own{{"X-Obsctl-Scope", "1"}};
  auto bad = client.Post("/command", own, "decimation=0", "text/plain");
  ASSERT_TRUE(bad);
  EXPECT_EQ(bad->status, 400);
  EXPECT_NE(bad->body.find("decimation"), std::string::npos);
  auto ok = client.Post("/command", own, "scenario=sweep", "text/plain");
  ASSERT_TRUE(ok);
  EXPECT_EQ(ok->status, 200);
  EXPECT_EQ(ok->body, R"({"command":"scenario=sweep","refused":false,"reply":"ACK","sent":true})");
}

TEST(ScopeServer, NonLoopbackIsRefusedWithoutFlagAndToken) {
  ScopeFeed feed;
  ServerOptions o = loopback();
  o.bind.host = "0.0.0.0";
  EXPECT_THROW(ScopeServer(feed, o), obsctl::InputError);
}

TEST(ScopeServer, WithATokenEveryRequestCarriesIt) {
  ScopeFeed feed;
  ServerOptions o = loopback();
  o.bind.token = "0123456789abcdef0123";
  ScopeServer server(feed, o);
  EXPECT_EQ(server.url(), "http://127.0.0.1:" + std::to_string(server.port()) + "/?token=0123456789abcdef0123");
  httplib::Client client("127.0.0.1", server.port());
  auto none = client.Get("/");
  ASSERT_TRUE(none);
  EXPECT_EQ(none->status, 403);
  auto wrong = client.Get("/?token=0123456789abcdef0124");
  ASSERT_TRUE(wrong);
  EXPECT_EQ(wrong->status, 403);
  auto right = client.Get("/?token=0123456789abcdef0123");
  ASSERT_TRUE(right);
  EXPECT_EQ(right->status, 200);
}

// Reads /events until `done` says enough (or the stream ends).
std::string readEvents(int port, const std::function<bool(const std::string&)>& done,
                       const httplib::Headers& headers = {}) {
  httplib::Client client("127.0.0.1", port);
  client.set_read_timeout(10, 0);
  std::string text;
  client.Get("/events", headers, [&](const char* data, std::size_t n) {
    text.append(data, n);
    return !done(text);
  });
  return text;
}

TEST(ScopeServer, EventsGiveTheLayoutTheKeptRowsThenTheEnd) {
  ScopeFeed feed(16);
  ScopeServer server(feed, loopback());
  feed.onLayout(4, 1, 2, 1000.0);
  for (std::uint32_t k = 0; k < 20; ++k) feed.onSample(row(k));
  std::thread closer([&] {
    std::this_thread::sleep_for(300ms);
    feed.close();
  });
  const std::string text = readEvents(server.port(), [](const std::string&) { return false; });
  closer.join();
  EXPECT_EQ(text.rfind("event: layout\ndata: {\"columns\":[\"seq\",\"step\",\"t\",\"x1\"", 0), 0u) << text.substr(0, 200);
  // The ring kept rows 4..19 (16): the page is told that 4 were skipped, and gets the values
  // with 17 significant digits (1/3 as the double it is).
  EXPECT_NE(text.find("id: 20\nevent: rows\ndata: {\"skipped\":4,\"rows\":[[4,40,0.040000000000000001,"), std::string::npos)
      << text;
  EXPECT_NE(text.find(",0.33333333333333331,"), std::string::npos);
  EXPECT_NE(text.find("event: counters\ndata: {"), std::string::npos);
  EXPECT_NE(text.find("event: end\n"), std::string::npos);
}

TEST(ScopeServer, AReconnectingPageResumesAfterLastEventId) {
  ScopeFeed feed(64);
  ScopeServer server(feed, loopback());
  feed.onLayout(4, 1, 2, 1000.0);
  for (std::uint32_t k = 0; k < 30; ++k) feed.onSample(row(k));
  const std::string text = readEvents(
      server.port(), [](const std::string& t) { return t.find("event: rows") != std::string::npos && t.find("]]}") != std::string::npos; },
      {{"Last-Event-ID", "25"}});
  EXPECT_NE(text.find("id: 30\nevent: rows\ndata: {\"skipped\":0,\"rows\":[[25,250,"), std::string::npos) << text;
}

// A page that asks for events and never reads them: its socket fills and its server
// thread blocks, while the logger's thread goes on at full speed and other pages are served.
TEST(ScopeServer, APageThatNeverReadsCostsTheLoggerNothing) {
  ScopeFeed feed(1024);
  ScopeServer server(feed, loopback());
  feed.onLayout(4, 1, 2, 1000.0);
  const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
  ASSERT_GE(fd, 0);
  int small = 4096;
  ::setsockopt(fd, SOL_SOCKET, SO_RCVBUF, &small, sizeof small);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_port = htons(static_cast<std::uint16_t>(server.port()));
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  ASSERT_EQ(::connect(fd, reinterpret_cast<sockaddr*>(&a), sizeof a), 0);
  const std::string request = "GET /events HTTP/1.1\r\nHost: 127.0.0.1:" + std::to_string(server.port()) + "\r\n\r\n";
  ASSERT_EQ(::write(fd, request.data(), request.size()), static_cast<ssize_t>(request.size()));
  // 200,000 rows (megabytes of events) while that page reads nothing.
  constexpr std::uint32_t kRows = 200000;
  for (std::uint32_t k = 0; k < kRows; ++k) feed.onSample(row(k));
  const RowBatch latest = feed.read(kRows - 1, 10, 0ms);
  ASSERT_EQ(latest.rows, 1u);
  EXPECT_EQ(latest.values[1], 10.0 * (kRows - 1));
  // Another page is served meanwhile.
  httplib::Client client("127.0.0.1", server.port());
  auto page = client.Get("/");
  ASSERT_TRUE(page);
  EXPECT_EQ(page->status, 200);
  ::close(fd);
}

TEST(ScopeServer, StreamsBeyondTheLimitAreTurnedAway) {
  ScopeFeed feed;
  ServerOptions o = loopback();
  o.maxStreams = 1;
  ScopeServer server(feed, o);
  std::atomic<bool> first{false};
  std::thread one([&] {
    readEvents(server.port(), [&](const std::string& t) {
      if (!t.empty()) first = true;
      return feed.closed();
    });
  });
  while (!first) std::this_thread::sleep_for(10ms);
  httplib::Client client("127.0.0.1", server.port());
  auto second = client.Get("/events");
  ASSERT_TRUE(second);
  EXPECT_EQ(second->status, 503);
  feed.close();
  one.join();
}

}  // namespace
