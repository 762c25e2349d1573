#include "campaign/draw.hpp"

#include <algorithm>
#include <cmath>

#include "spec/noise_scenarios.hpp"

namespace obsctl::campaign {

std::uint64_t Random::next() {
  std::uint64_t z = (state_ += 0x9E3779B97F4A7C15ull);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

double Random::uniform() { return static_cast<double>(next() >> 11) * 0x1.0p-53; }

double Random::normal() {
  // 1 - uniform() is in (0, 1], so the logarithm is finite.
  const double r = std::sqrt(-2.0 * std::log(1.0 - uniform()));
  return r * std::cos(2.0 * M_PI * uniform());
}

double Random::draw(const Distribution& d) {
  if (d.kind == Distribution::Kind::Uniform) return d.a + (d.b - d.a) * uniform();
  return d.a + d.b * normal();
}

std::uint64_t runSeed(std::uint64_t campaignSeed, long index) {
  Random mix(campaignSeed);
  const std::uint64_t a = mix.next();
  Random again(a ^ (static_cast<std::uint64_t>(index) * 0xD1B54A32D192ED03ull));
  return again.next();
}

RunInputs drawRun(const Campaign& c, const Spec& spec, long index) {
  RunInputs in;
  in.index = index;
  in.seed = runSeed(c.seed, index);
  Random rng(in.seed);
  // A fixed order of draws, whatever the campaign declares: x0, xhat0, the mismatches,
  // the scenario, the amplitude.
  const auto start = [&](const StartDistribution& d, const Eigen::VectorXd& design) {
    Eigen::VectorXd v = design;
    if (d.drawn)
      for (Eigen::Index i = 0; i < v.size(); ++i) v(i) = rng.draw(d.perState[static_cast<std::size_t>(i)]);
    return v;
  };
  in.x0 = start(c.x0, spec.design.x0);
  in.xhat0 = start(c.xhat0, spec.design.xhat0);
  for (const Mismatch& m : c.mismatch) {
    double d = rng.draw(m.relative);
    if (m.levels >= 2 && m.relative.hi() > m.relative.lo()) {
      const double lo = m.relative.lo(), hi = m.relative.hi(), step = (hi - lo) / (m.levels - 1);
      const double k = std::clamp(std::round((d - lo) / step), 0.0, static_cast<double>(m.levels - 1));
      d = lo + k * step;
    }
    in.mismatch.push_back(d);
  }
  const auto k = static_cast<std::size_t>(std::floor(rng.uniform() * static_cast<double>(c.scenarios.size())));
  in.scenario = c.scenarios[std::min(k, c.scenarios.size() - 1)];
  // A normal factor is clipped at 0: a negative amplitude is the same noise, phase-shifted.
  const double factor = c.amplitude ? std::max(0.0, rng.draw(*c.amplitude)) : 1.0;
  in.amplitude = noiseScenarios()[static_cast<std::size_t>(noiseScenarioIndex(in.scenario))].amplitude * factor;
  return in;
}

}  // namespace obsctl::campaign
