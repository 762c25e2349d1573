#include "report/table_claims.hpp"

#include <cmath>
#include <ostream>

#include "sweep/format.hpp"

namespace obsctl::report {
namespace {

const sweep::SweepPoint* pointAt(const sweep::SweepResult& r, double value) {
  for (const sweep::SweepPoint& p : r.points)
    if (std::fabs(p.value - value) <= 1e-12 * std::max(1.0, std::fabs(value))) return &p;
  return nullptr;
}

std::string letter(const sweep::MethodOutcome* o) { return o == nullptr ? "?" : sweep::verdictLetter(o->verdict); }

bool certified(const sweep::MethodOutcome* o) { return o != nullptr && sweep::isFeasible(o->verdict); }
bool provenNone(const sweep::MethodOutcome* o) { return o != nullptr && sweep::isGenuine(o->verdict); }

std::string norms(const sweep::MethodOutcome* o) {
  if (o == nullptr) return "";
  std::string s;
  if (o->normK >= 0) s += "||K|| = " + formatNumber(o->normK, 3);
  if (o->normL >= 0) s += std::string(s.empty() ? "" : ", ") + "||L|| = " + formatNumber(o->normL, 3);
  return s.empty() ? "" : " (" + s + ")";
}

// The largest swept value at which method/step is certified; nullopt when never.
std::optional<double> largestCertified(const sweep::SweepResult& r, const std::string& method, const std::string& step) {
  std::optional<double> best;
  for (const sweep::SweepPoint& p : r.points)
    if (certified(findOutcome(p, method, step)) && (!best || p.value > *best)) best = p.value;
  return best;
}

}  // namespace

const sweep::MethodOutcome* findOutcome(const sweep::SweepPoint& point, const std::string& method, const std::string& step) {
  for (const sweep::MethodOutcome& o : point.outcomes)
    if (o.method == method && o.step == step) return &o;
  return nullptr;
}

sweep::SweepResult measureTable(const std::string& specPath, const std::vector<double>& values,
                                const solver::SdpSolver& solver, const solver::SdpOptions& options, std::ostream& log) {
  return sweep::runSweep(specPath, "gamma", values, solver, options,
                         [&log](std::size_t done, std::size_t total, double value, double) {
                           if (done < total) log << "  sweep: gamma = " << value << " (" << done + 1 << " of " << total << ")\n";
                         },
                         sweep::SweepSettings{1, true});
}

Section tableSection(const sweep::SweepResult& r, const PaperClaims& paper) {
  Section s;
  s.title = "Table I: convergence against the Lipschitz constant";
  s.intro =
      "The paper's Table I, for the robot with the linear output y = [x1; x2] (`" + r.specPath +
      "`), reproduced by `obsctl sweep` over gamma. C is an exactly proven certificate; C* is one proven exactly but with a "
      "relative margin below the spec's verify_margin (valid for those exact gains, too thin to survive rounding them); D is proven that none exists "
      "(the solver's certificate of infeasibility, or an analytic necessary condition that fails); D? is no conclusion. "
      "The paper compares with the method of [13] (Yao, Jiao and Ma, an extended-state-observer backstepping design, "
      "not an LMI): obsctl does not implement it, so its letters are quoted and set beside the classical Lipschitz "
      "observer and controller LMIs, the usual baseline, whose limits are known in closed form; the structured "
      "S-procedure on f = e4 phi(x3) is the third method.";

  // The paper's table as it states it.
  std::string quotedTable = "Table I as the paper states it (" + paper.table1.where + "; quoted: \"" + paper.table1Legend +
                            "\"):\n\n| gamma_f | ";
  for (double g : paper.table1Gamma) quotedTable += formatNumber(g, 6) + " | ";
  quotedTable += "\n|---|";
  for (std::size_t i = 0; i < paper.table1Gamma.size(); ++i) quotedTable += "---|";
  quotedTable += "\n| Proposed Approach | ";
  for (const std::string& v : paper.table1Proposed) quotedTable += v + " | ";
  quotedTable += "\n| Method of [13] | ";
  for (const std::string& v : paper.table1Method13) quotedTable += v + " | ";
  quotedTable += "\n\n";

  if (!r.points.empty()) {
    const sweep::AnalyticLimits& lim = r.points.front().limits;
    s.claims.add(measuredOnly("table1.limit.observer",
                              "classical Lipschitz observer needs gamma < sigma_min(A N_C) (N_C: null space of C)",
                              Value::number(lim.observer)));
    s.claims.add(measuredOnly("table1.limit.controller",
                              "classical Lipschitz controller needs gamma < sigma_min(A^T N_B) (N_B: null space of B^T)",
                              Value::number(lim.controller)));
  }
  for (std::size_t i = 0; i < paper.table1Gamma.size(); ++i) {
    const double g = paper.table1Gamma[i];
    const sweep::SweepPoint* p = pointAt(r, g);
    if (p == nullptr) continue;  // not swept in this run: only the quoted table shows it
    const std::string at = formatNumber(g, 6);
    const sweep::MethodOutcome* d1 = findOutcome(*p, "dmvt", "1");
    const sweep::MethodOutcome* d2 = findOutcome(*p, "dmvt", "2");
    Agreement a = Agreement::NotComparable;
    if (paper.table1Proposed[i] == "C") {
      if (certified(d1) && certified(d2)) a = Agreement::Holds;
      else if (provenNone(d1) || provenNone(d2)) a = Agreement::Fails;
    } else if (provenNone(d1) || provenNone(d2)) {
      a = Agreement::Holds;
    } else if (certified(d1) && certified(d2)) {
      a = Agreement::Fails;
    }
    s.claims.add(quotedValue("table1.proposed." + at, "gamma = " + at + ": the paper's method (DMVT step 1 for K, step 2 for L)",
                        paper.table1, "Proposed Approach: " + paper.table1Proposed[i], Value::text("step 1 " + letter(d1) + ", step 2 " + letter(d2) + norms(d2 != nullptr && d2->normL >= 0 ? d2 : d1)),
                        a));
    s.claims.add(quotedValue("table1.baselines." + at,
                        "gamma = " + at + ": baselines in place of [13] (classical Lipschitz observer / controller; S-procedure observer / controller)",
                        paper.table1, "Method of [13]: " + paper.table1Method13[i],
                        Value::text("Lipschitz " + letter(findOutcome(*p, "lipschitz", "observer")) + " / " +
                                    letter(findOutcome(*p, "lipschitz", "controller")) + "; S-procedure " +
                                    letter(findOutcome(*p, "s-procedure", "observer")) + " / " +
                                    letter(findOutcome(*p, "s-procedure", "controller")))));
  }
  const auto largest = [&](const std::string& id, const std::string& what, const std::string& method, const std::string& step) {
    const std::optional<double> v = largestCertified(r, method, step);
    s.claims.add(measuredOnly(id, what, v ? Value::number(*v, 6) : Value::text("none of the values swept")));
  };
  {
    // The paper's sentence on Table I: convergence at every gamma it lists.
    bool all = true, disproven = false;
    int swept = 0;
    for (double g : paper.table1Gamma) {
      const sweep::SweepPoint* p = pointAt(r, g);
      if (p == nullptr) continue;
      ++swept;
      const sweep::MethodOutcome* d1 = findOutcome(*p, "dmvt", "1");
      const sweep::MethodOutcome* d2 = findOutcome(*p, "dmvt", "2");
      all = all && certified(d1) && certified(d2);
      disproven = disproven || provenNone(d1) || provenNone(d2);
    }
    const std::optional<double> v = largestCertified(r, "dmvt", "2");
    s.claims.add(quoted("table1.largest.dmvt", "largest swept gamma with DMVT step 2 (the whole design) certified", paper.table1,
                        v ? Value::number(*v, 6) : Value::text("none of the values swept"),
                        swept == 0 ? Agreement::NotComparable : all ? Agreement::Holds : disproven ? Agreement::Fails : Agreement::NotComparable));
  }
  largest("table1.largest.lipschitz_observer", "largest swept gamma with the classical Lipschitz observer certified", "lipschitz", "observer");
  largest("table1.largest.lipschitz_controller", "largest swept gamma with the classical Lipschitz controller certified", "lipschitz", "controller");
  largest("table1.largest.sprocedure_observer", "largest swept gamma with the S-procedure observer certified", "s-procedure", "observer");

  std::string scaledAt;
  for (const sweep::SweepPoint& p : r.points) {
    bool scaled = false;
    for (const sweep::MethodOutcome& o : p.outcomes)
      if (o.method == "dmvt" && o.scaled) scaled = true;
    if (scaled) scaledAt += (scaledAt.empty() ? "" : ", ") + formatNumber(p.value, 6);
  }
  s.claims.add(measuredOnly("table1.scaled", "gamma values at which a DMVT step needed state and time scaling to solve",
                            Value::text(scaledAt.empty() ? "none" : scaledAt)));

  // The D-scaled relaxation beside the vertices: every cell where it does worse, and why.
  std::string losses;
  int lost = 0;
  for (const sweep::SweepPoint& p : r.points)
    for (const std::string step : {"1", "2"}) {
      const sweep::MethodOutcome* v = findOutcome(p, "dmvt", step);
      const sweep::MethodOutcome* d = findOutcome(p, "dmvt d-scaling", step);
      if (v == nullptr || d == nullptr) continue;
      const bool worse = (certified(v) && !certified(d)) ||
                         (v->verdict == sweep::Verdict::Certified && d->verdict == sweep::Verdict::CertifiedThin);
      if (!worse) continue;
      ++lost;
      losses += "- gamma = " + formatNumber(p.value, 6) + ", step " + step + ": vertices " + letter(v) + ", d-scaling " +
                letter(d) + ": " + (d->reason.empty() ? std::string("-") : d->reason) + "\n";
    }
  s.claims.add(measuredOnly("table1.relaxation.losses",
                            "cells (value, step) where the D-scaled relaxation does worse than the vertex enumeration",
                            Value::number(lost)));
  const std::string relaxation =
      "\nThe D-scaled relaxation (`relaxation = \"d-scaling\"`, rows `dmvt d-scaling`) beside the vertex enumeration "
      "(rows `dmvt`), both from `obsctl sweep " + r.specPath + " --param gamma --values ... --relaxation-rows`. "
      "Cells where the relaxation does worse:\n\n" + (losses.empty() ? std::string("- none\n") : losses);
  // Thin cells of the vertex method and the baselines: a certificate proven but below
  // verify_margin (C*), or no conclusion (D?), each with what it would need (its reason).
  std::string thin;
  int thinCount = 0;
  for (const sweep::SweepPoint& p : r.points)
    for (const sweep::MethodOutcome& o : p.outcomes) {
      if (o.method == "dmvt d-scaling") continue;  // listed with the relaxation below
      if (o.verdict != sweep::Verdict::CertifiedThin && o.verdict != sweep::Verdict::NumericalFailure &&
          o.verdict != sweep::Verdict::NotProven)
        continue;
      ++thinCount;
      // The sweep's reason for a C* ends with the bound for its gains (sweep/dmvt.cpp).
      const std::size_t bound = o.reason.find("; for these gains");
      const std::string needs =
          o.verdict == sweep::Verdict::CertifiedThin
              ? (bound == std::string::npos ? o.reason : "f" + o.reason.substr(bound + 3))
              : "a solution the exact check proves, or a certificate of infeasibility that survives it; today: " + o.reason;
      thin += "- gamma = " + formatNumber(p.value, 6) + ", " + o.method + " " + o.step + ": " + letter(&o) +
              (o.margin >= 0 ? " (proven relative margin " + formatNumber(o.margin, 3) + ")" : std::string()) + ": " +
              needs + "\n";
    }
  s.claims.add(measuredOnly("table1.thin", "cells (value, method, step) proven only below verify_margin (C*) or without a conclusion (D?)",
                            Value::number(thinCount)));
  const std::string thinList =
      "\nThin cells: each C* and D? of the table above (the relaxation's rows aside), with what it would need. For a C*, "
      "the bound is the largest relative margin any certificate for those gains can have (the margin-maximising solve with "
      "the cost cap lifted, CSDP's duality bound, to its tolerance); below verify_margin, neither more precise arithmetic nor a larger cost "
      "bound proves it, other gains would.\n\n" +
      (thin.empty() ? std::string("- none\n") : thin);
  s.body = quotedTable + "Table I as obsctl reproduces it (`obsctl sweep " + r.specPath + " --param gamma --values ...`):\n\n" +
           sweep::toMarkdown(r) + thinList + relaxation;
  return s;
}

}  // namespace obsctl::report
