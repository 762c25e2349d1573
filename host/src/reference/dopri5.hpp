// Dormand-Prince 5(4) with adaptive steps (Hairer, Norsett, Wanner, Solving ODEs I,
// II.5): the high-accuracy integrator of `obsctl simulate --continuous`. Small and
// dependency-free; the error norm is the RMS of err_i / (atol + rtol max(|y_i|, |ynew_i|)).
#pragma once

#include <Eigen/Dense>
#include <cstdint>
#include <functional>

namespace obsctl::reference {

struct Dopri5Options {
  double rtol = 1e-10;
  double atol = 1e-10;
  double initialStep = 1e-4;
  double minStep = 1e-14;  // below this the integration has failed (stiff or singular)
};

struct Dopri5Stats {
  std::uint64_t accepted = 0;
  std::uint64_t rejected = 0;
  std::uint64_t evaluations = 0;
};

class Dopri5 {
 public:
  using Rhs = std::function<void(double t, const Eigen::VectorXd& y, Eigen::VectorXd& dydt)>;

  Dopri5(Rhs rhs, const Dopri5Options& options = {});

  // Advances y from t0 to exactly t1 (> t0), steps clipped to land on t1; the step size
  // carries over between calls. Throws std::runtime_error when the step underflows or the
  // state stops being finite.
  void advance(double t0, double t1, Eigen::VectorXd& y);
  const Dopri5Stats& stats() const { return stats_; }

 private:
  Rhs rhs_;
  Dopri5Options opt_;
  double h_;
  Dopri5Stats stats_;
  Eigen::VectorXd k1_, k2_, k3_, k4_, k5_, k6_, k7_, tmp_, ynew_;
  bool haveK1_ = false;  // first-same-as-last: k7 of an accepted step is k1 of the next
  double k1Time_ = 0.0;
};

}  // namespace obsctl::reference
