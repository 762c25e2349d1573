#include "report/design_claims.hpp"

#include "sampled_check/sampled_check.hpp"

#include <cmath>
#include <limits>

#include "io/gains_file.hpp"
#include "reference/continuous_reference.hpp"
#include "spec/input_error.hpp"
#include "codegen/host_reference.hpp"
#include "synth/cost_weight.hpp"
#include "synth/synthesis.hpp"

namespace obsctl::report {
namespace {

bool same(double a, double b) { return std::fabs(a - b) <= 1e-9 * std::max(1.0, std::fabs(b)); }

bool sameVector(const Eigen::VectorXd& a, const std::vector<double>& b) {
  if (a.size() != static_cast<Eigen::Index>(b.size())) return false;
  for (std::size_t i = 0; i < b.size(); ++i)
    if (!same(a(static_cast<Eigen::Index>(i)), b[i])) return false;
  return true;
}

Eigen::MatrixXd asMatrix(const Eigen::VectorXd& v) { return v.transpose(); }

double maxAbscissa(const std::vector<verify::VertexModes>& modes) {
  double worst = -std::numeric_limits<double>::infinity();
  for (const auto& m : modes) worst = std::max(worst, m.spectralAbscissa);
  return worst;
}

const verify::VertexModes* worstMode(const std::vector<verify::VertexModes>& modes) {
  const verify::VertexModes* worst = nullptr;
  for (const auto& m : modes)
    if (worst == nullptr || m.spectralAbscissa > worst->spectralAbscissa) worst = &m;
  return worst;
}

// The slope the DMVT needs for sin(2 x2) between x2 and xhat2 (its derivative where they meet).
double slope(double x, double xhat) {
  const double d = x - xhat;
  if (std::fabs(d) < 1e-12) return 2.0 * std::cos(2.0 * x);
  return (std::sin(2.0 * x) - std::sin(2.0 * xhat)) / d;
}

// The varying output entry of the robot: d g2 / d x2 (sin(2 x2)); -1 when the spec has none.
int sensorState(const Polytope& poly) { return poly.gCoords.size() == 1 ? poly.gCoords.front().col : -1; }

RunSlopes slopes(const trajectory::Trajectory& run, int sensor, double dt) {
  RunSlopes r;
  if (sensor < 0 || run.samples.empty()) {
    const double nan = std::numeric_limits<double>::quiet_NaN();
    return RunSlopes{nan, nan, nan, nan, nan, nan, nan};
  }
  const auto k = static_cast<std::size_t>(sensor);
  r.minSlope = std::numeric_limits<double>::infinity();
  for (const auto& s : run.samples) {
    const double b = slope(s.x[k], s.xhat[k]);
    if (b < r.minSlope) {
      r.minSlope = b;
      r.minSlopeTime = s.t;
    }
    if (b < 0.0) {
      r.negativeSeconds += dt;
      r.negativeError = std::max(r.negativeError, std::fabs(s.x[k] - s.xhat[k]));
    }
    r.maxAbsState = std::max(r.maxAbsState, std::fabs(s.x[k]));
  }
  const auto& last = run.samples.back();
  for (std::size_t i = 0; i < last.x.size(); ++i) r.finalError = std::max(r.finalError, std::fabs(last.x[i] - last.xhat[i]));
  r.seconds = last.t;
  return r;
}

}  // namespace

DesignFacts measureDesign(const std::string& specPath, const PaperClaims& paper, const solver::SdpSolver& solver,
                          const solver::SdpOptions& options, double seconds) {
  DesignFacts f;
  f.spec = loadSpec(specPath);
  f.poly = buildPolytope(f.spec);
  const Spec& spec = f.spec;

  const synth::CostWeight weight = synth::makeCostWeight(spec.design);
  f.minEigenvalueM = weight.minEigenvalue;
  f.indefinite = weight.indefinite;
  f.rankMplus = static_cast<int>(weight.factor().rows());
  const Eigen::MatrixXd gap = weight.Mplus - weight.M;
  f.minEigenvalueMplusMinusM = Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(0.5 * (gap + gap.transpose())).eigenvalues().minCoeff();
  const Eigen::MatrixXd& Q = spec.design.Q;
  const Eigen::MatrixXd& S = spec.design.S;
  const Eigen::MatrixXd schur = spec.design.R - S.transpose() * Q.ldlt().solve(S);
  f.schurComplementMin = Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(0.5 * (schur + schur.transpose())).eigenvalues().minCoeff();

  // The published gains, audited as `obsctl verify` does.
  const io::Gains gains = io::readGains(paper.gainsPath, spec.n(), spec.m(), spec.p());
  f.paperK = gains.K;
  f.paperL = gains.L;
  f.controllerModes = verify::controllerModes(f.poly, gains.K);
  f.observerModes = verify::observerModes(f.poly, gains.L);
  const synth::DesignData data = synth::makeDesignData(spec, f.poly, weight);
  if (maxAbscissa(f.controllerModes) < 0.0) {
    const synth::LyapunovSearch found = synth::findControllerLyapunov(data, gains.K, solver, options);
    if (found.outcome.ok()) {
      const verify::CostTerms cost{weight.M, weight.Mplus, spec.design.decayRate};
      f.paperController = verify::certifyController(f.poly, cost, gains.K, found.P, spec.design.verifyMargin);
    } else {
      f.paperControllerSearch = found.outcome.solve.message;
    }
  }
  // What the paper's uncertified observer meets along its own runs: the continuous loop,
  // and the 1 kHz Euler loop the firmware runs.
  const double stepsWanted = std::round(seconds * spec.firmware.rateHz);
  if (!(stepsWanted >= 1.0 && stepsWanted <= 4294967295.0))
    throw InputError("command line", "--seconds", "gives " + std::to_string(stepsWanted) + " steps at the spec's rate; needs 1 .. 2^32-1");
  const auto steps = static_cast<std::uint32_t>(stepsWanted);
  const int sensor = sensorState(f.poly);
  const double dt = 1.0 / spec.firmware.rateHz;
  reference::ContinuousOptions co;
  co.steps = steps;
  f.paperContinuous = slopes(reference::runContinuous(spec, gains.K, gains.L, co), sensor, dt);
  const reference::DiscreteReference discrete =
      codegen::hostReference(spec, gains.K, gains.L, reference::Precision::Double);
  f.paperDiscrete = slopes(discrete.run(0, steps, 1), sensor, dt);

  f.paperSampled = sampled::checkSampled(spec, f.poly, gains.K, gains.L, weight.Mplus, solver, options, false);

  f.run = pipeline::designAndCertify(spec, f.poly, solver, options);
  if (f.run.certified())
    f.designSampled = sampled::checkSampled(spec, f.poly, f.run.design.K, f.run.design.L, f.run.design.cost.Mplus, solver,
                                            options, false);

  // Without gain bounds the cost-minimising objective has no useful optimum; a bound a
  // million times the spec's stands in for none (an SDP needs a finite one).
  Spec unbounded = spec;
  f.unboundedBound = 1e6;
  unbounded.design.maxGainK *= f.unboundedBound;
  unbounded.design.maxGainL *= f.unboundedBound;
  const synth::Synthesis loose = synth::synthesize(unbounded, f.poly, solver, options);
  f.unboundedStatus = solver::toString((loose.step1.ok() ? loose.step2 : loose.step1).solve.status);
  if (loose.solved()) {
    f.unboundedNormK = loose.K.operatorNorm();
    f.unboundedNormL = loose.L.operatorNorm();
  }
  return f;
}

std::vector<Section> designSections(const DesignFacts& f, const PaperClaims& paper) {
  const Spec& spec = f.spec;
  std::vector<Section> out;

  {
    Section s;
    s.title = "The example as obsctl reads it";
    s.intro = "The paper's robot is `" + spec.path + "`; these rows check that the spec is the paper's example, "
              "and give the Jacobian bounds obsctl derives from f and g (Assumption 1) instead of taking them on trust.";
    const auto gamma = spec.parameters.find("gamma");
    s.claims.add(quoted("example.gamma", "Lipschitz constant gamma of f4 = gamma sin(x3), as the spec sets it",
                        paper.example,
                        gamma == spec.parameters.end() ? Value::missing("the spec has no parameter gamma") : Value::number(gamma->second),
                        holdsIf(gamma != spec.parameters.end() && same(gamma->second, paper.gamma))));
    s.claims.add(quoted("example.x0", "initial state x(0) and estimate xhat(0) in the spec", paper.example,
                        Value::text(Value::matrix(asMatrix(spec.design.x0)).rendered() + " and " +
                                    Value::matrix(asMatrix(spec.design.xhat0)).rendered()),
                        holdsIf(sameVector(spec.design.x0, paper.x0) && sameVector(spec.design.xhat0, paper.xhat0))));
    for (const PolytopeCoordinate& c : f.poly.fCoords)
      s.claims.add(quoted("example.bounds." + c.label(), "bounds of " + c.label() + " = " + c.derivative + " (interval enclosure)",
                          paper.vertices, Value::text("[" + formatNumber(c.lo) + ", " + formatNumber(c.hi) + "]"),
                          holdsIf(gamma != spec.parameters.end() && same(c.lo, -gamma->second) && same(c.hi, gamma->second))));
    for (const PolytopeCoordinate& c : f.poly.gCoords)
      s.claims.add(quoted("example.bounds." + c.label(), "bounds of " + c.label() + " = " + c.derivative + " (interval enclosure)",
                          paper.vertices, Value::text("[" + formatNumber(c.lo) + ", " + formatNumber(c.hi) + "]"),
                          holdsIf(same(c.lo, paper.g22[0]) && same(c.hi, paper.g22[1]))));
    out.push_back(std::move(s));
  }

  {
    Section s;
    s.title = "The cost weight";
    s.intro = "The guaranteed cost J <= V(0) bounds something only when M = [[Q, S], [S^T, R]] >= 0; the rows say "
              "whether the paper's weights satisfy it. When M is indefinite obsctl uses its PSD part M+ (negative "
              "eigenvalues set to zero), for which J(M) <= J(M+) <= V(0) is sound.";
    const bool weightsArePapers = spec.design.Q.isApprox(paper.Q * Eigen::MatrixXd::Identity(spec.n(), spec.n())) &&
                                  spec.design.R.isApprox(paper.R * Eigen::MatrixXd::Identity(spec.m(), spec.m())) &&
                                  spec.design.S.isApprox(paper.S * Eigen::MatrixXd::Ones(spec.n(), spec.m()));
    s.claims.add(quoted("cost.weights", "the spec's Q, R, S are the paper's", paper.costValues,
                        Value::text("Q = " + formatNumber(spec.design.Q(0, 0)) + " I, R = " + Value::matrix(spec.design.R).rendered() +
                                    ", S = " + Value::matrix(spec.design.S.transpose()).rendered() + "^T"),
                        holdsIf(weightsArePapers)));
    s.claims.add(quoted("cost.min_eigenvalue_M", "smallest eigenvalue of M (must be >= 0 for a cost bound)", paper.cost,
                        Value::number(f.minEigenvalueM), holdsIf(f.minEigenvalueM >= 0.0)));
    s.claims.add(quoted("cost.schur_complement", "smallest eigenvalue of R - S^T Q^-1 S (M >= 0 needs it >= 0, as Q > 0)",
                        paper.cost, Value::number(f.schurComplementMin), holdsIf(f.schurComplementMin >= 0.0)));
    s.claims.add(quoted("cost.bound_meaning", "does the paper's guaranteed cost bound J?", paper.costBound,
                        Value::text(f.indefinite ? "no: with M indefinite a small (even negative) J does not mean a small "
                                                   "trajectory; obsctl certifies the bound for M+ >= M instead"
                                                 : "yes: M >= 0"),
                        holdsIf(!f.indefinite)));
    out.push_back(std::move(s));
  }

  {
    Section s;
    s.title = "The published gains, audited";
    s.intro = "The paper's K and L (`" + paper.gainsPath + "`) checked as `obsctl verify " + spec.path + " --gains " +
              paper.gainsPath + "` does: the spectral abscissa of every vertex of the closed loop, then a Lyapunov matrix "
              "searched for and proven by exact rational LDL^T. One unstable vertex proves that no common quadratic "
              "certificate exists for the gains.";
    s.claims.add(quoted("paper.K", "the published K (read from the gains file)", paper.gains, Value::matrix(f.paperK, 6)));
    s.claims.add(quoted("paper.L", "the published L (read from the gains file)", paper.gains, Value::matrix(f.paperL, 6)));
    const double cWorst = maxAbscissa(f.controllerModes);
    s.claims.add(quoted("audit.controller.abscissa", "largest real part of an eigenvalue of A(a_c) - B K over the vertices",
                        paper.theorem1, Value::number(cWorst), holdsIf(cWorst < 0.0)));
    if (f.paperController) {
      const verify::Certificate& c = *f.paperController;
      s.claims.add(quoted("audit.controller.certificate", "state-feedback guaranteed-cost certificate for the paper's K (exact check)",
                          paper.theorem1,
                          Value::text(std::string(c.certified ? "certified" : "NOT certified") + " at " +
                                      std::to_string(c.vertices.size()) + " vertices, smallest proven relative margin " +
                                      formatNumber(c.minRelativeMargin)),
                          holdsIf(c.certified)));
    } else {
      s.claims.add(quoted("audit.controller.certificate", "state-feedback guaranteed-cost certificate for the paper's K",
                          paper.theorem1,
                          Value::text(cWorst >= 0.0 ? "none can exist: an unstable vertex"
                                                    : "no Lyapunov matrix found: " + f.paperControllerSearch),
                          Agreement::Fails));
    }
    const verify::VertexModes* worst = worstMode(f.observerModes);
    s.claims.add(quoted("audit.observer.abscissa", "largest real part of an eigenvalue of A(a_o) - L G(b) over the vertices",
                        paper.theorem1, worst == nullptr ? Value::missing("no observer vertex") : Value::number(worst->spectralAbscissa),
                        holdsIf(worst != nullptr && worst->spectralAbscissa < 0.0)));
    s.claims.add(quoted("audit.observer.worst_vertex", "the vertex where the published observer is most unstable",
                        paper.theorem1, worst == nullptr ? Value::missing("no observer vertex") : Value::text(worst->label),
                        holdsIf(worst != nullptr && worst->spectralAbscissa < 0.0)));
    for (const auto& [name, run] : {std::pair<std::string, const RunSlopes*>{"continuous", &f.paperContinuous},
                                    std::pair<std::string, const RunSlopes*>{"discrete", &f.paperDiscrete}}) {
      const std::string how = name == "continuous" ? "the continuous loop (DOPRI5)" : "the 1 kHz Euler loop the firmware runs (host, double)";
      const std::string id = "audit.run." + name;
      s.claims.add(measuredOnly(id + ".min_slope",
                                "the paper's gains in " + how + ", clean scenario: smallest slope b of sin(2 x2) between x2 "
                                "and xhat2 (what the error dynamics meet), and when",
                                Value::text(formatNumber(run->minSlope) + " at t = " + formatNumber(run->minSlopeTime) + " s")));
      s.claims.add(measuredOnly(id + ".negative_slope",
                                "same run: time with b < 0, largest |x2 - xhat2| meanwhile, largest |x2|",
                                Value::text(formatNumber(run->negativeSeconds) + " s, " + formatNumber(run->negativeError, 3) +
                                            ", " + formatNumber(run->maxAbsState, 3) + " rad/s")));
      s.claims.add(measuredOnly(id + ".final_error", "same run: largest |x_i - xhat_i| at its end",
                                Value::text(formatNumber(run->finalError, 3) + " at t = " + formatNumber(run->seconds) + " s")));
    }
    s.claims.add(measuredOnly("audit.discrete",
                              "the paper's gains in the Euler loop the firmware runs: sampled-data certificate "
                              "(P > 0, [[P - h Qt, Ad^T P], [P Ad, P]] > 0 at every vertex, exact check) and the certified rates",
                              Value::text(sampled::sampledSummary(f.paperSampled))));
    std::string table = "Every vertex of the published observer (spectral abscissa of A(a_o) - L G(b)):\n\n| vertex | max Re(eig) |\n|---|---|\n";
    for (const auto& m : f.observerModes) table += "| " + m.label + " | " + formatNumber(m.spectralAbscissa) + " |\n";
    table += "\nand of the published controller (A(a_c) - B K):\n\n| vertex | max Re(eig) |\n|---|---|\n";
    for (const auto& m : f.controllerModes) table += "| " + m.label + " | " + formatNumber(m.spectralAbscissa) + " |\n";
    s.body = table;
    out.push_back(std::move(s));
  }

  {
    Section s;
    const pipeline::DesignRun& r = f.run;
    const synth::Synthesis& d = r.design;
    s.title = "obsctl's design for the same robot";
    s.intro = "`obsctl synth " + spec.path + "`: the corrected two-step LMIs (docs/method.md) solved by CSDP, "
              "then every vertex block rebuilt in the original coordinates and proven negative definite by exact "
              "rational LDL^T. Gains that fail this check are never emitted.";
    s.claims.add(quoted("design.certified", "closed loop with the observer: guaranteed-cost certificate (exact check)",
                        paper.theorem1,
                        Value::text(std::string(r.certified() ? "certified" : "NOT certified") + " at " +
                                    std::to_string(r.augmented.vertices.size()) + " vertices (a_c, a_o, b)"),
                        holdsIf(r.certified())));
    if (d.solved()) {
      s.claims.add(measuredOnly("design.K", "K", Value::matrix(d.K)));
      s.claims.add(measuredOnly("design.L", "L", Value::matrix(d.L)));
      s.claims.add(measuredOnly("design.norm_K", "||K||_2 (the spec bounds it by K_max)",
                                Value::text(formatNumber(d.K.operatorNorm()) + " <= " + formatNumber(spec.design.maxGainK))));
      s.claims.add(measuredOnly("design.norm_L", "||L||_2 (the spec bounds it by L_max)",
                                Value::text(formatNumber(d.L.operatorNorm()) + " <= " + formatNumber(spec.design.maxGainL))));
      s.claims.add(measuredOnly("design.cost_bound", "guaranteed cost J(M) <= J(M+) <= x0^T Pc x0 + e0^T P0 e0",
                                Value::number(d.costBound)));
      s.claims.add(measuredOnly("design.margin", "smallest proven relative margin over the vertex blocks",
                                Value::number(r.augmented.minRelativeMargin, 3)));
      s.claims.add(measuredOnly("design.discrete",
                                "the same gains in the Euler loop the firmware runs: sampled-data certificate (exact check, "
                                "the solve's gains and the float header's constants) and the certified rates",
                                Value::text(sampled::sampledSummary(f.designSampled))));
      if (d.L.cols() == 2) {
        const double ratio = d.L.col(1).cwiseAbs().maxCoeff() / d.L.col(0).cwiseAbs().maxCoeff();
        s.claims.add(measuredOnly("design.sensor_column",
                                  "largest |L_i2| / largest |L_i1|: how much the sin(2 x2) channel is used (with b in a "
                                  "range symmetric about 0 it carries no usable information for a common certificate)",
                                  Value::number(ratio, 3)));
      }
    } else {
      s.claims.add(measuredOnly("design.K", "K", Value::missing("synthesis failed: " + d.step1.solve.message + " / " + d.step2.solve.message)));
    }
    out.push_back(std::move(s));
  }
  return out;
}

}  // namespace obsctl::report
