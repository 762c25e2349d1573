#include "sweep/baseline.hpp"

#include <cmath>
#include <functional>
#include <sstream>

#include "sweep/sector_certificate.hpp"
#include "sweep/sector_lmis.hpp"
#include "synth/scaling.hpp"

namespace obsctl::sweep {
namespace {

bool solved(const solver::SdpResult& r) {
  return r.status == solver::SdpStatus::Optimal || r.status == solver::SdpStatus::NearOptimal;
}

// What one attempt (in one set of coordinates) produced, already mapped back and proven.
struct Attempt {
  solver::SdpResult solve;
  SectorProof proof;
  double normK = -1.0;
  double normL = -1.0;
};
using AttemptFn = std::function<Attempt(const SectorModel& solverModel, const synth::Scaling& scaling)>;

// Tries the unscaled coordinates, then the scaled ones; a proof in either wins, because
// the two problems are equivalent and only their conditioning differs.
MethodOutcome runAttempts(MethodOutcome out, const SectorModel& model, const Necessary& necessary,
                          const BaselineRun& run, const AttemptFn& attempt) {
  synth::Scaling identity;
  identity.d = Eigen::VectorXd::Ones(model.A.rows());
  const synth::Scaling balanced = synth::Scaling::balance(run.poly);
  int attempts = 0;
  int infeasibleClaims = 0;
  std::string infeasibleMessage, notProven, failure, trail;
  for (const bool scaled : {false, true}) {
    if (scaled && balanced.isIdentity()) break;
    const synth::Scaling& s = scaled ? balanced : identity;
    const Attempt a = attempt(scaled ? scaledModel(model, s) : model, s);
    out.status = solver::toString(a.solve.status);
    out.scaled = scaled;
    out.normK = a.normK;
    out.normL = a.normL;
    out.margin = a.proof.relativeMargin;
    ++attempts;
    trail += std::string(trail.empty() ? "" : ", ") + (scaled ? "scaled " : "unscaled ") + out.status;
    if (a.proof.proven) {
      out.verdict = Verdict::Certified;
      out.reason = "exact LDL^T proves the LMI block negative definite in the original coordinates";
      return out;
    }
    if (a.solve.status == solver::SdpStatus::Infeasible) {
      ++infeasibleClaims;
      infeasibleMessage = a.solve.message;
    } else if (solved(a.solve)) {
      notProven = "solved (" + out.status + ") but not proven: " + a.proof.failure;
    } else {
      failure = out.status + ": " + a.solve.message;
    }
  }
  // CSDP's infeasibility certificate is not returned, so it cannot be checked here; on
  // badly conditioned data it has been seen to claim infeasibility of feasible LMIs. The
  // two coordinate systems pose the same problem, so a claim counts only when every
  // attempt makes it.
  const bool solverInfeasible = infeasibleClaims > 0 && infeasibleClaims == attempts;
  std::ostringstream why;
  if (necessary.gamma >= necessary.limit) {
    out.verdict = Verdict::BeyondLimit;
    why << "gamma = " << necessary.gamma << " >= " << necessary.what << " = " << necessary.limit
        << ": the necessary condition fails (" << trail << ")";
  } else if (solverInfeasible) {
    out.verdict = Verdict::Infeasible;
    why << "solver certificate of infeasibility in every attempt (" << trail << "): " << infeasibleMessage;
  } else if (infeasibleClaims > 0) {
    out.verdict = Verdict::NumericalFailure;
    why << "infeasibility claimed in some coordinates only, no conclusion (" << trail << ")";
  } else if (!notProven.empty()) {
    out.verdict = Verdict::NotProven;
    why << notProven;
  } else {
    out.verdict = Verdict::NumericalFailure;
    why << "no conclusion: " << failure << " (" << trail << ")";
  }
  out.reason = why.str();
  return out;
}

MethodOutcome named(const std::string& method, const std::string& step) {
  MethodOutcome out;
  out.method = method;
  out.step = step;
  return out;
}

}  // namespace

MethodOutcome runObserverBaseline(const std::string& method, const SectorModel& model, const Necessary& necessary,
                                  const BaselineRun& run) {
  const double eps = run.spec.design.strictness;
  const double required = run.spec.design.verifyMargin;
  return runAttempts(named(method, "observer"), model, necessary, run,
                     [&](const SectorModel& m, const synth::Scaling& s) {
                       Attempt a;
                       const SectorObserver o = solveSectorObserver(m, eps, run.solver, run.options);
                       a.solve = o.solve;
                       if (!solved(o.solve)) return a;
                       // P = D^-1 Ps D^-1, L = D Ls / tau, T = Ts / tau (the congruence that maps
                       // the scaled block to tau times the original one).
                       const Eigen::MatrixXd L = s.gainLBack(o.L);
                       a.normL = L.operatorNorm();
                       a.proof = proveObserver(model, s.lyapunovBack(o.P), L, o.T / s.tau, required);
                       return a;
                     });
}

MethodOutcome runControllerBaseline(const std::string& method, const SectorModel& model, const Necessary& necessary,
                                    const BaselineRun& run) {
  const double eps = run.spec.design.strictness;
  const double required = run.spec.design.verifyMargin;
  return runAttempts(named(method, "controller"), model, necessary, run,
                     [&](const SectorModel& m, const synth::Scaling& s) {
                       Attempt a;
                       const SectorController c = solveSectorController(m, eps, run.solver, run.options);
                       a.solve = c.solve;
                       if (!solved(c.solve)) return a;
                       // W = D Ws D, K = Ks D^-1, M = tau Ms.
                       const Eigen::MatrixXd D = s.d.asDiagonal();
                       const Eigen::MatrixXd K = s.gainKBack(c.K);
                       a.normK = K.operatorNorm();
                       a.proof = proveController(model, D * c.W * D, K, s.tau * c.M, required);
                       return a;
                     });
}

}  // namespace obsctl::sweep
