#include "log/status_line.hpp"

namespace obsctl::log {

StatusLine::StatusLine(std::FILE* out, bool isTerminal, double plainInterval)
    : out_(out), terminal_(isTerminal), interval_(isTerminal ? 0.25 : plainInterval),
      // A plain line at t = 0 says nothing: the first comes after one interval.
      lastPrint_(isTerminal ? -1e9 : 0.0) {}

std::string StatusLine::format(double seconds, double framesPerSecond, const link::LinkCounters& c) {
  char buf[256];
  std::snprintf(buf, sizeof buf,
                "log %.1f s: %.1f frames/s, %llu samples, %lu drops, %llu CRC errors, %lu overruns, %llu seq gaps",
                seconds, framesPerSecond, static_cast<unsigned long long>(c.samples),
                static_cast<unsigned long>(c.drops), static_cast<unsigned long long>(c.corrupt),
                static_cast<unsigned long>(c.overruns), static_cast<unsigned long long>(c.seqGaps));
  return buf;
}

// Frames per second over the last second (or since the start, when younger).
double StatusLine::rate(double seconds, std::uint64_t frames) {
  history_.emplace_back(seconds, frames);
  while (history_.size() > 2 && seconds - history_[1].first >= 1.0) history_.pop_front();
  const auto& [t0, f0] = history_.front();
  return seconds > t0 ? static_cast<double>(frames - f0) / (seconds - t0) : 0.0;
}

void StatusLine::update(double seconds, const link::LinkCounters& c) {
  const double r = rate(seconds, c.frames);
  if (seconds - lastPrint_ < interval_) return;
  lastPrint_ = seconds;
  const std::string line = format(seconds, r, c);
  if (terminal_) {
    // \033[K clears what a longer previous line left to the right.
    std::fprintf(out_, "\r%s\033[K", line.c_str());
    lineOpen_ = true;
  } else {
    std::fprintf(out_, "%s\n", line.c_str());
  }
  std::fflush(out_);
}

void StatusLine::finish() {
  if (lineOpen_) std::fputc('\n', out_);
  lineOpen_ = false;
  std::fflush(out_);
}

}  // namespace obsctl::log
