// The host's side of hardware in the loop, in HIL timing (docs/hil.md): the chip's tick
// is the clock; the host integrates the plant one period per u received, in double,
// and answers each u_k with y_k+1 = g(x_k+1, u_k) with the scenario's noise, as f32.
#pragma once

#include <cstdint>
#include <vector>

#include "hil/chip.hpp"
#include "log/sample_sink.hpp"
#include "reference/hil_halves.hpp"
#include "trajectory/trajectory.hpp"

namespace obsctl::hil {

// One row of the timing CSV per step (hil_timing_csv.hpp).
struct StepTiming {
  std::uint32_t step = 0;
  bool fresh = true;            // the chip had y_step by its tick
  bool lost = false;            // its HIL_U never came: the plant held u_step-1
  std::uint32_t yStep = 0;      // step of the y the chip's observer used
  double roundTripUs = 0.0;     // chip-measured: u_step-1 out to y_step in (0 when not fresh)
  double hostTurnaroundUs = 0.0; // host: u_step-1 received to y_step sent
  double uAfterYUs = 0.0;       // host: y_step sent to u_step received
  std::uint32_t chipCycles = 0; // chip cycles of step `step`
  std::uint32_t chipMissed = 0; // totals so far, each side
  std::uint32_t hostLate = 0;
};

struct HilCounts {
  std::uint32_t steps = 0;
  std::uint32_t chipMissed = 0;  // ticks whose y had not arrived (the chip's counter)
  std::uint32_t hostLate = 0;    // u not received within one period of sending its y
  std::uint32_t lostU = 0;       // HIL_U frames that never came
  bool clean() const { return chipMissed == 0 && hostLate == 0 && lostU == 0; }
};

struct HilRun {
  trajectory::Trajectory trajectory;  // every step; cycles = chip cycles, overruns = chip missed, dropped = lost u
  std::vector<StepTiming> timing;
  HilCounts counts;
};

// The host's clock for turnaround figures (wall time over a port, simulated time in simavr).
class HostClock {
 public:
  virtual ~HostClock() = default;
  virtual double seconds() = 0;
};

// Steps 0 .. steps-1. The chip's first y is y_0 = g(x0, 0). `sink` (not owned), if any,
// gets each row once it is final (a row's chip cycles come with the next step's HIL_U) and
// the counts as link counters: overruns = the chip's missed ticks, drops = lost HIL_U.
HilRun runHil(reference::PlantHalf& plant, Chip& chip, int n, int m, int p, std::uint32_t steps, double rateHz,
              HostClock* clock = nullptr, log::SampleSink* sink = nullptr);

}  // namespace obsctl::hil
