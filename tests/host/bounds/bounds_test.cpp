// The loop's bounds (host/src/bounds): the fixed-point rounding the generator derives
// against the fixed step's real error, the decay and invariant-level checks refusing what
// does not hold, and a box spec's proven region simulated from its boundary.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "bounds/decay_lyapunov.hpp"
#include "bounds/loop_vertices.hpp"
#include "bounds/noise_design.hpp"
#include "bounds/region.hpp"
#include "bounds/ultimate_bound.hpp"
#include "codegen/fixed_point_writer.hpp"
#include "pipeline/design_run.hpp"
#include "codegen/host_reference.hpp"
#include "reference/discrete_reference.hpp"
#include "solver/sdp.hpp"
#include "spec/spec.hpp"
#include "util/atomic_file.hpp"
#include "../test_specs.hpp"
#include "../../../bench/chain_spec.hpp"
#include "bounds/loop_analysis.hpp"
#include "sampled/relaxed_discrete.hpp"
#include "sampled/relaxed_discrete_search.hpp"
#include "sampled_check/relaxed_check.hpp"
#include "sampled_check/sampled_check.hpp"

namespace obsctl {
namespace {

struct Designed {
  Spec spec;
  Polytope poly;
  pipeline::DesignRun run;
};

Designed design(const std::string& text, const std::string& name) {
  Designed d{parseSpec(text, name), {}, {}};
  d.poly = buildPolytope(d.spec);
  const auto solver = solver::makeCsdpSolver();
  d.run = pipeline::designAndCertify(d.spec, d.poly, *solver, {});
  return d;
}

const Designed& robot() {
  static const Designed d = design(test::robotSpecText() + "[firmware]\nrate_hz = 1000\narithmetic = \"fixed\"\n", "robot.toml");
  return d;
}

// The rounding box codegen::fixedPointRounding derives holds every step of the fixed step the
// host compiles (bit for bit the chip's): w = the fixed step minus the exact Euler step
// from the same held state, computed in long double, clean scenario.
TEST(FixedPointRounding, BoundsTheFixedStepsErrorAtEveryStep) {
  const Designed& d = robot();
  ASSERT_TRUE(d.run.certified());
  const Spec& spec = d.spec;
  const Eigen::MatrixXd &K = d.run.design.K, &L = d.run.design.L;
  const Eigen::VectorXd peaks = codegen::loopPeaks(spec, K, L, codegen::defaultPeakSteps(spec));
  const codegen::FixedPointRounding w = codegen::fixedPointRounding(spec, K, L, peaks, 0);
  const reference::DiscreteReference fixed = codegen::hostReference(spec, K, L, peaks);
  const trajectory::Trajectory t = fixed.run(0, 3000, 1);
  const int n = spec.n();
  const long double h = 1.0L / spec.firmware.rateHz;
  std::vector<double> worst(static_cast<std::size_t>(2 * n), 0.0);  // |w_i| / its bound
  long halfViolations = 0;  // steps where half the derived box would not hold
  for (std::size_t k = 0; k + 1 < t.samples.size(); ++k) {
    const auto& s = t.samples[k];
    const auto& next = t.samples[k + 1];
    Eigen::Matrix<long double, Eigen::Dynamic, 1> x(n), xh(n);
    for (int i = 0; i < n; ++i) {
      x(i) = s.x[static_cast<std::size_t>(i)];
      xh(i) = s.xhat[static_cast<std::size_t>(i)];
    }
    const Eigen::Matrix<long double, Eigen::Dynamic, 1> u = -K.cast<long double>() * xh;
    // The robot: f4 = 3.33 sin(x3), g = (x1, sin(2 x2)).
    auto f = [](const Eigen::Matrix<long double, Eigen::Dynamic, 1>& v) {
      Eigen::Matrix<long double, Eigen::Dynamic, 1> r = Eigen::Matrix<long double, Eigen::Dynamic, 1>::Zero(v.size());
      r(3) = 3.33L * std::sin(v(2));
      return r;
    };
    auto g = [](const Eigen::Matrix<long double, Eigen::Dynamic, 1>& v) {
      Eigen::Matrix<long double, Eigen::Dynamic, 1> r(2);
      r << v(0), std::sin(2.0L * v(1));
      return r;
    };
    const auto A = spec.A.cast<long double>();
    const auto B = spec.B.cast<long double>();
    const Eigen::Matrix<long double, Eigen::Dynamic, 1> xp = x + h * (A * x + B * u + f(x));
    const Eigen::Matrix<long double, Eigen::Dynamic, 1> xhp = xh + h * (A * xh + B * u + f(xh) + L.cast<long double>() * (g(x) - g(xh)));
    std::vector<long double> z(static_cast<std::size_t>(2 * n)), wz(static_cast<std::size_t>(2 * n));
    for (int i = 0; i < n; ++i) {
      z[static_cast<std::size_t>(i)] = x(i);
      z[static_cast<std::size_t>(n + i)] = x(i) - xh(i);
      wz[static_cast<std::size_t>(i)] = next.x[static_cast<std::size_t>(i)] - xp(i);
      wz[static_cast<std::size_t>(n + i)] = (next.x[static_cast<std::size_t>(i)] - next.xhat[static_cast<std::size_t>(i)]) - (xp(i) - xhp(i));
    }
    for (int i = 0; i < 2 * n; ++i) {
      long double r = 0;
      for (int j = 0; j < 2 * n; ++j) r += w.rel[static_cast<std::size_t>(i)][static_cast<std::size_t>(j)].get_d() * std::fabs(z[static_cast<std::size_t>(j)]);
      const long double lo = w.lo[static_cast<std::size_t>(i)].get_d() - r, hi = w.hi[static_cast<std::size_t>(i)].get_d() + r;
      if (wz[static_cast<std::size_t>(i)] < lo / 2 || wz[static_cast<std::size_t>(i)] > hi / 2) ++halfViolations;
      ASSERT_GE(wz[static_cast<std::size_t>(i)], lo) << "component " << i << " at step " << k;
      ASSERT_LE(wz[static_cast<std::size_t>(i)], hi) << "component " << i << " at step " << k;
      worst[static_cast<std::size_t>(i)] =
          std::max(worst[static_cast<std::size_t>(i)], static_cast<double>(std::fabs(wz[static_cast<std::size_t>(i)]) / std::max(-lo, hi)));
    }
  }
  std::string line;
  for (double v : worst) line += " " + std::to_string(v);
  std::printf("[ rounding ] largest |w_i| / its bound over 3000 steps:%s\n", line.c_str());
  // The box is not loose: half of it is refused by the real step.
  EXPECT_GT(halfViolations, 0);
}

// The decay check refuses a P that does not satisfy it, and the invariant-level check a
// level computed from a rounding box smaller than the step's.
TEST(UltimateBound, PerturbedPAndTooSmallRoundingAreRefused) {
  const Designed& d = robot();
  ASSERT_TRUE(d.run.certified());
  const Spec& spec = d.spec;
  const auto solver = solver::makeCsdpSolver();
  const std::vector<bounds::LoopVertex> v = bounds::loopVertices(spec, d.poly, d.run.design.K, d.run.design.L, {});
  const bounds::DecayCertificate decay = bounds::fastestDecay(v, spec.firmware.rateHz, *solver, {});
  ASSERT_TRUE(decay.proven) << decay.failure;
  EXPECT_LT(decay.rho, 1);
  EXPECT_TRUE(bounds::checkDecay(v, spec.firmware.rateHz, decay.P, decay.lambda).empty());
  // P with its observer block shrunk: the coupling term then dominates.
  verify::RationalMatrix shrunk = decay.P;
  for (int r = 4; r < 8; ++r)
    for (int c = 4; c < 8; ++c) shrunk(r, c) *= mpq_class(1, 100);
  for (int r = 0; r < 4; ++r)
    for (int c = 4; c < 8; ++c) shrunk(r, c) = shrunk(c, r) = 0;
  EXPECT_FALSE(bounds::checkDecay(v, spec.firmware.rateHz, shrunk, decay.lambda).empty());
  // A faster decay than proven is refused with the same P.
  EXPECT_FALSE(bounds::checkDecay(v, spec.firmware.rateHz, decay.P, decay.lambda * 2 + 1).empty());

  const Eigen::VectorXd peaks = codegen::loopPeaks(spec, d.run.design.K, d.run.design.L, codegen::defaultPeakSteps(spec));
  const codegen::FixedPointRounding w = codegen::fixedPointRounding(spec, d.run.design.K, d.run.design.L, peaks, 0);
  const bounds::UltimateBound b = bounds::ultimateBound(spec, decay.P, decay.rho, w);
  ASSERT_TRUE(b.proven) << b.failure;
  EXPECT_TRUE(bounds::provesInvariantLevel(decay.P, decay.rho, w, b.cExact));
  codegen::FixedPointRounding small = w;
  for (auto& q : small.lo) q /= 4;
  for (auto& q : small.hi) q /= 4;
  const bounds::UltimateBound tooSmall = bounds::ultimateBound(spec, decay.P, decay.rho, small);
  ASSERT_TRUE(tooSmall.proven);
  EXPECT_LT(tooSmall.c, b.c);
  EXPECT_FALSE(bounds::provesInvariantLevel(decay.P, decay.rho, w, tooSmall.cExact));
  // Every bound is a fraction of its state's peak, not a vacuous one.
  for (int i = 0; i < spec.n(); ++i) EXPECT_LT(b.bound[static_cast<std::size_t>(i)], 0.2 * peaks(i)) << "x" << i + 1;
}

// Every vertex, exactly: what maxOverBox must agree with.
mpq_class maxOverEveryVertex(const verify::RationalMatrix& P, const std::vector<mpq_class>& lo, const std::vector<mpq_class>& hi) {
  const int n = P.rows();
  mpq_class best = 0;
  for (unsigned long vertex = 0; vertex < (1UL << n); ++vertex) {
    mpq_class v = 0;
    for (int r = 0; r < n; ++r)
      for (int c = 0; c < n; ++c)
        v += (((vertex >> r) & 1UL) ? hi : lo)[static_cast<std::size_t>(r)] * P(r, c) *
             (((vertex >> c) & 1UL) ? hi : lo)[static_cast<std::size_t>(c)];
    best = std::max(best, v);
  }
  return best;
}

// The screen in double keeps every vertex that can attain the maximum: vertices whose
// values differ by far less than double can tell apart (1e-30 relative) are all evaluated
// exactly, and random boxes and P agree with the evaluation of every vertex.
TEST(UltimateBound, MaxOverBoxIsTheExactMaximumEvenWhereDoubleCannotTellTheVerticesApart) {
  const verify::RationalMatrix identity = verify::RationalMatrix::identity(2);
  const mpq_class tiny(1, mpz_class("1000000000000000000000000000000"));
  const std::vector<mpq_class> lo{-(1 + tiny), mpq_class(-1)}, hi{mpq_class(1), 1 + 2 * tiny};
  EXPECT_EQ(bounds::maxOverBox(identity, lo, hi), (1 + tiny) * (1 + tiny) + (1 + 2 * tiny) * (1 + 2 * tiny));
  const std::vector<mpq_class> loSwapped{mpq_class(-1), -(1 + 2 * tiny)}, hiSwapped{1 + tiny, mpq_class(1)};
  EXPECT_EQ(bounds::maxOverBox(identity, loSwapped, hiSwapped), (1 + tiny) * (1 + tiny) + (1 + 2 * tiny) * (1 + 2 * tiny));

  std::mt19937 random(7);
  std::uniform_int_distribution<int> entry(-1000, 1000);
  for (int trial = 0; trial < 20; ++trial) {
    const int n = 2 + trial % 6;
    verify::RationalMatrix M(n, n);
    for (int r = 0; r < n; ++r)
      for (int c = 0; c < n; ++c) M(r, c) = mpq_class(entry(random), 1 + std::abs(entry(random)));
    const verify::RationalMatrix P = M.transpose() * M;
    std::vector<mpq_class> low(static_cast<std::size_t>(n)), high(static_cast<std::size_t>(n));
    for (int i = 0; i < n; ++i) {
      const mpq_class a(entry(random), 997), b(entry(random), 991);
      low[static_cast<std::size_t>(i)] = std::min(a, b);
      high[static_cast<std::size_t>(i)] = trial % 3 == 0 ? -low[static_cast<std::size_t>(i)] : std::max(a, b);
    }
    EXPECT_EQ(bounds::maxOverBox(P, low, high), maxOverEveryVertex(P, low, high)) << "trial " << trial;
  }
}

// What synth runs: one common P for every scenario, each scenario's decay proven with it
// (decayOf), the noise verdicts and the largest amplitude of that P, each proven exactly;
// a perturbed P or gain is refused.
TEST(LoopBounds, OneCommonPProvesEveryScenarioAndRefusesAPerturbedOne) {
  const Designed& d = robot();
  ASSERT_TRUE(d.run.certified());
  const Spec& spec = d.spec;
  const auto solver = solver::makeCsdpSolver();
  const Eigen::VectorXd peaks = codegen::loopPeaks(spec, d.run.design.K, d.run.design.L, 2000);
  verify::RationalMatrix common;
  const auto all = bounds::fixedPointBounds(spec, d.poly, d.run.design.K, d.run.design.L, peaks, *solver, {}, &common);
  ASSERT_EQ(all.size(), 4u);
  ASSERT_EQ(common.rows(), 2 * spec.n());
  for (const bounds::ScenarioBound& b : all) {
    ASSERT_TRUE(b.decay.proven) << b.scenario << ": " << b.decay.failure;
    EXPECT_TRUE(b.bound.proven) << b.scenario << ": " << b.bound.failure;
    EXPECT_LT(b.decay.rho, 1);
    const auto vertices = bounds::loopVertices(spec, d.poly, d.run.design.K, d.run.design.L, b.noise);
    EXPECT_EQ(bounds::checkDecay(vertices, spec.firmware.rateHz, b.decay.P, b.decay.lambda), "") << b.scenario;
    // The decay decayOf claims is near the largest this P allows: twice it fails.
    EXPECT_NE(bounds::checkDecay(vertices, spec.firmware.rateHz, b.decay.P, 2 * b.decay.lambda), "") << b.scenario;
  }
  const bounds::NoiseReport r = bounds::noiseVerdicts(spec, d.poly, d.run.design.K, d.run.design.L, &common, *solver, {});
  ASSERT_TRUE(r.notCovered.empty()) << r.notCovered;
  for (const bounds::NoiseVerdict& v : r.scenarios) {
    EXPECT_TRUE(v.continuous) << v.scenario;
    EXPECT_TRUE(v.discrete) << v.scenario;
  }
  for (const auto* range : {&r.yContinuous, &r.yDiscrete, &r.yfContinuous, &r.yfDiscrete}) {
    EXPECT_TRUE(range->withOneP);
    EXPECT_GE(range->proven, 0.45);
    EXPECT_LT(range->proven, range->refused);
  }
  const double rate = spec.firmware.rateHz;
  EXPECT_EQ(bounds::checkDecay(bounds::loopVertices(spec, d.poly, d.run.design.K, d.run.design.L, bounds::Noise{r.yfDiscrete.proven, true}),
                               rate, common, 0), "");
  // Past the end the P's own double test failed at, the exact check refuses it too.
  EXPECT_NE(bounds::checkDecay(bounds::loopVertices(spec, d.poly, d.run.design.K, d.run.design.L, bounds::Noise{r.yfDiscrete.refused + 0.01, true}),
                               rate, common, 0), "");
  // A perturbed P, and the common P with a perturbed gain, are refused.
  verify::RationalMatrix bad = common;
  bad(0, 0) = bad(0, 0) / 4;
  EXPECT_FALSE(bounds::decayOf(bounds::loopVertices(spec, d.poly, d.run.design.K, d.run.design.L, bounds::Noise{}), rate, bad).proven);
  Eigen::MatrixXd L2 = d.run.design.L;
  L2(0, 0) *= 1.5;
  EXPECT_FALSE(bounds::decayOf(bounds::loopVertices(spec, d.poly, d.run.design.K, L2, bounds::Noise{}), rate, common).proven);
}

// solveDecay over part of the vertices: the robot's y-only and y-and-f noise vertices (and
// their b'' near-copies, the observer's second column being ~1e-13). A P solved over the
// y-only part alone misses the y-and-f vertices, so the screen must catch it and add them:
// started from either part, the P returned holds exactly at every vertex, counted in solves.
// The solve asks for a decay (lambda = 2) and the exact check for none, which leaves room for
// the P's rounding to 24 bits, as synth's decayOf does.
TEST(DecayLyapunov, SolveOverAPartIsScreenedAtEveryVertex) {
  const Designed& d = robot();
  ASSERT_TRUE(d.run.certified());
  const double rate = d.spec.firmware.rateHz;
  std::vector<bounds::LoopVertex> all = bounds::loopVertices(d.spec, d.poly, d.run.design.K, d.run.design.L, {0.1, false});
  const std::size_t yOnly = all.size();
  for (bounds::LoopVertex& v : bounds::loopVertices(d.spec, d.poly, d.run.design.K, d.run.design.L, {0.45, true})) all.push_back(std::move(v));
  const std::vector<bounds::LoopVertex> yPart(all.begin(), all.begin() + static_cast<std::ptrdiff_t>(yOnly));
  const auto csdp = solver::makeCsdpSolver();
  const solver::CountingSolver counted(*csdp);
  // The y-only part's own P does not serve the y-and-f vertices.
  const auto alone = bounds::solveDecay(yPart, rate, 2.0, counted, {});
  ASSERT_TRUE(alone.has_value());
  EXPECT_EQ(bounds::checkDecay(yPart, rate, *alone, 0), "");
  EXPECT_NE(bounds::checkDecay(all, rate, *alone, 0), "");
  for (const bool yFirst : {true, false}) {
    std::vector<bool> first(all.size(), false);
    for (std::size_t k = 0; k < all.size(); ++k) first[k] = (k < yOnly) == yFirst;
    const int before = counted.solves();
    const auto P = bounds::solveDecay(all, rate, 2.0, counted, {}, first);
    ASSERT_TRUE(P.has_value()) << yFirst;
    EXPECT_EQ(bounds::checkDecay(all, rate, *P, 0), "") << yFirst;
    // From the y-and-f part: one solve settles it; from the y-only part, a second with the
    // violated vertices added.
    EXPECT_EQ(counted.solves() - before, yFirst ? 2 : 1) << yFirst;
  }
}

// A design on the D-scaled relaxation (three robots in a chain): the clean scenario's
// bound comes from the sampled-data certificate proven on the relaxation (its P and rho),
// and holds up as the vertex version does (a quarter of the rounding is refused); the
// noisy scenarios say they are not modelled there.
TEST(LoopBounds, CleanBoundOfARelaxedDesignComesFromTheRelaxation) {
  const Spec spec = parseSpec(bench::chainSpec(3) + "[firmware]\nrate_hz = 1000\narithmetic = \"fixed\"\n", "chain3.toml");
  const Polytope poly = buildPolytope(spec);
  const auto solver = solver::makeCsdpSolver();
  const pipeline::DesignRun run = pipeline::designAndCertify(spec, poly, *solver, {});
  ASSERT_EQ(run.relaxation, "d-scaling");
  ASSERT_TRUE(run.certified());
  const synth::Synthesis& s = run.design;
  const int n = spec.n();
  Eigen::MatrixXd P = Eigen::MatrixXd::Zero(2 * n, 2 * n);
  P.topLeftCorner(n, n) = s.Pc;
  P.bottomRightCorner(n, n) = s.P0;
  const sampled::SampledVerdict v = sampled::checkSampled(spec, poly, s.K, s.L, s.cost.Mplus, *solver, {}, false, false, &P);
  ASSERT_EQ(v.relaxation, "d-scaling");
  ASSERT_TRUE(v.solve.certified);
  // The P and multiplier are proven for the ideal loop at the rate (what the bound's w is against).
  Eigen::VectorXd z0(2 * n);
  z0 << spec.design.x0, spec.design.x0 - spec.design.xhat0;
  const sampled::DiscreteLft loop = sampled::discreteLft(sampled::idealModel(poly, s.K, s.L, 1000.0), s.cost.Mplus, z0);
  EXPECT_TRUE(sampled::provenDiscreteRelaxed(loop, v.solve.cert.P, v.solve.multiplier, spec.design.verifyMargin));
  const bounds::RelaxedDecay decay{verify::RationalMatrix::fromDouble(v.solve.cert.P), mpq_class(v.solve.cert.rhoMax)};
  const Eigen::VectorXd peaks = codegen::loopPeaks(spec, s.K, s.L, 2000);
  EXPECT_EQ(bounds::fixedPointBounds(spec, poly, s.K, s.L, peaks, *solver, {}).front().bound.failure, bounds::verticesNotCovered(spec, poly));
  const std::vector<bounds::ScenarioBound> all = bounds::fixedPointBounds(spec, poly, s.K, s.L, peaks, *solver, {}, nullptr, &decay);
  ASSERT_EQ(all.size(), 4u);
  for (const bounds::ScenarioBound& b : all) {
    if (b.noise.amplitudeY > 0) {
      EXPECT_FALSE(b.bound.proven) << b.scenario;
      EXPECT_NE(b.bound.failure.find("not modelled"), std::string::npos) << b.bound.failure;
      continue;
    }
    ASSERT_TRUE(b.decay.proven);
    EXPECT_EQ(b.decay.rho, decay.rho);
    ASSERT_TRUE(b.bound.proven) << b.bound.failure;
    const codegen::FixedPointRounding w = codegen::fixedPointRounding(spec, s.K, s.L, peaks, 0);
    EXPECT_TRUE(bounds::provesInvariantLevel(decay.P, decay.rho, w, b.bound.cExact));
    codegen::FixedPointRounding small = w;
    for (auto& q : small.lo) q /= 4;
    for (auto& q : small.hi) q /= 4;
    EXPECT_FALSE(bounds::provesInvariantLevel(decay.P, decay.rho, small, bounds::ultimateBound(spec, decay.P, decay.rho, small).cExact * mpq_class(1, 2)));
    EXPECT_TRUE(bounds::provesInvariantLevel(decay.P, decay.rho, small, bounds::ultimateBound(spec, decay.P, decay.rho, small).cExact));
    EXPECT_FALSE(bounds::provesInvariantLevel(decay.P, decay.rho, w, bounds::ultimateBound(spec, decay.P, decay.rho, small).cExact));
  }
  // What synth uses: a P solved for decay on the relaxation, proven for the loop without
  // its cost weight; tighter, and a perturbed one is refused.
  const sampled::RelaxedDecayProof fast = sampled::relaxedDecay(spec, poly, s.K, s.L, s.cost.Mplus, &P, v, *solver, {});
  ASSERT_TRUE(fast.proven);
  EXPECT_LT(fast.rho, v.solve.cert.rhoMax);
  const sampled::DiscreteLft bare = sampled::withoutCost(loop);
  EXPECT_TRUE(sampled::provenDiscreteRelaxed(bare, fast.P, fast.D, 0.0));
  Eigen::MatrixXd shrunk = fast.P;
  shrunk.bottomRightCorner(n, n) *= 1e-4;
  EXPECT_FALSE(sampled::provenDiscreteRelaxed(bare, shrunk, fast.D, 0.0));
  const bounds::RelaxedDecay fastDecay{verify::RationalMatrix::fromDouble(fast.P), mpq_class(fast.rho)};
  const std::vector<bounds::ScenarioBound> tight = bounds::fixedPointBounds(spec, poly, s.K, s.L, peaks, *solver, {}, nullptr, &fastDecay);
  ASSERT_TRUE(tight.front().bound.proven) << tight.front().bound.failure;
  for (int i = 0; i < 2 * n; ++i) {
    const double peak = i < n ? peaks(i) : std::fabs(spec.design.x0(i - n) - spec.design.xhat0(i - n));
    EXPECT_LT(tight.front().bound.bound[static_cast<std::size_t>(i)], 0.1 * peak) << i;
  }
}

// design.noise_amplitude: step 2 with the noise vertices gives an L whose noisy loop is
// proven (continuous, at that amplitude, both shapes), and whose clean certificate holds.
TEST(NoiseDesign, ObserverDesignedWithTheNoiseIsCertifiedAtItsAmplitude) {
  const Designed& d = robot();
  ASSERT_TRUE(d.run.certified());
  const auto solver = solver::makeCsdpSolver();
  std::string message;
  const auto noisy = bounds::designObserverForNoise(d.spec, d.poly, d.run.design.K, d.run.design.cost.Mplus, 0.45, *solver,
                                                    {}, message);
  ASSERT_TRUE(noisy.has_value()) << message;
  EXPECT_LE(noisy->L.operatorNorm(), d.spec.design.maxGainL * (1 + 1e-6));
  for (const bool onF : {false, true}) {
    const auto v = bounds::loopVertices(d.spec, d.poly, d.run.design.K, noisy->L, bounds::Noise{0.45, onF});
    EXPECT_EQ(v.size(), 32u);
    EXPECT_TRUE(bounds::fastestDecay(v, 0.0, *solver, {}, false).proven) << "onF " << onF;
  }
  const verify::CostTerms cost{d.run.design.cost.M, d.run.design.cost.Mplus, 0.0};
  EXPECT_TRUE(verify::certifyAugmented(d.poly, cost, d.run.design.K, noisy->L, noisy->Pc, noisy->P0, 1e-9).certified);
}

// Where the noise design helps (specs/table1_noise.toml, docs/sampled-data.md): Table I at
// gamma = 200. The plain observer is certified without noise but no V is found for
// sine140's noise (y times 1 + 0.1 s); the observer designed with that noise is proven for
// it, continuous and Euler at 1 kHz. Fails if the noise design stops helping, or if a
// perturbed gain passes the exact check with the noise design's P.
TEST(NoiseDesign, HelpsWhereThePlainObserverIsNotCertifiedForTheNoise) {
  const std::string text = readFile(OBSCTL_SOURCE_DIR "/specs/table1_noise.toml");
  const Designed d = design(text, "table1_noise.toml");
  ASSERT_TRUE(d.run.certified());
  const Spec& spec = d.spec;
  ASSERT_EQ(spec.design.noiseAmplitude, 0.1);
  const bounds::Noise sine140{0.1, false};
  const auto solver = solver::makeCsdpSolver();
  const Eigen::MatrixXd& K = d.run.design.K;
  // The plain design (designAndCertify does not apply noise_amplitude; synth does).
  const auto plain = bounds::loopVertices(spec, d.poly, K, d.run.design.L, sine140);
  EXPECT_FALSE(bounds::fastestDecay(plain, 0.0, *solver, {}, false).proven);
  EXPECT_FALSE(bounds::fastestDecay(plain, spec.firmware.rateHz, *solver, {}, false).proven);
  std::string message;
  const auto noisy = bounds::designObserverForNoise(spec, d.poly, K, d.run.design.cost.Mplus, 0.1, *solver, {}, message);
  ASSERT_TRUE(noisy.has_value()) << message;
  const verify::CostTerms cost{d.run.design.cost.M, d.run.design.cost.Mplus, 0.0};
  EXPECT_TRUE(verify::certifyAugmented(d.poly, cost, K, noisy->L, noisy->Pc, noisy->P0, spec.design.verifyMargin).certified);
  const auto vertices = bounds::loopVertices(spec, d.poly, K, noisy->L, sine140);
  for (const double rate : {0.0, spec.firmware.rateHz}) {
    const bounds::DecayCertificate proven = bounds::fastestDecay(vertices, rate, *solver, {}, false);
    ASSERT_TRUE(proven.proven) << "rate " << rate << ": " << proven.failure;
    // The same P with the plain L, or with the noise design's L perturbed, is refused.
    EXPECT_NE(bounds::checkDecay(plain, rate, proven.P, 0), "") << "rate " << rate;
    Eigen::MatrixXd L2 = noisy->L;
    L2.col(0) *= 1.2;
    EXPECT_NE(bounds::checkDecay(bounds::loopVertices(spec, d.poly, K, L2, sine140), rate, proven.P, 0), "") << "rate " << rate;
  }
}

// A box spec: f2 = x1^2 has no global bound, so every claim is regional. Its proven
// level set, sampled on its boundary and simulated (continuous: RK4; the Euler loop at
// rate_hz as the firmware runs it), stays in the box, V never grows, and the state converges.
constexpr const char* kBoxSpec = R"spec(name = "box2"
[plant]
A = [[0.0, 1.0], [-1.0, -1.0]]
B = [[0.0], [1.0]]
f = ["0", "x1^2"]
g = ["x1"]
box = {lo = [-1.0, -0.8], hi = [0.6, 1.0]}
[design]
Q = 1.0
R = [[1.0]]
S = [[0.0], [0.0]]
x0 = [0.2, 0.0]
xhat0 = [0.0, 0.0]
K_max = 20.0
L_max = 20.0
[firmware]
rate_hz = 100
)spec";

using Vec = Eigen::Vector4d;  // z-free simulation state (x1, x2, xhat1, xhat2)

Vec derivative(const Vec& s, const Eigen::MatrixXd& K, const Eigen::MatrixXd& L) {
  const double u = -(K(0, 0) * s(2) + K(0, 1) * s(3));
  const double innov = s(0) - s(2);
  Vec d;
  d << s(1), -s(0) - s(1) + u + s(0) * s(0), s(3) + L(0, 0) * innov, -s(2) - s(3) + u + s(2) * s(2) + L(1, 0) * innov;
  return d;
}

bool inBox(const Vec& s, const StateBox& box) {
  for (int i = 0; i < 2; ++i)
    for (const double v : {s(i), s(2 + i)})
      if (v < box.lo(i) || v > box.hi(i)) return false;
  return true;
}

double lyapunov(const Vec& s, const Eigen::Matrix4d& P) {
  Vec z;
  z << s(0), s(1), s(0) - s(2), s(1) - s(3);
  return z.dot(P * z);
}

void simulateBoundary(const Spec& spec, const Eigen::MatrixXd& K, const Eigen::MatrixXd& L, const bounds::RegionLevel& level,
                      bool euler) {
  const Eigen::Matrix4d P = level.P.toLongDouble().cast<double>();
  const Eigen::Matrix4d Linv = Eigen::LLT<Eigen::Matrix4d>(P).matrixL().toDenseMatrix().inverse();
  std::mt19937_64 rng(7);
  std::normal_distribution<double> normal;
  const double h = euler ? 1.0 / spec.firmware.rateHz : 1e-3;
  double touched = 0.0;  // how close a boundary point comes to a face: the level is the largest
  for (int sample = 0; sample < 64; ++sample) {
    Eigen::Vector4d dir;
    for (int i = 0; i < 4; ++i) dir(i) = normal(rng);
    // z = sqrt(c) L^-T u with |u| = 1: V(z) = c, just inside by the 1e-9 below.
    const Eigen::Vector4d z = std::sqrt(level.c * (1 - 1e-9)) * Linv.transpose() * dir.normalized();
    Vec s;
    s << z(0), z(1), z(0) - z(2), z(1) - z(3);
    for (int i = 0; i < 2; ++i) {
      touched = std::max({touched, s(i) / spec.box->hi(i), s(i) / spec.box->lo(i), s(2 + i) / spec.box->hi(i), s(2 + i) / spec.box->lo(i)});
    }
    double v = lyapunov(s, P);
    const double v0 = v;
    for (int k = 0; k < static_cast<int>(20.0 / h); ++k) {
      if (euler) {
        s += h * derivative(s, K, L);
      } else {
        const Vec k1 = derivative(s, K, L), k2 = derivative(s + 0.5 * h * k1, K, L), k3 = derivative(s + 0.5 * h * k2, K, L),
                  k4 = derivative(s + h * k3, K, L);
        s += h / 6.0 * (k1 + 2 * k2 + 2 * k3 + k4);
      }
      ASSERT_TRUE(inBox(s, *spec.box)) << (euler ? "Euler" : "continuous") << " sample " << sample << " left the box at step " << k;
      const double next = lyapunov(s, P);
      ASSERT_LE(next, v * (1 + 1e-9) + 1e-15) << "V grew at step " << k;
      v = next;
    }
    EXPECT_LT(v, 1e-6 * v0) << "sample " << sample << " did not converge";
  }
  // Some boundary samples reach most of the way to a face (the tangent point is one).
  EXPECT_GT(touched, 0.5);
}

TEST(ProvenRegion, BoxSpecLevelSetStaysInTheBoxAndConverges) {
  const Designed d = design(kBoxSpec, "box2.toml");
  ASSERT_TRUE(d.run.certified());
  ASSERT_TRUE(d.poly.regional);
  const auto solver = solver::makeCsdpSolver();
  const bounds::ProvenRegion r = bounds::provenRegion(d.spec, d.poly, d.run.design.K, d.run.design.L, d.run.design.Pc,
                                                      d.run.design.P0, d.run.augmented.certified, *solver, {});
  ASSERT_TRUE(r.continuous.proven) << r.continuous.failure;
  ASSERT_TRUE(r.discrete.proven) << r.discrete.failure;
  EXPECT_GT(r.continuous.c, 0.0);
  EXPECT_GT(r.discrete.c, 0.0);
  std::printf("[ region ] continuous c = %g (start V = %g, %s), Euler at %g Hz c = %g (start V = %g, %s)\n", r.continuous.c,
              r.continuous.v0, r.continuous.startInside ? "inside" : "outside", d.spec.firmware.rateHz, r.discrete.c,
              r.discrete.v0, r.discrete.startInside ? "inside" : "outside");
  simulateBoundary(d.spec, d.run.design.K, d.run.design.L, r.continuous, false);
  simulateBoundary(d.spec, d.run.design.K, d.run.design.L, r.discrete, true);
}

// The level is the largest inside the box: its tangent point on the nearest face is on
// that face, so scaling the level up by 1 % puts a point of it outside.
TEST(ProvenRegion, LevelTouchesTheBox) {
  Spec spec = parseSpec(kBoxSpec, "box2.toml");
  Eigen::Matrix4d P = Eigen::Matrix4d::Identity();
  P(0, 1) = P(1, 0) = 0.3;
  const bounds::RegionLevel level = bounds::levelInBox(spec, verify::RationalMatrix::fromDouble(P));
  ASSERT_TRUE(level.proven);
  // Max of a^T z over {z^T P z <= c} is sqrt(c a^T P^-1 a): the smallest face distance ratio.
  const Eigen::Matrix4d Pinv = P.inverse();
  double worst = 0.0;
  for (int i = 0; i < 2; ++i) {
    Eigen::Vector4d ax = Eigen::Vector4d::Zero(), axh = Eigen::Vector4d::Zero();
    ax(i) = 1;
    axh(i) = 1;
    axh(2 + i) = -1;
    for (const Eigen::Vector4d& a : {ax, axh}) {
      const double reach = std::sqrt(level.c * a.dot(Pinv * a));
      worst = std::max({worst, reach / spec.box->hi(i), reach / -spec.box->lo(i)});
    }
  }
  EXPECT_LE(worst, 1.0);
  EXPECT_GT(worst, 1.0 - 1e-9);
}

// A design that left the vertices for the D-scaled LMI (three robots in a chain: 64 step-2
// blocks) gets no vertex-enumerating bound: each says why, and none is attempted (with
// noise, 4^q 2^r blocks and more, a dozen solves each).
TEST(LoopBounds, DesignsOnTheRelaxationAreNotEnumerated) {
  const Spec spec = parseSpec(bench::chainSpec(3) + "[firmware]\nrate_hz = 1000\narithmetic = \"fixed\"\n", "chain3.toml");
  const Polytope poly = buildPolytope(spec);
  const std::string why = bounds::verticesNotCovered(spec, poly);
  EXPECT_NE(why.find("d-scaling"), std::string::npos) << why;
  const auto solver = solver::makeCsdpSolver();
  const Eigen::MatrixXd K = Eigen::MatrixXd::Zero(spec.m(), spec.n()), L = Eigen::MatrixXd::Zero(spec.n(), spec.p());
  EXPECT_EQ(bounds::noiseReport(spec, poly, K, L, *solver, {}).notCovered, why);
  const std::vector<bounds::ScenarioBound> b =
      bounds::fixedPointBounds(spec, poly, K, L, Eigen::VectorXd::Ones(spec.n()), *solver, {});
  ASSERT_EQ(b.size(), 1u);
  EXPECT_EQ(b[0].bound.failure, why);
  EXPECT_TRUE(bounds::verticesNotCovered(robot().spec, robot().poly).empty());
}

}  // namespace
}  // namespace obsctl
