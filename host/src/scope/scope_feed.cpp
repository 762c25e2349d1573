#include "scope/scope_feed.hpp"

#include <algorithm>

namespace obsctl::scope {

ScopeFeed::ScopeFeed(std::size_t capacityRows) : capacity_(std::max<std::size_t>(capacityRows, 1)) {}

void ScopeFeed::onLayout(int n, int m, int p, double rateHz) {
  trajectory::Trajectory shape;
  shape.n = n;
  shape.m = m;
  shape.p = p;
  Layout l{n, m, p, rateHz, shape.columns()};
  std::lock_guard<std::mutex> lock(mutex_);
  width_ = l.columns.size();
  ring_.assign(capacity_ * width_, 0.0);
  written_ = 0;
  layout_ = std::move(l);
  changed_.notify_all();
}

void ScopeFeed::onSample(const trajectory::Sample& row) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (!layout_) return;
  double* out = ring_.data() + (written_ % capacity_) * width_;
  // The CSV's column order (trajectory::Trajectory::columns).
  *out++ = row.seq;
  *out++ = row.step;
  *out++ = row.t;
  for (const auto* v : {&row.x, &row.xhat, &row.u, &row.y}) out = std::copy(v->begin(), v->end(), out);
  *out++ = row.cycles;
  *out++ = row.overruns;
  *out++ = row.dropped;
  ++written_;
}

void ScopeFeed::onCounters(const link::LinkCounters& counters, double seconds) {
  std::lock_guard<std::mutex> lock(mutex_);
  counters_ = counters;
  seconds_ = seconds;
}

std::optional<Layout> ScopeFeed::layout() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return layout_;
}

RowBatch ScopeFeed::read(std::uint64_t from, std::size_t maxRows, std::chrono::milliseconds wait) const {
  std::unique_lock<std::mutex> lock(mutex_);
  // No notify from the logger (it must not pay for readers): readers look again after `wait`.
  if (written_ <= from && !ended_) changed_.wait_for(lock, wait);
  RowBatch b;
  const std::uint64_t oldest = written_ > capacity_ ? written_ - capacity_ : 0;
  const std::uint64_t start = std::max(from, oldest);
  b.skipped = start - std::min(from, start);
  b.rows = static_cast<std::size_t>(std::min<std::uint64_t>(written_ - std::min(start, written_), maxRows));
  b.values.resize(b.rows * width_);
  for (std::size_t i = 0; i < b.rows; ++i) {
    const double* row = ring_.data() + ((start + i) % capacity_) * width_;
    std::copy(row, row + width_, b.values.begin() + static_cast<std::ptrdiff_t>(i * width_));
  }
  b.next = start + b.rows;
  return b;
}

std::pair<link::LinkCounters, double> ScopeFeed::counters() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return {counters_, seconds_};
}

std::future<CommandReply> ScopeFeed::request(const std::string& command) {
  Pending p{command, {}};
  std::future<CommandReply> f = p.reply.get_future();
  std::lock_guard<std::mutex> lock(commandMutex_);
  if (commandsClosed_) {
    p.reply.set_value({command, "not sent: the logging session has ended", false, false});
  } else {
    commands_.push_back(std::move(p));
  }
  return f;
}

void ScopeFeed::close() {
  {
    std::lock_guard<std::mutex> lock(commandMutex_);
    commandsClosed_ = true;
    for (Pending& p : commands_) p.reply.set_value({p.text, "not sent: the logging session has ended", false, false});
    commands_.clear();
  }
  std::lock_guard<std::mutex> lock(mutex_);
  ended_ = true;
  changed_.notify_all();
}

bool ScopeFeed::closed() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return ended_;
}

}  // namespace obsctl::scope
