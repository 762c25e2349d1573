// Synthesis time: both LMI steps on the robot, and on chains of N robots to show how the
// cost grows with the vertex count. The solve runs in a child process, which the CPU
// column misses: cpu_ms_with_solver adds the children's CPU time.
#include <benchmark/benchmark.h>

#include "chain_spec.hpp"
#include "util/phase_clock.hpp"
#include "polytope/polytope.hpp"
#include "sampled/discrete_certificate.hpp"
#include "sampled/discrete_lyapunov.hpp"
#include "sampled/rate_range.hpp"
#include "synth/synthesis.hpp"
#include "util/atomic_file.hpp"

namespace {

using namespace obsctl;
using obsctl::util::cpuSecondsWithChildren;

void runSynthesis(benchmark::State& state, const std::string& text) {
  const Spec spec = parseSpec(text, "bench.toml");
  const Polytope poly = buildPolytope(spec);
  const auto solver = solver::makeCsdpSolver();
  double solverSeconds = 0.0;
  int iterations = 0;
  const double cpuStart = cpuSecondsWithChildren();
  for (auto _ : state) {
    const synth::Synthesis d = synth::synthesize(spec, poly, *solver, {});
    if (!d.solved()) state.SkipWithError("synthesis failed");
    solverSeconds += d.step1.solve.seconds + d.step2.solve.seconds;
    iterations = d.step1.solve.iterations + d.step2.solve.iterations;
    benchmark::DoNotOptimize(d.K.data());
  }
  state.counters["cpu_ms_with_solver"] = benchmark::Counter(1e3 * (cpuSecondsWithChildren() - cpuStart), benchmark::Counter::kAvgIterations);
  state.counters["vertices"] = static_cast<double>(poly.fVertexCount() * poly.fVertexCount() * poly.gVertexCount());
  state.counters["states"] = spec.n();
  state.counters["solver_ms"] = benchmark::Counter(1e3 * solverSeconds, benchmark::Counter::kAvgIterations);
  state.counters["ipm_iterations"] = iterations;
}

void BM_SynthRobot(benchmark::State& state) {
  runSynthesis(state, readFile(OBSCTL_SOURCE_DIR "/specs/flexible_joint.toml"));
}
BENCHMARK(BM_SynthRobot)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_SynthChain(benchmark::State& state) { runSynthesis(state, bench::chainSpec(static_cast<int>(state.range(0)))); }
BENCHMARK(BM_SynthChain)->DenseRange(1, 4)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(1);

// The sampled-data certificate of the robot's design at 1 kHz: the P search alone, the
// exact check alone (margins and decrease rates), and the whole certified-rate bisection.
struct RobotLoop {
  Spec spec;
  Polytope poly;
  synth::Synthesis design;
  sampled::DiscreteLoop loopAt(double rate) const {
    Eigen::VectorXd z0(2 * spec.n());
    z0 << spec.design.x0, spec.design.x0 - spec.design.xhat0;
    return sampled::augmentedLoop(sampled::idealModel(poly, design.K, design.L, rate), design.cost.Mplus, z0);
  }
};
const RobotLoop& robotLoop() {
  static const RobotLoop r = [] {
    RobotLoop out{parseSpec(readFile(OBSCTL_SOURCE_DIR "/specs/flexible_joint.toml"), "bench.toml"), {}, {}};
    out.poly = buildPolytope(out.spec);
    out.design = synth::synthesize(out.spec, out.poly, *solver::makeCsdpSolver(), {});
    return out;
  }();
  return r;
}

void BM_SampledSearchRobot(benchmark::State& state) {
  const RobotLoop& r = robotLoop();
  const sampled::DiscreteLoop loop = r.loopAt(1000.0);
  const auto solver = solver::makeCsdpSolver();
  const double cpuStart = cpuSecondsWithChildren();
  for (auto _ : state) {
    const auto found = sampled::findDiscreteLyapunov(loop, sampled::LyapunovShape::BlockDiagonal, {}, *solver, {});
    if (!found.solved()) state.SkipWithError("no P");
  }
  state.counters["cpu_ms_with_solver"] = benchmark::Counter(1e3 * (cpuSecondsWithChildren() - cpuStart), benchmark::Counter::kAvgIterations);
}
BENCHMARK(BM_SampledSearchRobot)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_SampledExactCheckRobot(benchmark::State& state) {
  const RobotLoop& r = robotLoop();
  const sampled::DiscreteLoop loop = r.loopAt(1000.0);
  const auto found = sampled::findDiscreteLyapunov(loop, sampled::LyapunovShape::BlockDiagonal, {}, *solver::makeCsdpSolver(), {});
  for (auto _ : state) {
    const auto cert = sampled::certifyDiscrete(loop, found.P, r.spec.design.verifyMargin);
    if (!cert.certified()) state.SkipWithError("not certified");
  }
}
BENCHMARK(BM_SampledExactCheckRobot)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_SampledRateRangeRobot(benchmark::State& state) {
  const RobotLoop& r = robotLoop();
  const auto solver = solver::makeCsdpSolver();
  sampled::RateRangeOptions options;
  options.requiredRelativeMargin = r.spec.design.verifyMargin;
  int solves = 0;
  const double cpuStart = cpuSecondsWithChildren();
  for (auto _ : state) {
    const auto range = sampled::certifiedRateRange([&](double rate) { return r.loopAt(rate); }, options, *solver, {});
    if (!range.found) state.SkipWithError("no certified rate");
    solves = range.solves;
  }
  state.counters["cpu_ms_with_solver"] = benchmark::Counter(1e3 * (cpuSecondsWithChildren() - cpuStart), benchmark::Counter::kAvgIterations);
  state.counters["solves"] = solves;
}
BENCHMARK(BM_SampledRateRangeRobot)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
