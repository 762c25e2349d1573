#include "hil/local_chip.hpp"

#include <stdexcept>

namespace obsctl::hil {

void LocalChip::sendY(std::uint32_t step, const std::vector<float>& y) {
  y_.assign(y.begin(), y.end());
  yStep_ = step;
}

// Tick k as firmware/hil runs it: u_k from xhat_k, then the observer on y_k.
ChipReply LocalChip::awaitU(std::uint32_t step) {
  if (step != next_ || yStep_ != step) throw std::logic_error("LocalChip: steps out of order");
  ChipReply r;
  r.step = next_++;
  r.u = controller_.control(&r.xhat);
  controller_.observe(y_);
  return r;
}

}  // namespace obsctl::hil
