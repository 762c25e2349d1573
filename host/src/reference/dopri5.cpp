#include "reference/dopri5.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace obsctl::reference {
namespace {
// Butcher tableau of DOPRI5 and the 5th minus 4th order weights of its error estimate.
constexpr double c2 = 1.0 / 5, c3 = 3.0 / 10, c4 = 4.0 / 5, c5 = 8.0 / 9;
constexpr double a21 = 1.0 / 5;
constexpr double a31 = 3.0 / 40, a32 = 9.0 / 40;
constexpr double a41 = 44.0 / 45, a42 = -56.0 / 15, a43 = 32.0 / 9;
constexpr double a51 = 19372.0 / 6561, a52 = -25360.0 / 2187, a53 = 64448.0 / 6561, a54 = -212.0 / 729;
constexpr double a61 = 9017.0 / 3168, a62 = -355.0 / 33, a63 = 46732.0 / 5247, a64 = 49.0 / 176, a65 = -5103.0 / 18656;
constexpr double b1 = 35.0 / 384, b3 = 500.0 / 1113, b4 = 125.0 / 192, b5 = -2187.0 / 6784, b6 = 11.0 / 84;
constexpr double e1 = 71.0 / 57600, e3 = -71.0 / 16695, e4 = 71.0 / 1920, e5 = -17253.0 / 339200, e6 = 22.0 / 525,
                 e7 = -1.0 / 40;
}  // namespace

Dopri5::Dopri5(Rhs rhs, const Dopri5Options& options) : rhs_(std::move(rhs)), opt_(options), h_(options.initialStep) {}

void Dopri5::advance(double t0, double t1, Eigen::VectorXd& y) {
  const Eigen::Index n = y.size();
  for (Eigen::VectorXd* v : {&k1_, &k2_, &k3_, &k4_, &k5_, &k6_, &k7_, &tmp_, &ynew_}) v->resize(n);
  double t = t0;
  if (!haveK1_ || k1Time_ != t) {
    rhs_(t, y, k1_);
    ++stats_.evaluations;
  }
  while (t < t1) {
    const bool last = t + h_ >= t1;
    const double h = last ? t1 - t : h_;
    tmp_ = y + h * a21 * k1_;
    rhs_(t + c2 * h, tmp_, k2_);
    tmp_ = y + h * (a31 * k1_ + a32 * k2_);
    rhs_(t + c3 * h, tmp_, k3_);
    tmp_ = y + h * (a41 * k1_ + a42 * k2_ + a43 * k3_);
    rhs_(t + c4 * h, tmp_, k4_);
    tmp_ = y + h * (a51 * k1_ + a52 * k2_ + a53 * k3_ + a54 * k4_);
    rhs_(t + c5 * h, tmp_, k5_);
    tmp_ = y + h * (a61 * k1_ + a62 * k2_ + a63 * k3_ + a64 * k4_ + a65 * k5_);
    rhs_(t + h, tmp_, k6_);
    ynew_ = y + h * (b1 * k1_ + b3 * k3_ + b4 * k4_ + b5 * k5_ + b6 * k6_);
    rhs_(t + h, ynew_, k7_);
    stats_.evaluations += 6;

    double sum = 0.0;
    for (Eigen::Index i = 0; i < n; ++i) {
      const double err = h * (e1 * k1_(i) + e3 * k3_(i) + e4 * k4_(i) + e5 * k5_(i) + e6 * k6_(i) + e7 * k7_(i));
      const double sc = opt_.atol + opt_.rtol * std::max(std::fabs(y(i)), std::fabs(ynew_(i)));
      sum += (err / sc) * (err / sc);
    }
    const double err = n ? std::sqrt(sum / static_cast<double>(n)) : 0.0;
    if (!std::isfinite(err)) throw std::runtime_error("continuous integration: the state is no longer finite at t = " + std::to_string(t));
    // Standard controller: safety 0.9, growth limited to [0.2, 5] per step.
    const double factor = err == 0.0 ? 5.0 : std::clamp(0.9 * std::pow(err, -0.2), 0.2, 5.0);
    if (err <= 1.0) {
      ++stats_.accepted;
      t = last ? t1 : t + h;
      y.swap(ynew_);
      k1_.swap(k7_);
      // A step clipped to land on t1 says nothing about the step size that fits.
      if (!last || factor < 1.0) h_ = h * factor;
      if (last && factor >= 1.0) h_ = std::max(h_, h);
    } else {
      ++stats_.rejected;
      h_ = h * factor;
    }
    if (h_ < opt_.minStep)
      throw std::runtime_error("continuous integration: step size underflow at t = " + std::to_string(t));
  }
  haveK1_ = true;
  k1Time_ = t1;
}

}  // namespace obsctl::reference
