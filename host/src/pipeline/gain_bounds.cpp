#include "pipeline/gain_bounds.hpp"

#include <sstream>

namespace obsctl::pipeline {

std::vector<std::string> gainBoundViolations(const Spec& spec, const Eigen::MatrixXd& K, const Eigen::MatrixXd& L) {
  std::vector<std::string> out;
  const auto check = [&](const char* name, const Eigen::MatrixXd& gain, const char* field, double bound) {
    const double norm = gain.operatorNorm();
    if (norm <= bound) return;
    std::ostringstream line;
    line.precision(6);
    line << "||" << name << "||_2 = " << norm << " exceeds " << field << " = " << bound;
    out.push_back(line.str());
  };
  check("K", K, "design.K_max", spec.design.maxGainK);
  check("L", L, "design.L_max", spec.design.maxGainL);
  return out;
}

}  // namespace obsctl::pipeline
