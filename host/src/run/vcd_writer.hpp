// Pin edges as a Value Change Dump (IEEE 1364), for GTKWave. Built incrementally, so a long
// run can hand over each chunk's edges and clear its traces.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "simavr/pin_trace.hpp"

namespace obsctl::run {

class VcdWriter {
 public:
  // One 1-bit wire per name, with its level at cycle 0. Time unit: 1 ps, so a 16 MHz cycle
  // (62.5 ns) is exact.
  VcdWriter(const std::vector<std::string>& names, const std::vector<bool>& initialLevels, double clockHz);

  // Each signal's edges since the last call, in time order; merged into one time order.
  void add(const std::vector<const std::vector<sim::Edge>*>& edgesPerSignal);

  // The document, ending with a timestamp at endCycle so viewers show the whole run.
  std::string finish(std::uint64_t endCycle) const;

 private:
  std::uint64_t picoseconds(std::uint64_t cycle) const;
  void change(std::uint64_t cycle, std::size_t signal, bool level);

  std::size_t count_;
  double psPerCycle_;
  std::string header_;
  std::string body_;
  std::vector<bool> level_;
  std::uint64_t lastTime_ = 0;
};

}  // namespace obsctl::run
