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
  std::string provenInfeasible, unprovenClaim, notProven, failure, trail;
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
    if (a.solve.status == solver::SdpStatus::Infeasible)
      trail += a.solve.infeasibilityProven           ? " (certificate proven exactly)"
               : run.options.checkInfeasibility ? " (certificate not proven)"
                                                : " (certificate not checked)";
    if (a.proof.proven) {
      out.verdict = Verdict::Certified;
      out.reason = "exact LDL^T proves the LMI block negative definite in the original coordinates";
      return out;
    }
    if (a.solve.status == solver::SdpStatus::Infeasible) {
      ++infeasibleClaims;
      const std::string where = std::string(scaled ? "scaled" : "unscaled") + ": " + a.solve.certificateCheck;
      (a.solve.infeasibilityProven ? provenInfeasible : unprovenClaim) = where;
    } else if (solved(a.solve)) {
      notProven = "solved (" + out.status + ") but not proven: " + a.proof.failure;
    } else {
      failure = out.status + ": " + a.solve.message;
    }
  }
  // CSDP's certificate of infeasibility (its X) is checked exactly by the solver module;
  // one that survives is a proof for that attempt's LMI. Either attempt's LMI is implied by
  // any certificate with the spec's gain bound (the scaled one bounds the gain by a bound
  // every admissible gain meets), so one proof suffices. A claim whose certificate fails the
  // check is a numerical failure: on badly conditioned data CSDP claims infeasibility of
  // LMIs that other coordinates solve.
  std::ostringstream why;
  if (necessary.gamma >= necessary.limit) {
    out.verdict = Verdict::BeyondLimit;
    why << "gamma = " << necessary.gamma << " >= " << necessary.what << " = " << necessary.limit
        << ": the necessary condition fails (" << trail << ")";
  } else if (!provenInfeasible.empty()) {
    out.verdict = Verdict::Infeasible;
    why << "no certificate with the gain bound exists: CSDP's certificate of infeasibility checked exactly ("
        << provenInfeasible << "; " << trail << ")";
  } else if (infeasibleClaims > 0) {
    out.verdict = Verdict::NumericalFailure;
    why << "CSDP claimed infeasibility but its certificate fails the exact check, no conclusion (" << unprovenClaim
        << "; " << trail << ")"
        << (notProven.empty() ? std::string() : "; " + notProven);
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

Eigen::VectorXd channelScaleOf(const SectorModel& m) {
  return m.channelScale.size() ? m.channelScale : Eigen::VectorXd::Ones(m.channels());
}

// The congruence from the solver's block to the original one (sector_lmis.hpp): the
// observer's scaled block is tau diag(D, C) block diag(D, C), the controller's
// tau diag(D^-1, C^-1 / tau) block diag(D^-1, C^-1 / tau).
Eigen::VectorXd observerMetric(const SectorModel& solved, const synth::Scaling& s) {
  Eigen::VectorXd out(s.d.size() + solved.channels());
  out << s.tau * s.d.cwiseProduct(s.d), s.tau * channelScaleOf(solved).cwiseAbs2();
  return out;
}

Eigen::VectorXd controllerMetric(const SectorModel& solved, const synth::Scaling& s) {
  Eigen::VectorXd out(s.d.size() + solved.channels());
  out << s.tau * s.d.cwiseAbs2().cwiseInverse(), channelScaleOf(solved).cwiseAbs2().cwiseInverse() / s.tau;
  return out;
}

// The solve bounds the gain in its own coordinates by a bound every admissible gain meets,
// so the spec's bound is checked on the result (spectral norm in double: the bound is a
// design limit, not part of the stability claim).
void requireGainWithin(SectorProof& proof, const std::string& name, double norm, double bound) {
  if (!proof.proven || norm <= bound) return;
  proof.proven = false;
  std::ostringstream s;
  s << "||" << name << "|| = " << norm << " exceeds the spec's bound " << bound;
  proof.failure = s.str();
}

MethodOutcome named(const std::string& method, const std::string& step) {
  MethodOutcome out;
  out.method = method;
  out.step = step;
  return out;
}

}  // namespace

// The solve bounds the gain in its own coordinates by `bound`, which every admissible gain
// meets but which admits some beyond the spec's; when the result is beyond, the solve is
// repeated with the solver-coordinate bound cut by the overshoot (at most three times).
template <class SolveFn>
Attempt withinGainBound(double bound, double specBound, const SolveFn& solve) {
  Attempt a = solve(bound);
  for (int retry = 0; retry < 3; ++retry) {
    const double norm = std::max(a.normK, a.normL);
    if (!solved(a.solve) || norm <= specBound) break;
    bound *= 0.9 * specBound / norm;
    Attempt next = solve(bound);
    if (!solved(next.solve)) break;
    a = next;
  }
  return a;
}

// Past the analytic limit the verdict rests on it; the solves still run (their outcome is
// reported) but CSDP's certificates are not checked, which is most of the cost.
BaselineRun forVerdict(const BaselineRun& run, const Necessary& necessary) {
  BaselineRun out = run;
  if (necessary.gamma >= necessary.limit) out.options.checkInfeasibility = false;
  return out;
}

MethodOutcome runObserverBaseline(const std::string& method, const SectorModel& model, const Necessary& necessary,
                                  const BaselineRun& given) {
  const BaselineRun run = forVerdict(given, necessary);
  const double eps = run.spec.design.strictness;
  const double required = run.spec.design.verifyMargin;
  const double specBound = run.spec.design.maxGainL;
  return runAttempts(named(method, "observer"), model, necessary, run,
                     [&](const SectorModel& m, const synth::Scaling& s) {
                       // ||Ls|| = ||tau D^-1 L|| <= tau ||L|| / min(d).
                       return withinGainBound(specBound * s.tau / s.d.minCoeff(), specBound, [&](double maxGain) {
                         Attempt a;
                         const SectorObserver o =
                             solveSectorObserver(m, observerMetric(m, s), maxGain, eps, run.solver, run.options);
                         a.solve = o.solve;
                         if (!solved(o.solve)) return a;
                         // P = D^-1 Ps D^-1, L = D Ls / tau, T = C^-1 Ts C^-1 / tau (the congruence
                         // that maps the scaled block to tau times the original one).
                         const Eigen::MatrixXd L = s.gainLBack(o.L);
                         a.normL = L.operatorNorm();
                         a.proof = proveObserver(model, s.lyapunovBack(o.P), L, observerMultiplierBack(m, o.T, s.tau),
                                                 required);
                         requireGainWithin(a.proof, "L", a.normL, specBound);
                         return a;
                       });
                     });
}

MethodOutcome runControllerBaseline(const std::string& method, const SectorModel& model, const Necessary& necessary,
                                    const BaselineRun& given) {
  const BaselineRun run = forVerdict(given, necessary);
  const double eps = run.spec.design.strictness;
  const double required = run.spec.design.verifyMargin;
  const double specBound = run.spec.design.maxGainK;
  return runAttempts(named(method, "controller"), model, necessary, run,
                     [&](const SectorModel& m, const synth::Scaling& s) {
                       // ||Ks|| = ||K D|| <= max(d) ||K||.
                       return withinGainBound(specBound * s.d.maxCoeff(), specBound, [&](double maxGain) {
                         Attempt a;
                         const SectorController c =
                             solveSectorController(m, controllerMetric(m, s), maxGain, eps, run.solver, run.options);
                         a.solve = c.solve;
                         if (!solved(c.solve)) return a;
                         // W = D Ws D, K = Ks D^-1, M = tau C Ms C.
                         const Eigen::MatrixXd D = s.d.asDiagonal();
                         const Eigen::MatrixXd K = s.gainKBack(c.K);
                         a.normK = K.operatorNorm();
                         a.proof =
                             proveController(model, D * c.W * D, K, controllerMultiplierBack(m, c.M, s.tau), required);
                         requireGainWithin(a.proof, "K", a.normK, specBound);
                         return a;
                       });
                     });
}

}  // namespace obsctl::sweep
