// The observer and controller half of a hardware-in-the-loop run, seen from the host:
// the chip (firmware/hil over a link) or its stand-in compiled on the host (LocalChip).
#pragma once

#include <cstdint>
#include <vector>

namespace obsctl::hil {

// What tick `step` did (a HIL_U frame, or the stand-in's equivalent).
struct ChipReply {
  std::uint32_t step = 0;
  std::vector<double> u, xhat;  // u_step and the xhat_step it came from
  bool fresh = true;            // y_step had arrived by its tick (else the chip held the last y)
  std::uint32_t yStep = 0;      // step of the y the observer used (= step when fresh)
  double roundTripUs = 0.0;     // chip-measured, tick step-1 (u_step-1 out) to y_step decoded; 0 when not fresh
  std::uint32_t cycles = 0;     // chip cycles of step-1's work
  std::uint32_t chipMissed = 0; // the chip's total of ticks whose y had not arrived
  std::uint32_t hostLate = 0;   // the host's total of periods that passed with no u after a y
  double uAfterYUs = 0.0;       // host time from sending y_step to this reply
};

class Chip {
 public:
  virtual ~Chip() = default;
  // y for tick `step`, as the chip receives it (f32).
  virtual void sendY(std::uint32_t step, const std::vector<float>& y) = 0;
  // The next reply, normally for tick `step`; a later step means replies were lost.
  virtual ChipReply awaitU(std::uint32_t step) = 0;
};

}  // namespace obsctl::hil
