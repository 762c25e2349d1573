#include "sweep/dmvt.hpp"

#include <sstream>

#include "pipeline/design_run.hpp"
#include "synth/synthesis.hpp"

namespace obsctl::sweep {
namespace {

// A solver's infeasibility certificate, once checked exactly (solver/infeasibility_certificate.hpp),
// proves the LMI it was given empty. It is genuine for the design only when that LMI is the
// spec's own: after designAndCertify added margins for the exact check, it proves only that
// no stricter solution exists.
void classifyFailure(MethodOutcome& out, const synth::StepOutcome& step, const synth::Margins& margins) {
  const solver::SdpResult& r = step.solve;
  std::ostringstream why;
  if (r.status == solver::SdpStatus::Infeasible && !margins.any() && r.infeasibilityProven) {
    out.verdict = Verdict::Infeasible;
    why << "no solution with the spec's gain bounds and eps: CSDP's certificate of infeasibility checked exactly ("
        << r.certificateCheck << ")";
  } else if (r.status == solver::SdpStatus::Infeasible && !margins.any()) {
    out.verdict = Verdict::NumericalFailure;
    why << "CSDP claimed infeasibility but its certificate fails the exact check, no conclusion: "
        << r.certificateCheck;
  } else if (r.status == solver::SdpStatus::Infeasible) {
    out.verdict = Verdict::NotProven;
    why << "infeasible only with the margins " << margins.controller << " / " << margins.augmented
        << " added for the exact check, not a proof for the spec's LMI: " << r.message;
  } else {
    out.verdict = Verdict::NumericalFailure;
    why << "no conclusion: " << solver::toString(r.status) << ": " << r.message;
  }
  out.reason = why.str();
}

void classifyCertificate(MethodOutcome& out, const verify::Certificate& cert, bool relaxed = false) {
  out.margin = cert.minRelativeMargin;
  const std::string what = relaxed ? "D-scaled LMI proven exactly (covers every vertex), original coordinates"
                                   : "exact LDL^T at every vertex, original coordinates";
  if (cert.certified) {
    out.verdict = Verdict::Certified;
    out.reason = what;
  } else if (cert.worst == verify::CheckResult::ThinMargin) {
    // Every vertex block proven negative definite and the Lyapunov matrices proven > 0, only
    // a margin short of verify_margin: the LMIs hold for these exact gains, which is Table I's question.
    out.verdict = Verdict::CertifiedThin;
    out.reason = what + ", but thinner than verify_margin: " + cert.failures.front();
  } else {
    out.verdict = Verdict::NotProven;
    out.reason = "solved but not proven: " + (cert.failures.empty() ? std::string("no vertex") : cert.failures.front());
  }
}

// synthesize() keeps K only when both steps succeed; when step 2 fails, step 1 is solved
// again in the coordinates it used (the same data, so the same K) to certify it alone.
void certifyStep1Alone(MethodOutcome& out, const Spec& spec, const Polytope& poly, const pipeline::DesignRun& run,
                       const solver::SdpSolver& solver, const solver::SdpOptions& options) {
  Spec used = spec;
  used.design.strictness = run.strictnessUsed;
  const synth::DesignData original = synth::makeDesignData(used, poly, run.design.cost);
  const synth::Scaling scaling = synth::Scaling::balance(poly);
  const bool scaled = run.design.step1.scaled;
  synth::DesignData data = scaled ? scaling.apply(original) : original;
  data.margin = run.design.margins.controller;
  const synth::ControllerSolution c = synth::solveController(data, solver, options);
  if (!c.outcome.ok()) {
    classifyFailure(out, c.outcome, run.design.margins);
    return;
  }
  const Eigen::MatrixXd K = scaled ? scaling.gainKBack(c.K) : c.K;
  const Eigen::MatrixXd wInv = 0.5 * (c.W.inverse() + c.W.inverse().transpose());
  const Eigen::MatrixXd pc = scaled ? scaling.lyapunovBack(wInv) : wInv;
  out.normK = K.operatorNorm();
  const verify::CostTerms cost{run.design.cost.M, run.design.cost.Mplus, spec.design.decayRate};
  classifyCertificate(out, verify::certifyController(poly, cost, K, pc, spec.design.verifyMargin));
}

// A thin certificate says what it would need: the best relative margin the gains admit
// (synth::marginCeiling, cost cap lifted). Below verify_margin, the thinness is the gains'
// (the closed loop's couplings against its slowest rates, in the original coordinates), so
// neither a larger cost cap nor more precise arithmetic would prove more: other gains would.
void explainThin(MethodOutcome& out, const synth::Synthesis& design, const Spec& spec, bool controller,
                 const solver::SdpSolver& solver, const solver::SdpOptions& options) {
  if (out.verdict != Verdict::CertifiedThin) return;
  const double ceiling = synth::marginCeiling(design, spec, controller, solver, options);
  std::ostringstream why;
  if (ceiling < 0.0) {
    why << "; the margin-maximising solve with no cost cap found nothing to compare";
  } else {
    why << "; for these gains (" << (controller ? "K" : "K, with L free within its bound") << ") the margin-maximising solve with no cost cap bounds the relative margin by "
        << ceiling << " (CSDP's duality bound, to its tolerance; not proven exactly)";
    if (ceiling < spec.design.verifyMargin)
      why << ", below verify_margin: the gains limit it, not the cost cap or the arithmetic; C needs other gains";
    else
      why << ", so the cost cap (twice the solve's V(0)) limits it";
  }
  out.reason += why.str();
}

}  // namespace

DmvtOutcome runDmvt(const Spec& spec, const Polytope& poly, const solver::SdpSolver& solver,
                    const solver::SdpOptions& options) {
  const pipeline::DesignRun run = pipeline::designAndCertify(spec, poly, solver, options);
  const synth::Synthesis& d = run.design;
  DmvtOutcome out;
  const bool relaxed = run.relaxation == "d-scaling";
  out.step1.method = out.step2.method = relaxed ? "dmvt d-scaling" : "dmvt";
  out.step1.step = "1";
  out.step2.step = "2";
  out.step1.status = solver::toString(d.step1.solve.status);
  out.step1.scaled = d.step1.scaled;
  if (!d.step1.ok()) {
    classifyFailure(out.step1, d.step1, d.margins);
    out.step2.verdict = Verdict::NotRun;
    out.step2.reason = "needs K from step 1";
    return out;
  }
  out.step2.status = solver::toString(d.step2.solve.status);
  out.step2.scaled = d.step2.scaled;
  if (!d.solved()) {
    if (relaxed) {
      out.step1.normK = d.K.operatorNorm();
      classifyCertificate(out.step1, run.controller, true);
    } else {
      certifyStep1Alone(out.step1, spec, poly, run, solver, options);
    }
    classifyFailure(out.step2, d.step2, d.margins);
    return out;
  }
  out.step1.normK = out.step2.normK = d.K.operatorNorm();
  out.step2.normL = d.L.operatorNorm();
  classifyCertificate(out.step1, run.controller, relaxed);
  classifyCertificate(out.step2, run.augmented, relaxed);
  if (!relaxed) {
    explainThin(out.step1, d, spec, true, solver, options);
    explainThin(out.step2, d, spec, false, solver, options);
  }
  return out;
}

}  // namespace obsctl::sweep
