// What a run's steps add up to in its record, one step at a time: the same sums for a run
// of the host loop and for one of the firmware under simavr.
#pragma once

#include <Eigen/Dense>
#include <cstdint>

#include "campaign/record.hpp"

namespace obsctl::campaign {

class Tally {
 public:
  // M: the cost weight on [x; u]; band: |x| within band (absolute) counts as converged.
  // stride: the steps are every stride-th (a firmware streams one in stride), each standing
  // for the stride steps from it in the cost, and the time to the band is that of the
  // first one seen inside it (so at most (stride - 1) dt late).
  Tally(const Eigen::MatrixXd& M, int n, int m, double dt, double band, std::uint32_t stride = 1)
      : M_(M), n_(n), m_(m), dt_(dt), band_(band), stride_(stride) {}

  void step(std::uint32_t step, const double* x, const double* xhat, const double* u);
  std::uint32_t steps() const { return count_; }  // seen so far
  // converged, final |x|, |e|, peak |u|, cost and time to the band into r.
  void finish(Record& r) const;

 private:
  const Eigen::MatrixXd& M_;
  int n_, m_;
  double dt_, band_;
  std::uint32_t stride_;
  long lastOutside_ = -1;  // last step with |x| outside the band (or not finite)
  std::uint32_t last_ = 0, count_ = 0;
  double finalX_ = 0.0, finalE_ = 0.0, peakU_ = 0.0, cost_ = 0.0;
};

}  // namespace obsctl::campaign
