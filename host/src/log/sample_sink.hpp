// Where a logging session's decoded rows go besides its trajectory: the live scope, say.
// Everything is called on the logger's thread, in order, and must return at once: a sink
// that cannot keep up drops its own copies, never the logger's.
#pragma once

#include "link/link_counters.hpp"
#include "trajectory/trajectory.hpp"

namespace obsctl::log {

class SampleSink {
 public:
  virtual ~SampleSink() = default;
  // Once, from the PING reply, before any row: the row layout and the rate that gives t.
  virtual void onLayout(int n, int m, int p, double rateHz) = 0;
  // Every decoded SAMPLE, as it became a trajectory row.
  virtual void onSample(const trajectory::Sample& row) = 0;
  // The link's counters, about every 50 ms, with the seconds since the session began.
  virtual void onCounters(const link::LinkCounters& counters, double seconds) = 0;
};

}  // namespace obsctl::log
