// The chip's half compiled on the host in float (the chip's arithmetic, table sin
// included), for `obsctl simulate --hil`: it receives every y in time, by construction,
// unless given the y_step column of a real run, and then it holds the ys that run held.
#pragma once

#include "hil/chip.hpp"
#include "reference/hil_halves.hpp"

namespace obsctl::hil {

class LocalChip : public Chip {
 public:
  // ySteps[k]: the step of the y the observer uses at tick k (empty: k, always).
  explicit LocalChip(const reference::DiscreteReference& floatReference, std::vector<std::uint32_t> ySteps = {})
      : controller_(floatReference), ySteps_(std::move(ySteps)) {}
  void sendY(std::uint32_t step, const std::vector<float>& y) override;
  ChipReply awaitU(std::uint32_t step) override;

 private:
  reference::ControllerHalf controller_;
  std::vector<std::uint32_t> ySteps_;
  std::vector<std::vector<double>> ys_;  // every y received, by step
  std::uint32_t next_ = 0;
};

}  // namespace obsctl::hil
