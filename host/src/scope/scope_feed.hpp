// The scope's side of a logging session: a log::SampleSink that keeps the latest rows in a
// fixed ring (what a page that opens or reloads gets first), the latest link counters, and
// the commands the page asked for until the logger's thread sends them.
//
// The logger only ever takes a short lock to copy one row of doubles into preallocated
// memory. A page reads with its own cursor into the ring; one that falls more than the
// ring behind skips forward and is told how many display rows it missed, so a slow page
// costs display frames and nothing else. Memory is the ring's, whatever the run's length.
#pragma once

#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <deque>
#include <future>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "log/sample_sink.hpp"

namespace obsctl::scope {

struct Layout {
  int n = 0, m = 0, p = 0;
  double rateHz = 0.0;
  std::vector<std::string> columns;  // the trajectory CSV's, in order
};

struct CommandReply {
  std::string command;
  std::string reply;   // "ACK", "NAK BAD_ARGUMENT", ... or why it was not sent
  bool sent = false;   // reached the firmware and was answered
  bool refused = false;  // answered with a NAK
};

// What one read of the ring gives a page.
struct RowBatch {
  std::vector<double> values;  // rows of Layout::columns.size() values, oldest first
  std::size_t rows = 0;
  std::uint64_t next = 0;      // the cursor after the last row
  std::uint64_t skipped = 0;   // rows overwritten before this reader got them
};

class ScopeFeed : public log::SampleSink {
 public:
  // capacityRows: rows kept for a page that (re)connects; also each page's longest backlog.
  explicit ScopeFeed(std::size_t capacityRows = 65536);

  void onLayout(int n, int m, int p, double rateHz) override;
  void onSample(const trajectory::Sample& row) override;
  void onCounters(const link::LinkCounters& counters, double seconds) override;

  std::optional<Layout> layout() const;
  // Rows from cursor `from` (0: the oldest kept), at most maxRows; waits up to `wait` for
  // one when there is none yet.
  RowBatch read(std::uint64_t from, std::size_t maxRows, std::chrono::milliseconds wait) const;
  std::pair<link::LinkCounters, double> counters() const;
  std::size_t capacity() const { return capacity_; }

  // The page's commands, sent by the logger's thread between reads.
  std::future<CommandReply> request(const std::string& command);
  // Called by the logger's thread: every pending command, handed to `send`.
  template <class Send>
  void serveCommands(Send&& send) {
    for (;;) {
      std::optional<Pending> next;
      {
        std::lock_guard<std::mutex> lock(commandMutex_);
        if (commands_.empty() || commandsClosed_) return;
        next.emplace(std::move(commands_.front()));
        commands_.pop_front();
      }
      next->reply.set_value(send(next->text));
    }
  }
  // The session is over: readers stop waiting, pending and later commands are answered so.
  void close();
  bool closed() const;

 private:
  struct Pending {
    std::string text;
    std::promise<CommandReply> reply;
  };

  const std::size_t capacity_;
  mutable std::mutex mutex_;
  mutable std::condition_variable changed_;
  std::optional<Layout> layout_;
  std::size_t width_ = 0;
  std::vector<double> ring_;   // capacity_ rows of width_ once the layout is known
  std::uint64_t written_ = 0;  // rows ever written; row k lives at slot k % capacity_
  link::LinkCounters counters_;
  double seconds_ = 0.0;
  std::mutex commandMutex_;
  std::deque<Pending> commands_;
  bool commandsClosed_ = false;  // under commandMutex_
  bool ended_ = false;           // under mutex_
};

}  // namespace obsctl::scope
