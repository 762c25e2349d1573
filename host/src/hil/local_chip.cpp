#include "hil/local_chip.hpp"

#include <stdexcept>

namespace obsctl::hil {

void LocalChip::sendY(std::uint32_t step, const std::vector<float>& y) {
  if (step != ys_.size()) throw std::logic_error("LocalChip: y out of order");
  ys_.emplace_back(y.begin(), y.end());
}

// Tick k as firmware/hil runs it: u_k from xhat_k, then the observer on y_k (or on the
// older y the replayed run held).
ChipReply LocalChip::awaitU(std::uint32_t step) {
  if (step != next_ || step >= ys_.size()) throw std::logic_error("LocalChip: steps out of order");
  ChipReply r;
  r.step = next_++;
  r.yStep = step < ySteps_.size() ? ySteps_[step] : step;
  if (r.yStep > step) throw std::logic_error("LocalChip: a y from the future");
  r.fresh = r.yStep == step;
  r.u = controller_.control(&r.xhat);
  controller_.observe(ys_[r.yStep]);
  return r;
}

}  // namespace obsctl::hil
