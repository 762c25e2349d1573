// The CI-sized Table I sweep: the C/D pattern of every method, and every D justified.
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <set>
#include <sstream>

#include "polytope/polytope.hpp"
#include "spec/spec.hpp"
#include "sweep/format.hpp"
#include "sweep/sweep.hpp"
#include "independent_limit.hpp"

namespace obsctl::sweep {
namespace {

const std::string kTable1 = OBSCTL_SOURCE_DIR "/specs/table1.toml";

// Run once for the whole suite: it is the slow part.
const SweepResult& ciSweep() {
  static const SweepResult result = [] {
    const auto solver = solver::makeCsdpSolver();
    return runSweep(kTable1, "gamma", {3.33, 333.0, 333300.0}, *solver, solver::SdpOptions{}, nullptr);
  }();
  return result;
}

std::string key(const MethodOutcome& o) { return o.method + " " + o.step; }

std::map<std::string, std::string> pattern(const SweepPoint& p) {
  std::map<std::string, std::string> out;
  for (const auto& o : p.outcomes) out[key(o)] = verdictLetter(o.verdict);
  return out;
}

using test::independentLimit;

// Table I's pattern as docs/method.md states it: the DMVT LMIs and the structured
// S-procedure are strictly feasible at every gamma (C); the classical Lipschitz observer and
// controller need gamma below sigma_min(A N_C) and sigma_min(A^T N_B), so they are C below
// their limit (the test's gamma = 3.33 is below the observer's) and D at or above it.
// Where obsctl does not reproduce docs/method.md (measured: DMVT steps 1 and 2 at 333300 solve but
// their exact relative margins, 4.5e-14 and 2.9e-13, stay below verify_margin = 1e-9, and no
// certificate for those gains reaches it (synth::marginCeiling: 7.6e-11 and 5.2e-13); the
// S-procedure observer at 333300 gets only CSDP's claim of infeasibility, whose certificate
// fails the exact check) the cell must say D? (no conclusion): never a D it cannot prove.
TEST(Sweep, TableOnePattern) {
  const SweepResult& r = ciSweep();
  ASSERT_EQ(r.points.size(), 3u);
  const Spec spec = loadSpec(kTable1);
  const Polytope poly = buildPolytope(spec);
  const double observerLimit = independentLimit(spec.A, poly.C);
  const double controllerLimit = independentLimit(spec.A.transpose(), spec.B.transpose());
  EXPECT_NEAR(r.points[0].limits.observer, observerLimit, 1e-9);
  EXPECT_NEAR(r.points[0].limits.controller, controllerLimit, 1e-9);
  // Where obsctl falls short of docs/method.md: at 333300 the DMVT certificates are proven exactly
  // but thinner than verify_margin (C*), and CSDP's claim against the S-procedure observer
  // fails the exact check (D?). A change in either is news.
  const std::map<std::pair<std::string, double>, std::string> knownGaps{
      {{"dmvt 1", 333300.0}, "C*"}, {{"dmvt 2", 333300.0}, "C*"}, {{"s-procedure observer", 333300.0}, "D?"}};
  for (const SweepPoint& p : r.points) {
    const auto cells = pattern(p);
    const auto expect = [&](const std::string& method, const std::string& letter) {
      const std::string at = method + " at gamma " + std::to_string(p.value);
      const auto gap = knownGaps.find({method, p.value});
      if (gap != knownGaps.end())
        EXPECT_EQ(cells.at(method), gap->second) << at << ": docs/method.md expects " << letter << "; a change here is news";
      else
        EXPECT_EQ(cells.at(method), letter) << at;
    };
    expect("dmvt 1", "C");
    expect("dmvt 2", "C");
    expect("s-procedure observer", "C");
    expect("s-procedure controller", "C");
    expect("lipschitz observer", p.value < observerLimit ? "C" : "D");
    expect("lipschitz controller", p.value < controllerLimit ? "C" : "D");
  }
}

TEST(Sweep, EveryDIsJustifiedAndEveryCIsProven) {
  for (const SweepPoint& p : ciSweep().points)
    for (const MethodOutcome& o : p.outcomes) {
      const std::string where = key(o) + " at gamma " + std::to_string(p.value) + ": " + o.reason;
      if (verdictLetter(o.verdict) == "D") {
        EXPECT_TRUE(isGenuine(o.verdict)) << where;
        EXPECT_FALSE(o.reason.empty()) << where;
      }
      if (o.verdict == Verdict::Certified) {
        EXPECT_GT(o.margin, 0.0) << where;
      }
      if (o.verdict == Verdict::CertifiedThin) {
        EXPECT_GT(o.margin, 0.0) << where;
        EXPECT_LT(o.margin, 1e-9) << where << " (table1.toml's verify_margin)";
      }
      // A CSDP claim of infeasibility counts only with its certificate proven exactly.
      if (o.verdict == Verdict::Infeasible) {
        EXPECT_NE(o.reason.find("checked exactly"), std::string::npos) << where;
      }
      // Past the analytic limit the classical D rests on it, whatever the solver said.
      if (o.method == "lipschitz" && p.value > 6.0) {
        EXPECT_EQ(o.verdict, Verdict::BeyondLimit) << where;
      }
    }
}

TEST(Sweep, ClassicalControllerAtTheSmallestGammaIsAlreadyBeyondItsLimit) {
  const SweepPoint& p = ciSweep().points[0];
  EXPECT_LT(p.limits.controller, 3.33);
  EXPECT_GT(p.limits.observer, 3.33);
}

TEST(Sweep, GainsGrowWithGammaAndAreReported) {
  const SweepResult& r = ciSweep();
  const auto find = [](const SweepPoint& p, const std::string& k) {
    for (const auto& o : p.outcomes)
      if (key(o) == k) return o;
    return MethodOutcome{};
  };
  const MethodOutcome lo = find(r.points[0], "s-procedure controller");
  const MethodOutcome hi = find(r.points[2], "s-procedure controller");
  ASSERT_GT(lo.normK, 0.0);
  EXPECT_GT(hi.normK, 1e3 * lo.normK);
  EXPECT_GT(find(r.points[0], "dmvt 2").normL, 0.0);
}

std::vector<std::string> csvFields(const std::string& line) {
  std::vector<std::string> out(1);
  bool quoted = false;
  for (std::size_t i = 0; i < line.size(); ++i) {
    const char c = line[i];
    if (quoted && c == '"' && i + 1 < line.size() && line[i + 1] == '"') out.back() += c, ++i;
    else if (c == '"') quoted = !quoted;
    else if (c == ',' && !quoted) out.emplace_back();
    else out.back() += c;
  }
  return out;
}

TEST(Sweep, CsvHasOneRowPerValueMethodAndStep) {
  std::istringstream in(toCsv(ciSweep()));
  std::string line;
  ASSERT_TRUE(std::getline(in, line));
  const std::vector<std::string> header = csvFields(line);
  EXPECT_EQ(header.front(), "parameter");
  EXPECT_EQ(header.back(), "reason");
  int rows = 0;
  while (std::getline(in, line)) {
    const std::vector<std::string> f = csvFields(line);
    ASSERT_EQ(f.size(), header.size()) << line;
    EXPECT_EQ(f[0], "gamma");
    EXPECT_TRUE(f[7] == "C" || f[7] == "C*" || f[7] == "D" || f[7] == "D?" || f[7] == "-" || f[7] == "n/a") << line;
    if (f[7] == "D") {
      EXPECT_TRUE(f[8] == "infeasible" || f[8] == "analytic-limit") << line;
    }
    ++rows;
  }
  EXPECT_EQ(rows, 3 * 6);
}

TEST(Sweep, MarkdownHasTheGridAndTheDetails) {
  const std::string md = toMarkdown(ciSweep());
  EXPECT_NE(md.find("| method | gamma = 3.33 | gamma = 333 | gamma = 333300 | "), std::string::npos) << md;
  EXPECT_NE(md.find("| lipschitz observer | C | D | D | "), std::string::npos) << md;
  EXPECT_NE(md.find("sigma_min(A N_C) = 5.8457"), std::string::npos) << md;
  int detailRows = 0;
  for (std::size_t at = md.find("\n| 3"); at != std::string::npos; at = md.find("\n| 3", at + 1)) ++detailRows;
  EXPECT_EQ(detailRows, 3 * 6);
}

}  // namespace
}  // namespace obsctl::sweep
