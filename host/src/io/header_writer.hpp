// obsctl_gains.h: the only contract between the host and the firmware. Deterministic:
// the same spec and gains give the same bytes.
#pragma once

#include <Eigen/Dense>
#include <string>

#include "spec/spec.hpp"

namespace obsctl::io {

// Every float as a C literal that round-trips in 32-bit: 9 significant digits, 'f' suffix.
std::string floatLiteral(double value);

std::string gainsHeader(const Spec& spec, const Eigen::MatrixXd& K, const Eigen::MatrixXd& L);

}  // namespace obsctl::io
