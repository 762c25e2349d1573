#include "codegen/host_reference.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

#include "codegen/double_loop.hpp"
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

namespace {

// Peaks of the records of every scenario, however they are produced: x and xhat, u, and the
// innovation y - g(xhat, u) as the step forms it (from spec.g in double).
class PeakTally {
 public:
  explicit PeakTally(const Spec& spec) : n_(spec.n()), m_(spec.m()), p_(spec.p()), peak_(Eigen::VectorXd::Zero(n_ + m_ + p_)),
                                          xhatU_(static_cast<std::size_t>(n_ + m_)) {
    for (const symbolic::Expression& g : spec.g) g_.push_back(g.compiled());
  }
  // v: x, xhat, u, y (2n + m + p values).
  void add(const double* v) {
    for (int i = 0; i < n_; ++i) {
      peak_(i) = std::max({peak_(i), std::fabs(v[i]), std::fabs(v[n_ + i])});
      xhatU_[static_cast<std::size_t>(i)] = v[n_ + i];
    }
    for (int j = 0; j < m_; ++j) {
      peak_(n_ + j) = std::max(peak_(n_ + j), std::fabs(v[2 * n_ + j]));
      xhatU_[static_cast<std::size_t>(n_ + j)] = v[2 * n_ + j];
    }
    for (int j = 0; j < p_; ++j) {
      const double e = v[2 * n_ + m_ + j] - g_[static_cast<std::size_t>(j)](xhatU_.data());
      peak_(n_ + m_ + j) = std::max(peak_(n_ + m_ + j), std::fabs(e));
    }
  }
  const Eigen::VectorXd& peaks() const { return peak_; }

 private:
  int n_, m_, p_;
  Eigen::VectorXd peak_;
  std::vector<double> xhatU_;
  std::vector<symbolic::CompiledExpression> g_;
};

}  // namespace

Eigen::VectorXd loopPeaks(const Spec& spec, const Eigen::MatrixXd& K, const Eigen::MatrixXd& L, std::uint32_t steps,
                          const std::string& compiler) {
  const DoubleLoop loop(spec, K, L);
  if (!loop.notCovered().empty()) return compiledLoopPeaks(spec, K, L, steps, compiler);
  PeakTally tally(spec);
  for (std::size_t s = 0; s < noiseScenarios().size(); ++s)
    loop.run(static_cast<int>(s), steps, [&](std::uint32_t, const double* v) { tally.add(v); });
  return tally.peaks();
}

Eigen::VectorXd compiledLoopPeaks(const Spec& spec, const Eigen::MatrixXd& K, const Eigen::MatrixXd& L,
                                  std::uint32_t steps, const std::string& compiler) {
  const reference::DiscreteReference ref(hostLoopHeader(spec, K, L, reference::Precision::Double),
                                         reference::Precision::Double, {}, compiler);
  const int n = spec.n(), m = spec.m(), p = spec.p();
  PeakTally tally(spec);
  std::vector<double> v(static_cast<std::size_t>(2 * n + m + p));
  for (std::size_t s = 0; s < noiseScenarios().size(); ++s) {
    const trajectory::Trajectory t = ref.run(static_cast<int>(s), steps, 1);
    for (const trajectory::Sample& row : t.samples) {
      std::copy(row.x.begin(), row.x.end(), v.begin());
      std::copy(row.xhat.begin(), row.xhat.end(), v.begin() + n);
      std::copy(row.u.begin(), row.u.end(), v.begin() + 2 * n);
      std::copy(row.y.begin(), row.y.end(), v.begin() + 2 * n + m);
      tally.add(v.data());
    }
  }
  return tally.peaks();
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
