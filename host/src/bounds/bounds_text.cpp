#include "bounds/bounds_text.hpp"

#include <cmath>
#include <iomanip>
#include <nlohmann/json.hpp>
#include <sstream>

#include "io/json_text.hpp"

namespace obsctl::bounds {
namespace {

using nlohmann::json;

std::string num(double v, int digits = 4) {
  std::ostringstream s;
  s << std::setprecision(digits) << v;
  return s.str();
}

std::string stateName(const Spec& spec, int i) {
  const int n = spec.n();
  return i < n ? "x" + std::to_string(i + 1) : "e" + std::to_string(i - n + 1);
}

// The peak a bound is compared with: the reference's largest |x_i| (or |xhat_i|) for x_i,
// the start's |x0_i - xhat0_i| for e_i.
double peakOf(const Spec& spec, const Eigen::VectorXd& peaks, int i) {
  const int n = spec.n();
  return i < n ? peaks(i) : std::fabs(spec.design.x0(i - n) - spec.design.xhat0(i - n));
}

std::string range(const AmplitudeRange& r) {
  if (r.refused == 0.0) return r.withOneP ? "none with that one P" : "none (not certified without noise)";
  if (r.withOneP)
    return num(r.proven) + (r.refused < 1.0 ? " (with that one P; it fails at " + num(r.refused) + ")" : " (with that one P: the whole search range)");
  return num(r.proven) + (r.refused < 1.0 ? " (" + num(r.refused) + " not certified)" : " (the whole search range)");
}

}  // namespace

void printFixedPointBounds(std::ostream& out, const Spec& spec, const std::vector<ScenarioBound>& all,
                           const Eigen::VectorXd& peaks) {
  if (all.empty()) return;
  out << "fixed-point ultimate bound at " << spec.firmware.rateHz << " Hz (V = z^T P z, z = (x, x - xhat), exact check):\n";
  for (const ScenarioBound& b : all) {
    const UltimateBound& u = b.bound;
    out << "  " << b.scenario << (b.noise.amplitudeY > 0 ? " (noise " + num(b.noise.amplitudeY, 6) + (b.noise.onF ? " on y and f)" : " on y)") : "") << ": ";
    if (!b.decay.proven) {
      out << "not proven: " << u.failure << "\n";
      continue;
    }
    out << "V(z+) <= " << num(u.rho, 8) << " V(z) at every vertex; rounding ||w||_P <= " << num(u.noiseNorm) << " + "
        << num(u.kappa) << " sqrt(V)";
    if (!u.proven) {
      out << "; no bound: " << u.failure << "\n";
      continue;
    }
    out << "\n    invariant {V <= " << num(u.c) << "}, approached from every start with V <= " << num(u.cValid)
        << " (no state saturates); the spec's start V = " << num(u.v0) << (u.startInside ? " is inside" : " is NOT inside") << "\n    ";
    for (std::size_t i = 0; i < u.bound.size(); ++i)
      out << (i ? ", " : "") << "|" << stateName(spec, static_cast<int>(i)) << "| <= " << num(u.bound[i], 3) << " ("
          << num(u.bound[i] / peakOf(spec, peaks, static_cast<int>(i)), 2) << " of peak)";
    out << "\n";
  }
}

void printNoiseReport(std::ostream& out, const Spec& spec, const NoiseReport& r) {
  out << "noise as polytope coordinates (y, and f where the scenario says, times 1 + a s, |s| <= 1, every sequence):\n";
  if (!r.notCovered.empty()) {
    out << "  not modelled: " << r.notCovered << "\n";
    return;
  }
  for (const NoiseVerdict& v : r.scenarios) {
    if (v.noise.amplitudeY == 0.0) continue;
    out << "  " << v.scenario << " (a = " << v.noise.amplitudeY << (v.noise.onF ? ", y and f" : ", y") << "): continuous "
        << (v.continuous ? "certified" : "not certified") << ", Euler at " << spec.firmware.rateHz << " Hz "
        << (v.discrete ? "certified" : "not certified") << "\n";
  }
  if (r.yContinuous.withOneP)
    out << "  (proven exactly with one P common to every scenario; the largest a with any P is searched by obsctl report)\n";
  out << "  largest certified a, noise on y: continuous " << range(r.yContinuous) << ", Euler " << range(r.yDiscrete) << "\n";
  out << "  largest certified a, noise on y and f: continuous " << range(r.yfContinuous) << ", Euler " << range(r.yfDiscrete) << "\n";
}

void printRegion(std::ostream& out, const ProvenRegion& r) {
  const std::pair<const char*, const RegionLevel*> levels[] = {{"continuous", &r.continuous},
                                                                       {"Euler at rate_hz", &r.discrete}};
  for (const auto& [what, level] : levels) {
    out << "proven region (" << what << "): ";
    if (!level->proven) {
      out << "none: " << level->failure << "\n";
      continue;
    }
    out << "every start with V(x0, x0 - xhat0) <= " << num(level->c, 6)
        << " converges, x and xhat staying in the box (exact); the spec's x0, xhat0: V = " << num(level->v0, 6)
        << (level->startInside ? ", inside" : ", NOT inside") << "\n";
  }
}

std::string loopBoundsJson(const Spec& spec, const std::vector<ScenarioBound>& all, const Eigen::VectorXd& peaks,
                           const NoiseReport* noise, const ProvenRegion* region) {
  json doc = json::object();
  if (region != nullptr) {
    auto level = [](const RegionLevel& l) {
      json j = {{"proven", l.proven}, {"failure", l.failure}, {"c", l.c}, {"v0", l.v0}, {"start_inside", l.startInside}};
      if (l.proven) {
        j["P"] = io::matrixRows(l.P.toLongDouble().cast<double>());
      }
      return j;
    };
    doc["proven_region"] = {{"continuous", level(region->continuous)}, {"discrete", level(region->discrete)}};
  }
  if (!all.empty()) {
    json list = json::array();
    for (const ScenarioBound& b : all) {
      const UltimateBound& u = b.bound;
      json e = {{"scenario", b.scenario}, {"noise_amplitude", b.noise.amplitudeY}, {"noise_on_f", b.noise.onF},
                {"proven", u.proven}, {"failure", u.failure}, {"rho", u.rho}, {"kappa", u.kappa},
                {"rounding_norm", u.noiseNorm}, {"delta", u.delta}, {"c", u.c}, {"c_valid", u.cValid},
                {"v0", u.v0}, {"start_inside", u.startInside}};
      json bound = json::object(), ratio = json::object();
      for (std::size_t i = 0; i < u.bound.size(); ++i) {
        bound[stateName(spec, static_cast<int>(i))] = u.bound[i];
        ratio[stateName(spec, static_cast<int>(i))] = u.bound[i] / peakOf(spec, peaks, static_cast<int>(i));
      }
      e["bound"] = bound;
      if (b.decay.proven) {  // the proven P (doubles taken exactly), so a test can evaluate V
        e["P"] = io::matrixRows(b.decay.P.toLongDouble().cast<double>());
      }
      e["ratio_to_peak"] = ratio;
      list.push_back(e);
    }
    doc["fixed_point_bound"] = {{"rate_hz", spec.firmware.rateHz}, {"scenarios", list}};
  }
  if (noise != nullptr) {
    json n = {{"not_covered", noise->notCovered}};
    json list = json::array();
    for (const NoiseVerdict& v : noise->scenarios)
      list.push_back({{"scenario", v.scenario}, {"amplitude", v.noise.amplitudeY}, {"on_f", v.noise.onF},
                      {"continuous", v.continuous}, {"discrete", v.discrete}});
    n["scenarios"] = list;
    auto amp = [](const AmplitudeRange& r) {
      return json{{"proven", r.proven}, {"refused", r.refused}, {"with_one_p", r.withOneP}};
    };
    n["largest_amplitude"] = {{"y", {{"continuous", amp(noise->yContinuous)}, {"discrete", amp(noise->yDiscrete)}}},
                              {"y_and_f", {{"continuous", amp(noise->yfContinuous)}, {"discrete", amp(noise->yfDiscrete)}}}};
    doc["noise"] = n;
  }
  return doc.dump();
}

}  // namespace obsctl::bounds
