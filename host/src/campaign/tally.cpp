#include "campaign/tally.hpp"

#include <cmath>

namespace obsctl::campaign {

void Tally::step(std::uint32_t step, const double* v, const double* vhat, const double* vu) {
  const Eigen::Map<const Eigen::VectorXd> x(v, n_), xhat(vhat, n_), u(vu, m_);
  const double nx = x.norm();
  if (!(nx <= band_)) lastOutside_ = static_cast<long>(step);
  for (int j = 0; j < m_; ++j) {
    const double a = std::fabs(u(j));
    if (!(a <= peakU_)) peakU_ = a;  // a NaN sticks
  }
  Eigen::VectorXd z(n_ + m_);
  z << x, u;
  cost_ += dt_ * static_cast<double>(stride_) * z.dot(M_ * z);
  finalX_ = nx;
  finalE_ = (x - xhat).norm();
  last_ = step;
  ++count_;
}

void Tally::finish(Record& r) const {
  r.finalX = finalX_;
  r.finalE = finalE_;
  r.peakU = peakU_;
  r.cost = cost_;
  r.converged = count_ > 0 && lastOutside_ < static_cast<long>(last_) && std::isfinite(cost_);
  if (r.converged) r.timeToBand = lastOutside_ < 0 ? 0.0 : static_cast<double>(lastOutside_ + static_cast<long>(stride_)) * dt_;
}

}  // namespace obsctl::campaign
