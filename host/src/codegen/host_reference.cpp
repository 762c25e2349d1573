#include "codegen/host_reference.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

#include "codegen/header_writer.hpp"
#include "spec/noise_scenarios.hpp"

namespace obsctl::codegen {

reference::LoopHeader hostLoopHeader(const Spec& spec, const Eigen::MatrixXd& K, const Eigen::MatrixXd& L,
                                     reference::Precision precision, const Eigen::VectorXd* peaks) {
  // The header as the spec's firmware would get it, with the fixed step when asked for;
  // which step is compiled is chosen here, whatever the spec's firmware.arithmetic.
  Spec asBuilt = spec;
  const bool fixed = precision == reference::Precision::Fixed;
  asBuilt.firmware.arithmetic = fixed ? "fixed" : "float";
  reference::LoopHeader header;
  header.text = gainsHeader(asBuilt, K, L, fixed ? peaks : nullptr);
  header.n = spec.n();
  header.m = spec.m();
  header.p = spec.p();
  header.rateHz = spec.firmware.rateHz;
  return header;
}

std::uint32_t defaultPeakSteps(const Spec& spec) {
  return static_cast<std::uint32_t>(std::llround(10.0 * spec.firmware.rateHz));
}

Eigen::VectorXd loopPeaks(const Spec& spec, const Eigen::MatrixXd& K, const Eigen::MatrixXd& L, std::uint32_t steps,
                          const std::string& compiler) {
  const reference::DiscreteReference ref(hostLoopHeader(spec, K, L, reference::Precision::Double),
                                         reference::Precision::Double, {}, compiler);
  const int n = spec.n(), m = spec.m(), p = spec.p();
  Eigen::VectorXd peak = Eigen::VectorXd::Zero(n + m + p);
  std::vector<double> xhatU(static_cast<std::size_t>(n + m));
  for (std::size_t s = 0; s < noiseScenarios().size(); ++s) {
    const trajectory::Trajectory t = ref.run(static_cast<int>(s), steps, 1);
    for (const trajectory::Sample& row : t.samples) {
      for (int i = 0; i < n; ++i) {
        const auto k = static_cast<std::size_t>(i);
        peak(i) = std::max({peak(i), std::fabs(row.x[k]), std::fabs(row.xhat[k])});
        xhatU[k] = row.xhat[k];
      }
      for (int j = 0; j < m; ++j) {
        peak(n + j) = std::max(peak(n + j), std::fabs(row.u[static_cast<std::size_t>(j)]));
        xhatU[static_cast<std::size_t>(n + j)] = row.u[static_cast<std::size_t>(j)];
      }
      // The innovation e = y - g(xhat, u), as the step forms it.
      for (int j = 0; j < p; ++j) {
        const double e = row.y[static_cast<std::size_t>(j)] - spec.g[static_cast<std::size_t>(j)].evaluate(xhatU);
        peak(n + m + j) = std::max(peak(n + m + j), std::fabs(e));
      }
    }
  }
  return peak;
}

reference::DiscreteReference hostReference(const Spec& spec, const Eigen::MatrixXd& K, const Eigen::MatrixXd& L,
                                           reference::Precision precision, const std::string& compiler) {
  if (precision != reference::Precision::Fixed)
    return reference::DiscreteReference(hostLoopHeader(spec, K, L, precision), precision, {}, compiler);
  const Eigen::VectorXd peaks = loopPeaks(spec, K, L, defaultPeakSteps(spec), compiler);
  return hostReference(spec, K, L, peaks, compiler);
}

reference::DiscreteReference hostReference(const Spec& spec, const Eigen::MatrixXd& K, const Eigen::MatrixXd& L,
                                           const Eigen::VectorXd& peaks, const std::string& compiler) {
  return reference::DiscreteReference(hostLoopHeader(spec, K, L, reference::Precision::Fixed, &peaks),
                                      reference::Precision::Fixed, {}, compiler);
}

}  // namespace obsctl::codegen
