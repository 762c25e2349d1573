// Wall and CPU time of the named phases of one command, for the benchmarks
// (docs/benchmarks.md). The CPU time includes waited-for children, because every LMI
// solve runs in a child process.
#pragma once

#include <chrono>
#include <string>
#include <vector>

namespace obsctl::util {

struct PhaseTime {
  std::string name;
  double wallSeconds = 0.0;
  double cpuSeconds = 0.0;  // this process and its waited-for children
  int solves = 0;           // LMI solves in the phase, as the caller counts them
};

class PhaseClock {
 public:
  PhaseClock();
  // Closes the phase begun at the previous lap (or at construction) under this name;
  // solvesSoFar is the caller's running count of solves.
  void lap(const std::string& name, int solvesSoFar = 0);
  const std::vector<PhaseTime>& phases() const { return phases_; }

 private:
  std::chrono::steady_clock::time_point wall_;
  double cpu_;
  int solves_ = 0;
  std::vector<PhaseTime> phases_;
};

// CPU seconds of this process plus its waited-for children.
double cpuSecondsWithChildren();

}  // namespace obsctl::util
