// The chip's half compiled on the host in float (the chip's arithmetic, table sin
// included), for `obsctl simulate --hil`: it receives every y in time, by construction.
#pragma once

#include "hil/chip.hpp"
#include "reference/hil_halves.hpp"

namespace obsctl::hil {

class LocalChip : public Chip {
 public:
  explicit LocalChip(const reference::DiscreteReference& floatReference) : controller_(floatReference) {}
  void sendY(std::uint32_t step, const std::vector<float>& y) override;
  ChipReply awaitU(std::uint32_t step) override;

 private:
  reference::ControllerHalf controller_;
  std::vector<double> y_;
  std::uint32_t yStep_ = 0;
  std::uint32_t next_ = 0;
};

}  // namespace obsctl::hil
