#include "codegen/double_loop.hpp"

#include <cmath>
#include <cstdlib>
#include <stdexcept>

#include "codegen/header_writer.hpp"

namespace obsctl::codegen {
namespace {

// The value of a float literal of the header ("0.5f") as the C compiler reads it.
double literalValue(const std::string& text) {
  return static_cast<double>(std::strtof(text.substr(0, text.size() - 1).c_str(), nullptr));
}

}  // namespace

DoubleLoop::DoubleLoop(const Spec& spec, const Eigen::MatrixXd& K, const Eigen::MatrixXd& L)
    : n_(spec.n()), m_(spec.m()), p_(spec.p()), rate_(spec.firmware.rateHz), slots_{spec.n(), spec.m(), spec.p()} {
  if (spec.firmware.integrator != "euler") {
    notCovered_ = "firmware.integrator \"" + spec.firmware.integrator + "\": the in-process loop runs the Euler step only";
    return;
  }
  const HotPath h = hotPath(spec, K, L);
  const auto take = [this](const std::vector<symbolic::CExpr>& from, std::vector<symbolic::CProgram>& to) {
    for (const symbolic::CExpr& e : from) {
      if (e.foldsLibmCall() && notCovered_.empty())
        notCovered_ = "'" + e.text() + "' calls libm on a constant, which a C compiler may fold with other rounding";
      to.emplace_back(e);
    }
  };
  take(h.control, control_);
  take(h.plant, plant_);
  take(h.observer, observer_);
  take(h.gOfX, gOfX_);
  take(h.gOfXhat, gOfXhat_);
  for (std::size_t i = 0; i < h.dtBu.size(); ++i)
    if (h.dtBu[i]) {
      std::vector<symbolic::CProgram> one;
      take({*h.dtBu[i]}, one);
      dtBu_.emplace_back(static_cast<int>(i), one.front());
    }
  for (int i = 0; i < n_; ++i) {
    x0_.push_back(literalValue(floatLiteral(spec.design.x0(i))));
    xhat0_.push_back(literalValue(floatLiteral(spec.design.xhat0(i))));
  }
  for (const NoisePhase& s : noisePhases(spec))
    noise_.push_back({literalValue(s.amplitude), s.onF, s.inc0, s.dinc, s.dincFrac, s.steps});
}

void DoubleLoop::run(int scenario, std::uint32_t steps, const Row& row) const {
  if (!notCovered_.empty()) throw std::logic_error("DoubleLoop::run: " + notCovered_);
  if (scenario < 0 || static_cast<std::size_t>(scenario) >= noise_.size())
    throw std::invalid_argument("DoubleLoop::run: no scenario " + std::to_string(scenario));
  const HotSlots& s = slots_;
  const Noise& nz = noise_[static_cast<std::size_t>(scenario)];
  std::vector<double> v(static_cast<std::size_t>(s.size()), 0.0);
  std::vector<double> next(static_cast<std::size_t>(2 * n_));
  std::vector<double> record(static_cast<std::size_t>(2 * n_ + m_ + p_));
  const auto at = [&v](int slot) -> double& { return v[static_cast<std::size_t>(slot)]; };
  for (int i = 0; i < n_; ++i) {
    at(s.x(i)) = x0_[static_cast<std::size_t>(i)];
    at(s.xhat(i)) = xhat0_[static_cast<std::size_t>(i)];
  }
  // obsctl_noise_start, then obsctl_noise_advance once a step.
  std::uint32_t phase = 0, inc = nz.inc0, incFrac = 0, left = nz.steps;
  for (std::uint32_t k = 0; k < steps; ++k) {
    // obsctl_loop_step: u = -K xhat, y = g(x, u) (1 + a s), dt B u, the plant, the observer.
    for (int j = 0; j < m_; ++j) at(s.u(j)) = control_[static_cast<std::size_t>(j)].evaluate(v.data());
    for (int j = 0; j < p_; ++j) at(s.y(j)) = gOfX_[static_cast<std::size_t>(j)].evaluate(v.data());
    double nf = 1.0;
    if (nz.amplitude != 0.0) {
      const double sine = std::sin(static_cast<double>(phase) * (6.283185307179586 / 4294967296.0));
      const double ny = 1.0 + nz.amplitude * sine;
      for (int j = 0; j < p_; ++j) at(s.y(j)) *= ny;
      if (nz.onF) nf = ny;
    }
    at(s.nf()) = nf;
    for (const auto& [i, bu] : dtBu_) at(s.bu(i)) = bu.evaluate(v.data());
    for (int i = 0; i < n_; ++i) record[static_cast<std::size_t>(i)] = at(s.x(i));
    for (int i = 0; i < n_; ++i) record[static_cast<std::size_t>(n_ + i)] = at(s.xhat(i));
    for (int j = 0; j < m_; ++j) record[static_cast<std::size_t>(2 * n_ + j)] = at(s.u(j));
    for (int j = 0; j < p_; ++j) record[static_cast<std::size_t>(2 * n_ + m_ + j)] = at(s.y(j));
    row(k, record.data());
    for (int i = 0; i < n_; ++i) next[static_cast<std::size_t>(i)] = plant_[static_cast<std::size_t>(i)].evaluate(v.data());
    for (int j = 0; j < p_; ++j) at(s.e(j)) = at(s.y(j)) - gOfXhat_[static_cast<std::size_t>(j)].evaluate(v.data());
    for (int i = 0; i < n_; ++i)
      next[static_cast<std::size_t>(n_ + i)] = observer_[static_cast<std::size_t>(i)].evaluate(v.data());
    for (int i = 0; i < n_; ++i) {
      at(s.x(i)) = next[static_cast<std::size_t>(i)];
      at(s.xhat(i)) = next[static_cast<std::size_t>(n_ + i)];
    }
    phase += inc;
    if (nz.steps != 0) {
      if (--left == 0) {
        left = nz.steps;
        inc = nz.inc0;
        incFrac = 0;
      } else {
        const std::uint32_t f = incFrac + nz.dincFrac;
        inc += nz.dinc + (f < incFrac ? 1u : 0u);
        incFrac = f;
      }
    }
  }
}

trajectory::Trajectory DoubleLoop::trajectory(int scenario, std::uint32_t steps, std::uint32_t decimation) const {
  if (decimation == 0) throw std::invalid_argument("DoubleLoop::trajectory: decimation 0");
  trajectory::Trajectory t;
  t.n = n_;
  t.m = m_;
  t.p = p_;
  const auto n = static_cast<std::size_t>(n_), m = static_cast<std::size_t>(m_), p = static_cast<std::size_t>(p_);
  run(scenario, steps, [&](std::uint32_t step, const double* v) {
    if (step % decimation != 0) return;
    trajectory::Sample r;
    r.seq = static_cast<std::uint32_t>(t.samples.size());
    r.step = step;
    r.t = static_cast<double>(step) / rate_;
    r.x.assign(v, v + n);
    r.xhat.assign(v + n, v + 2 * n);
    r.u.assign(v + 2 * n, v + 2 * n + m);
    r.y.assign(v + 2 * n + m, v + 2 * n + m + p);
    t.samples.push_back(std::move(r));
  });
  return t;
}

}  // namespace obsctl::codegen
