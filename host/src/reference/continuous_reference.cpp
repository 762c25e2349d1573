#include "reference/continuous_reference.hpp"

#include <stdexcept>
#include <vector>

#include "reference/noise_signal.hpp"

namespace obsctl::reference {
namespace {

// f and g of the spec over (x, u), with the entries of f that are identically zero
// skipped (they are most of f in a typical plant, and evaluate() walks a tree).
class Model {
 public:
  explicit Model(const Spec& spec) : spec_(spec), n_(spec.n()), m_(spec.m()), values_(static_cast<std::size_t>(n_ + m_)) {
    for (std::size_t i = 0; i < spec.f.size(); ++i)
      if (!(spec.f[i].isConstant() && spec.f[i].evaluate({}) == 0.0)) activeF_.push_back(i);
  }

  void f(const Eigen::VectorXd& x, const Eigen::VectorXd& u, Eigen::VectorXd& out) {
    load(x, u);
    out.setZero(n_);
    for (std::size_t i : activeF_) out(static_cast<Eigen::Index>(i)) = spec_.f[i].evaluate(values_);
  }
  void g(const Eigen::VectorXd& x, const Eigen::VectorXd& u, Eigen::VectorXd& out) {
    load(x, u);
    out.resize(spec_.p());
    for (std::size_t i = 0; i < spec_.g.size(); ++i) out(static_cast<Eigen::Index>(i)) = spec_.g[i].evaluate(values_);
  }

 private:
  void load(const Eigen::VectorXd& x, const Eigen::VectorXd& u) {
    for (int i = 0; i < n_; ++i) values_[static_cast<std::size_t>(i)] = x(i);
    for (int i = 0; i < m_; ++i) values_[static_cast<std::size_t>(n_ + i)] = u(i);
  }
  const Spec& spec_;
  int n_, m_;
  std::vector<double> values_;
  std::vector<std::size_t> activeF_;
};

std::vector<double> toStd(const Eigen::VectorXd& v) { return std::vector<double>(v.data(), v.data() + v.size()); }

}  // namespace

trajectory::Trajectory runContinuous(const Spec& spec, const Eigen::MatrixXd& K, const Eigen::MatrixXd& L,
                                     const ContinuousOptions& options, Dopri5Stats* stats) {
  if (options.scenario < 0 || options.scenario >= static_cast<int>(noiseScenarios().size()) || options.decimation == 0)
    throw std::invalid_argument("continuous reference: bad scenario or decimation 0");
  const int n = spec.n();
  const NoiseSignal noise(noiseScenarios()[static_cast<std::size_t>(options.scenario)]);
  Model model(spec);
  // The plant integrates its own model ([plant.true]); the observer the design's.
  const Spec plantSpec = plantModel(spec);
  Model plant(plantSpec);
  Eigen::VectorXd fx(n), fxh(n), gx, gxh, u(spec.m());

  const auto rhs = [&](double t, const Eigen::VectorXd& z, Eigen::VectorXd& dz) {
    const Eigen::VectorXd x = z.head(n), xh = z.tail(n);
    u = -K * xh;
    const double nz = noise.factor(t);
    plant.f(x, u, fx);
    model.f(xh, u, fxh);
    model.g(x, u, gx);
    model.g(xh, u, gxh);
    const Eigen::VectorXd bu = spec.B * u;
    dz.resize(2 * n);
    dz.head(n) = plantSpec.A * x + bu + (noise.onF() ? nz : 1.0) * fx;
    dz.tail(n) = spec.A * xh + bu + fxh + L * (gx * nz - gxh);
  };
  Dopri5 solver(rhs, options.integrator);

  trajectory::Trajectory out;
  out.n = n;
  out.m = spec.m();
  out.p = spec.p();
  Eigen::VectorXd z(2 * n);
  z << spec.design.x0, spec.design.xhat0;
  const double rate = spec.firmware.rateHz;
  double tPrev = 0.0;
  for (std::uint32_t k = 0; k < options.steps; k += options.decimation) {
    const double t = static_cast<double>(k) / rate;
    if (t > tPrev) solver.advance(tPrev, t, z);
    tPrev = t;
    trajectory::Sample s;
    s.seq = static_cast<std::uint32_t>(out.samples.size());
    s.step = k;
    s.t = t;
    const Eigen::VectorXd x = z.head(n), xh = z.tail(n);
    u = -K * xh;
    model.g(x, u, gx);
    gx *= noise.factor(t);
    s.x = toStd(x);
    s.xhat = toStd(xh);
    s.u = toStd(u);
    s.y = toStd(gx);
    out.samples.push_back(std::move(s));
    if (options.steps - k <= options.decimation) break;  // k + decimation would wrap or pass the end
  }
  if (stats) *stats = solver.stats();
  return out;
}

}  // namespace obsctl::reference
