// The scope's feed: what the logger's thread writes, what a page reads, what a slow page
// loses (display rows, counted) and what it never costs (a logged row).
#include <gtest/gtest.h>

#include <thread>

#include "scope/scope_feed.hpp"

namespace {

using namespace std::chrono_literals;
using obsctl::scope::ScopeFeed;

obsctl::trajectory::Sample row(std::uint32_t k) {
  obsctl::trajectory::Sample s;
  s.seq = k + 2;
  s.step = 10 * k;
  s.t = 0.01 * k;
  s.x = {1.0 * k, 2.0, 3.0, 4.0};
  s.xhat = {5.0, 6.0, 7.0, 0.1 * k};
  s.u = {-1.5};
  s.y = {0.25, 0.5};
  s.cycles = 1985;
  s.overruns = 0;
  s.dropped = k / 100;
  return s;
}

TEST(ScopeFeed, RowsKeepTheCsvColumnOrderAndValues) {
  ScopeFeed feed(8);
  feed.onLayout(4, 1, 2, 1000.0);
  ASSERT_EQ(feed.layout()->columns.size(), 17u);
  EXPECT_EQ(feed.layout()->columns[3], "x1");
  feed.onSample(row(7));
  const auto b = feed.read(0, 10, 0ms);
  ASSERT_EQ(b.rows, 1u);
  const std::vector<double> expected{9, 70, 0.07, 7, 2, 3, 4, 5, 6, 7, 0.1 * 7, -1.5, 0.25, 0.5, 1985, 0, 0};
  EXPECT_EQ(b.values, expected);
  EXPECT_EQ(b.next, 1u);
  EXPECT_EQ(b.skipped, 0u);
}

TEST(ScopeFeed, ASlowReaderSkipsDisplayRowsAndIsToldHowMany) {
  ScopeFeed feed(100);
  feed.onLayout(4, 1, 2, 1000.0);
  for (std::uint32_t k = 0; k < 1000; ++k) feed.onSample(row(k));
  // A reader still at the start: the ring kept the last 100, the 900 before are skipped.
  const auto b = feed.read(0, 1000, 0ms);
  EXPECT_EQ(b.skipped, 900u);
  ASSERT_EQ(b.rows, 100u);
  EXPECT_EQ(b.values[1], 10.0 * 900);  // step of the oldest kept row
  EXPECT_EQ(b.next, 1000u);
  // An up-to-date reader gets nothing more, and waits at most what it asked.
  EXPECT_EQ(feed.read(b.next, 1000, 1ms).rows, 0u);
}

TEST(ScopeFeed, ReadsInBatchesFromACursor) {
  ScopeFeed feed(64);
  feed.onLayout(4, 1, 2, 1000.0);
  for (std::uint32_t k = 0; k < 50; ++k) feed.onSample(row(k));
  std::uint64_t cursor = 0;
  std::vector<double> steps;
  while (true) {
    const auto b = feed.read(cursor, 7, 0ms);
    if (b.rows == 0) break;
    EXPECT_EQ(b.skipped, 0u);
    for (std::size_t r = 0; r < b.rows; ++r) steps.push_back(b.values[r * 17 + 1]);
    cursor = b.next;
  }
  ASSERT_EQ(steps.size(), 50u);
  for (std::size_t k = 0; k < steps.size(); ++k) EXPECT_EQ(steps[k], 10.0 * k);
}

TEST(ScopeFeed, RowsBeforeTheLayoutAreNotKept) {
  ScopeFeed feed(8);
  feed.onSample(row(0));
  EXPECT_FALSE(feed.layout());
  feed.onLayout(4, 1, 2, 1000.0);
  EXPECT_EQ(feed.read(0, 8, 0ms).rows, 0u);
}

TEST(ScopeFeed, CommandsAreServedByTheLoggersThreadInOrder) {
  ScopeFeed feed;
  auto a = feed.request("stop");
  auto b = feed.request("decimation=5");
  std::vector<std::string> sent;
  feed.serveCommands([&](const std::string& text) {
    sent.push_back(text);
    return obsctl::scope::CommandReply{text, "ACK", true, false};
  });
  EXPECT_EQ(sent, (std::vector<std::string>{"stop", "decimation=5"}));
  EXPECT_EQ(a.get().reply, "ACK");
  EXPECT_EQ(b.get().command, "decimation=5");
}

TEST(ScopeFeed, CloseAnswersPendingAndLaterCommandsAndWakesReaders) {
  ScopeFeed feed;
  feed.onLayout(4, 1, 2, 1000.0);
  auto pending = feed.request("start");
  std::thread reader([&] { EXPECT_EQ(feed.read(0, 10, 10s).rows, 0u); });
  feed.close();
  reader.join();  // woken by close, not after 10 s
  EXPECT_TRUE(feed.closed());
  const auto r = pending.get();
  EXPECT_FALSE(r.sent);
  EXPECT_NE(r.reply.find("ended"), std::string::npos);
  EXPECT_FALSE(feed.request("stop").get().sent);
  bool called = false;
  feed.serveCommands([&](const std::string& t) {
    called = true;
    return obsctl::scope::CommandReply{t, "", true, false};
  });
  EXPECT_FALSE(called);
}

}  // namespace
