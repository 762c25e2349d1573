// The one step of a firmware build that runs the loop: the fixed-point formats are sized
// from the double reference's peaks. codegen calls reference here; reference never calls
// back into this library.
#include "codegen/firmware_build.hpp"
#include "reference/discrete_reference.hpp"

namespace obsctl::codegen {

Eigen::VectorXd fixedPointPeaks(const Spec& spec, const Eigen::MatrixXd& K, const Eigen::MatrixXd& L,
                                const std::string& compiler) {
  return reference::loopPeaks(spec, K, L, reference::defaultPeakSteps(spec), compiler);
}

FirmwareBuild firmwareBuild(const Spec& spec, const Eigen::MatrixXd& K, const Eigen::MatrixXd& L,
                            const std::vector<std::string>& caveats, const std::string& compiler) {
  if (spec.firmware.arithmetic != "fixed") return renderFirmwareBuild(spec, K, L, nullptr, caveats);
  const Eigen::VectorXd peaks = fixedPointPeaks(spec, K, L, compiler);
  return renderFirmwareBuild(spec, K, L, &peaks, caveats);
}

}  // namespace obsctl::codegen
