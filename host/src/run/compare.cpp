#include "run/compare.hpp"

#include <cmath>
#include <cstdio>
#include <map>

#include "spec/input_error.hpp"

namespace obsctl::run {

namespace {

// The signals of a sample in column order, with their names.
struct Signals {
  std::vector<std::string> names;
  static Signals of(const trajectory::Trajectory& t) {
    Signals s;
    const auto add = [&](const char* prefix, int count) {
      for (int i = 1; i <= count; ++i) s.names.push_back(prefix + std::to_string(i));
    };
    add("x", t.n);
    add("xhat", t.n);
    add("u", t.m);
    add("y", t.p);
    return s;
  }
};

std::vector<double> values(const trajectory::Sample& s) {
  std::vector<double> v;
  for (const auto* part : {&s.x, &s.xhat, &s.u, &s.y}) v.insert(v.end(), part->begin(), part->end());
  return v;
}

}  // namespace

bool Comparison::over() const {
  for (const SignalError& s : signals)
    if (s.firstStepOver) return true;
  return false;
}

Comparison compareTrajectories(const trajectory::Trajectory& a, const trajectory::Trajectory& b, double tol,
                               const std::string& pathA, const std::string& pathB) {
  if (a.n != b.n || a.m != b.m || a.p != b.p)
    throw InputError(pathB, "header",
                     "n, m, p = " + std::to_string(b.n) + ", " + std::to_string(b.m) + ", " + std::to_string(b.p) +
                         " but " + pathA + " has " + std::to_string(a.n) + ", " + std::to_string(a.m) + ", " +
                         std::to_string(a.p));
  // Matched on step, not on row: a decimated or partly lost stream still compares with a
  // reference that has every step. A repeated step (after a RESET) keeps its first row.
  std::map<std::uint32_t, const trajectory::Sample*> byStep;
  for (const auto& s : b.samples) byStep.emplace(s.step, &s);
  const Signals names = Signals::of(a);
  Comparison c;
  for (const std::string& name : names.names) {
    SignalError e;
    e.name = name;
    c.signals.push_back(e);
  }

  std::vector<std::pair<const trajectory::Sample*, const trajectory::Sample*>> pairs;
  std::map<std::uint32_t, bool> seenA;
  for (const auto& s : a.samples) {
    if (!seenA.emplace(s.step, true).second) continue;
    const auto it = byStep.find(s.step);
    if (it == byStep.end()) {
      ++c.onlyA;
      continue;
    }
    pairs.emplace_back(&s, it->second);
  }
  c.matched = pairs.size();
  c.onlyB = byStep.size() - c.matched;
  if (pairs.empty()) throw InputError(pathB, "step", "no step in common with " + pathA);

  // The peak comes first: the tolerance is relative to the whole signal, not to a prefix.
  for (const auto& [sa, sb] : pairs) {
    const auto va = values(*sa);
    for (std::size_t i = 0; i < va.size(); ++i) c.signals[i].peak = std::max(c.signals[i].peak, std::fabs(va[i]));
  }
  for (const auto& [sa, sb] : pairs) {
    const auto va = values(*sa);
    const auto vb = values(*sb);
    for (std::size_t i = 0; i < va.size(); ++i) {
      SignalError& e = c.signals[i];
      // NaN on either side counts as an infinite error.
      const double err = std::isnan(va[i]) || std::isnan(vb[i]) ? INFINITY : std::fabs(va[i] - vb[i]);
      if (err > e.maxAbsError) {
        e.maxAbsError = err;
        e.maxAbsErrorStep = sa->step;
      }
      if (!e.firstStepOver && err > tol * e.peak) e.firstStepOver = sa->step;
    }
  }
  for (SignalError& e : c.signals) e.relativeError = e.peak > 0 ? e.maxAbsError / e.peak : e.maxAbsError;
  return c;
}

std::string formatComparison(const Comparison& c, double tol) {
  char buf[256];
  std::snprintf(buf, sizeof buf, "%zu steps compared (%zu only in A, %zu only in B), tolerance %g of each peak\n",
                c.matched, c.onlyA, c.onlyB, tol);
  std::string out = buf;
  std::snprintf(buf, sizeof buf, "%-8s %14s %10s %14s %12s  %s\n", "signal", "max abs error", "at step", "peak",
                "rel to peak", "first step over");
  out += buf;
  for (const SignalError& e : c.signals) {
    const std::string first = e.firstStepOver ? std::to_string(*e.firstStepOver) : "-";
    std::snprintf(buf, sizeof buf, "%-8s %14.6g %10lu %14.6g %12.6g  %s\n", e.name.c_str(), e.maxAbsError,
                  static_cast<unsigned long>(e.maxAbsErrorStep), e.peak, e.relativeError, first.c_str());
    out += buf;
  }
  out += c.over() ? "over tolerance\n" : "within tolerance\n";
  return out;
}

}  // namespace obsctl::run
