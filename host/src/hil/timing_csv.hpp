// The timing CSV of a HIL run, one row per step beside the trajectory CSV (which keeps
// the layout every other command reads):
//   step,fresh,lost,y_step,round_trip_us,host_turnaround_us,u_after_y_us,chip_cycles,chip_missed,host_late
// round_trip_us is the chip's measure (u_step-1 out at its tick to y_step decoded),
// empty when y_step missed its tick; the host columns are in the link's clock.
#pragma once

#include <string>
#include <vector>

#include "hil/hil_loop.hpp"

namespace obsctl::hil {

void writeTimingCsv(const std::string& path, const std::vector<StepTiming>& timing);

// The y_step column, indexed by step: which y the chip's observer used at each tick, for
// `obsctl simulate --hil --replay` to hold the same ones. Throws InputError naming the
// file and line for a file that is not a timing CSV or skips a step.
std::vector<std::uint32_t> readYSteps(const std::string& path);

struct Spread {
  double min = 0, median = 0, max = 0;
  std::size_t count = 0;
};
// Of round_trip_us over the fresh steps after the first (step 0's y is sent before the loop runs).
Spread roundTripSpread(const std::vector<StepTiming>& timing);
Spread hostTurnaroundSpread(const std::vector<StepTiming>& timing);

}  // namespace obsctl::hil
