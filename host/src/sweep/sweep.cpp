#include "sweep/sweep.hpp"

#include <algorithm>
#include <chrono>
#include <exception>
#include <limits>
#include <stdexcept>
#include <string>

#include "polytope/polytope.hpp"
#include "spec/input_error.hpp"
#include "spec/spec.hpp"
#include "sweep/baseline.hpp"
#include "sweep/dmvt.hpp"
#include "sweep/point_wire.hpp"
#include "sweep/sector_model.hpp"
#include "solver/isolation.hpp"

namespace obsctl::sweep {
namespace {

MethodOutcome notApplicable(const std::string& method, const std::string& step, const std::string& why) {
  MethodOutcome out;
  out.method = method;
  out.step = step;
  out.verdict = Verdict::NotApplicable;
  out.reason = why;
  return out;
}

double seconds(std::chrono::steady_clock::time_point since) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - since).count();
}

}  // namespace

SweepPoint sweepPoint(const Spec& spec, double value, const solver::SdpSolver& solver,
                      const solver::SdpOptions& options, const SweepSettings& settings) {
  const auto start = std::chrono::steady_clock::now();
  const Polytope poly = buildPolytope(spec);
  SweepPoint point;
  point.value = value;
  point.regional = poly.regional;
  point.lipschitz = lipschitzConstant(spec, poly);
  point.limits = analyticLimits(spec.A, spec.B, poly.C);

  Spec vertices = spec;
  if (settings.relaxationRows) vertices.design.relaxation = "vertices";
  const DmvtOutcome dmvt = runDmvt(vertices, poly, solver, options);
  point.outcomes.push_back(dmvt.step1);
  point.outcomes.push_back(dmvt.step2);
  if (settings.relaxationRows) {
    Spec relaxed = spec;
    relaxed.design.relaxation = "d-scaling";
    const DmvtOutcome r = runDmvt(relaxed, poly, solver, options);
    point.outcomes.push_back(r.step1);
    point.outcomes.push_back(r.step2);
  }

  // The baselines are for y = C x: with a varying output Jacobian they do not apply.
  const bool linearOutput = poly.gCoords.empty();
  const BaselineRun run{spec, poly, solver, options};
  const double none = std::numeric_limits<double>::infinity();
  if (linearOutput) {
    const SectorModel classical = classicalModel(spec, poly, point.lipschitz);
    point.outcomes.push_back(runObserverBaseline(
        "lipschitz", classical, {point.lipschitz, point.limits.observer, "sigma_min(A N_C)"}, run));
    point.outcomes.push_back(runControllerBaseline(
        "lipschitz", classical, {point.lipschitz, point.limits.controller, "sigma_min(A^T N_B)"}, run));
  } else {
    point.outcomes.push_back(notApplicable("lipschitz", "observer", "the output is nonlinear"));
    point.outcomes.push_back(notApplicable("lipschitz", "controller", "the output is nonlinear"));
  }
  if (linearOutput && !poly.fCoords.empty()) {
    const SectorModel structured = structuredModel(poly);
    point.outcomes.push_back(runObserverBaseline("s-procedure", structured, {0.0, none, ""}, run));
    point.outcomes.push_back(runControllerBaseline("s-procedure", structured, {0.0, none, ""}, run));
  } else {
    const std::string why = linearOutput ? "f has no varying Jacobian entry" : "the output is nonlinear";
    point.outcomes.push_back(notApplicable("s-procedure", "observer", why));
    point.outcomes.push_back(notApplicable("s-procedure", "controller", why));
  }
  point.seconds = seconds(start);
  return point;
}


SweepResult runSweep(const std::string& specPath, const std::string& parameter, const std::vector<double>& values,
                     const solver::SdpSolver& solver, const solver::SdpOptions& options, const Progress& progress,
                     const SweepSettings& settings) {
  if (values.empty()) throw InputError("sweep", "--values", "no values given");
  SweepResult result;
  result.specPath = specPath;
  result.parameter = parameter;
  const auto start = std::chrono::steady_clock::now();
  // Every spec is loaded first, so that bad input fails before any solve and in order.
  std::vector<Spec> specs;
  for (double v : values) specs.push_back(loadSpec(specPath, {{parameter, v}}));
  result.points.resize(values.size());
  const std::size_t jobs = std::min<std::size_t>(static_cast<std::size_t>(std::max(1, settings.jobs)), values.size());
  if (jobs == 1) {
    for (std::size_t i = 0; i < values.size(); ++i) {
      if (progress) progress(i, values.size(), values[i], seconds(start));
      result.points[i] = sweepPoint(specs[i], values[i], solver, options, settings);
    }
  } else {
    // Children, not threads: each value's solves fork children of their own, which is only
    // safe from a single-threaded process (solver/isolation.hpp). The runs come back in the
    // values' order whatever finishes first.
    const std::vector<solver::detail::IsolatedRun> runs = solver::detail::runIsolatedMany(
        values.size(), jobs,
        [&](std::size_t i, int fd) {
          const std::string bytes = encodePoint(sweepPoint(specs[i], values[i], solver, options, settings));
          solver::detail::writeAll(fd, bytes.data(), bytes.size());
        },
        [&](std::size_t i, std::size_t finished) {
          if (progress) progress(finished, values.size(), values[i], seconds(start));
        },
        options.verbose);
    for (std::size_t i = 0; i < values.size(); ++i) {
      const solver::detail::IsolatedRun& run = runs[i];
      if (!run.exited || run.exitCode != 0)
        throw std::runtime_error("sweep: the child for " + std::to_string(values[i]) + " " +
                                 solver::detail::describeEnd(run));
      result.points[i] = decodePoint(run.result);
    }
  }
  if (progress) progress(values.size(), values.size(), values.back(), seconds(start));
  return result;
}

}  // namespace obsctl::sweep
