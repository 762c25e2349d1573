// The logger's live status on stderr. On a terminal: one line rewritten in place (carriage
// return) four times a second. Otherwise (a pipe, a file, CI) a plain line every
// `plainInterval` seconds, so a log file gets a heartbeat rather than thousands of lines.
#pragma once

#include <cstdio>
#include <deque>
#include <string>
#include <utility>

#include "link/link_counters.hpp"

namespace obsctl::log {

class StatusLine {
 public:
  // isTerminal: normally isatty(fileno(out)).
  StatusLine(std::FILE* out, bool isTerminal, double plainInterval = 5.0);

  // `seconds` since logging began; prints when the interval since the last line has passed.
  void update(double seconds, const link::LinkCounters& c);
  // Leaves the terminal line (newline) so what follows starts on a fresh line.
  void finish();

  // The text of one status line, e.g. "log 12.3 s: 100.0 frames/s, 1230 samples, 0 drops,
  // 0 CRC errors, 0 overruns, 0 seq gaps".
  static std::string format(double seconds, double framesPerSecond, const link::LinkCounters& c);

 private:
  double rate(double seconds, std::uint64_t frames);

  std::FILE* out_;
  bool terminal_;
  double interval_;
  double lastPrint_ = -1e9;
  bool lineOpen_ = false;
  std::deque<std::pair<double, std::uint64_t>> history_;  // (seconds, frames), the last second or so
};

}  // namespace obsctl::log
