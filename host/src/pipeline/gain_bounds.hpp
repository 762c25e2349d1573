// The spec's K_max and L_max as a check on the gains themselves. The solver imposes them
// as LMIs it meets only to its own tolerance, and a gains file to audit comes from
// anywhere: synth and verify both hold the gains to the bounds after the fact.
#pragma once

#include <Eigen/Dense>
#include <string>
#include <vector>

#include "spec/spec.hpp"

namespace obsctl::pipeline {

// One line per bound exceeded ("||K||_2 = 966 exceeds design.K_max = 100"); empty when
// both hold.
std::vector<std::string> gainBoundViolations(const Spec& spec, const Eigen::MatrixXd& K, const Eigen::MatrixXd& L);

}  // namespace obsctl::pipeline
