// Exact proof of a baseline's certificate in the original coordinates: the LMI block is
// rebuilt in rational arithmetic from the double solution (gains, Lyapunov matrix,
// multipliers) and its sign proven by an exact LDL^T, as for the DMVT certificates.
#pragma once

#include <Eigen/Dense>
#include <string>

#include "sweep/sector_model.hpp"

namespace obsctl::sweep {

struct SectorProof {
  bool proven = false;
  double margin = -1.0;          // proven: block <= -margin I; < 0 when not proven
  double relativeMargin = -1.0;  // margin / ||block||_F
  std::string failure;           // empty when proven
};

// [[He(P (A - L C)) + G^T T G, P E], [E^T P, -T]] < 0 and P > 0.
SectorProof proveObserver(const SectorModel& m, const Eigen::MatrixXd& P, const Eigen::MatrixXd& L,
                          const Eigen::MatrixXd& T, double requiredRelativeMargin);
// [[He((A - B K) W) + E M E^T, W G^T], [G W, -M]] < 0 and W > 0 (P = W^-1, exactly).
SectorProof proveController(const SectorModel& m, const Eigen::MatrixXd& W, const Eigen::MatrixXd& K,
                            const Eigen::MatrixXd& M, double requiredRelativeMargin);

}  // namespace obsctl::sweep
