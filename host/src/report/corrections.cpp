#include "report/corrections.hpp"

#include "report/table_claims.hpp"

namespace obsctl::report {

Section correctionsSection(const DesignFacts& f, const sweep::SweepResult& table, const PaperClaims& paper) {
  Section s;
  s.title = "Corrections to the paper's LMIs";
  s.intro = "What obsctl does differently from the paper, and why; the numbers are this run's (docs/method.md "
            "gives the derivations).";
  const pipeline::DesignRun& r = f.run;
  const Spec& spec = f.spec;
  const int q = static_cast<int>(f.poly.fCoords.size()), rr = static_cast<int>(f.poly.gCoords.size());

  s.claims.add(quoted("correction.independent_parameters",
                      "Independent DMVT parameters: the controller's point lies between x and 0, the observer's between x "
                      "and xhat, so the augmented LMI needs every vertex (a_c, a_o, b), not one shared a",
                      paper.sharedParameter,
                      Value::text(std::to_string(r.augmented.vertices.size()) + " vertex blocks checked (2^" + std::to_string(q) +
                                  " x 2^" + std::to_string(q) + " x 2^" + std::to_string(rr) + "); a shared a gives " +
                                  std::to_string(f.poly.fVertexCount() * f.poly.gVertexCount()))));
  s.claims.add(quoted("correction.psd_part",
                      "PSD part of an indefinite M: the bound is certified for M+ (negative eigenvalues of M set to zero), "
                      "and J(M) <= J(M+) because M+ - M >= 0",
                      paper.cost,
                      Value::text("min eig(M) = " + formatNumber(f.minEigenvalueM) + "; rank(M+) = " + std::to_string(f.rankMplus) +
                                  "; min eig(M+ - M) = " + formatNumber(f.minEigenvalueMplusMinusM, 3))));
  const Eigen::Index n = spec.design.S.rows(), m = spec.design.S.cols();
  s.claims.add(quoted("correction.schur_form",
                      "(26) replaced by the Schur form [[He(A(a) W - B Y), Zc^T F^T], [F Zc, -I]] < 0 with M+ = F^T F and "
                      "Zc = [W; -Y]: the pseudo-inverses of S in (26) are not square, so they cannot be diagonal blocks",
                      paper.schur26,
                      Value::text("S is " + std::to_string(n) + "x" + std::to_string(m) + ", so (S^T)^+ is " + std::to_string(n) + "x" +
                                  std::to_string(m) + " and S^+ is " + std::to_string(m) + "x" + std::to_string(n) +
                                  "; the Schur form's blocks are " + std::to_string(n + f.rankMplus) + "x" +
                                  std::to_string(n + f.rankMplus))));
  s.claims.add(quoted("correction.gain_bounds",
                      "Gain bounds for a well-posed objective: minimising the cost bound alone drives ||L|| up; "
                      "||K|| <= K_max and ||L|| <= L_max are imposed as LMIs",
                      paper.objective,
                      Value::text("||L|| = " + (r.design.solved() ? formatNumber(r.design.L.operatorNorm()) : std::string("(failed)")) +
                                  " with L_max = " + formatNumber(spec.design.maxGainL) + "; with bounds " +
                                  formatNumber(f.unboundedBound) + " times larger: " +
                                  (f.unboundedNormL >= 0 ? "||L|| = " + formatNumber(f.unboundedNormL) + ", ||K|| = " +
                                                               formatNumber(f.unboundedNormK)
                                                         : "no solution") +
                                  " (" + f.unboundedStatus + ")")));
  s.claims.add(quoted("correction.strictness",
                      "Explicit strictness and verification: the solver is asked for <= -eps I, and every vertex block is "
                      "then proven negative definite by exact rational LDL^T in the original coordinates",
                      paper.theorem1,
                      Value::text("eps = " + formatNumber(spec.design.strictness) + "; smallest proven relative margin " +
                                  formatNumber(r.augmented.minRelativeMargin, 3) + " (required " +
                                  formatNumber(spec.design.verifyMargin) + ")")));
  std::string scaled;
  for (const sweep::SweepPoint& p : table.points) {
    const sweep::MethodOutcome* d1 = findOutcome(p, "dmvt", "1");
    const sweep::MethodOutcome* d2 = findOutcome(p, "dmvt", "2");
    if ((d1 != nullptr && d1->scaled) || (d2 != nullptr && d2->scaled)) scaled += (scaled.empty() ? "" : ", ") + formatNumber(p.value, 6);
  }
  s.claims.add(measuredOnly("correction.scaling",
                            "State and time scaling before the solve at large gamma, verification in the original "
                            "coordinates: gamma values of this sweep where a DMVT step used it",
                            Value::text(scaled.empty() ? "none" : scaled)));
  return s;
}

}  // namespace obsctl::report
