// `obsctl simulate --hil`: a HIL run with the chip replaced by its own arithmetic on the
// host (the observer and controller of common/loop in float, table sin included), the
// plant in double, in HIL timing. What firmware/hil under `obsctl hil` must reproduce
// when no deadline is missed.
#pragma once

#include <Eigen/Dense>
#include <cstdint>
#include <string>

#include "hil/hil_loop.hpp"
#include "spec/spec.hpp"

namespace obsctl::hil {

// Throws reference::CompileError when the host compiler fails.
// ySteps: which y the chip's observer used at each tick, from a real run's timing CSV
// (empty: y_k at tick k).
HilRun simulateHil(const Spec& spec, const Eigen::MatrixXd& K, const Eigen::MatrixXd& L, int scenario,
                   std::uint32_t steps, const std::string& compiler = {}, std::vector<std::uint32_t> ySteps = {});

}  // namespace obsctl::hil
