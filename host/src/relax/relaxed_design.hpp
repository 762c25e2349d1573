// Which relaxation a design uses, and the whole design with the D-scaled one: at most two
// solves of each step, each checked exactly in the original coordinates.
#pragma once

#include <string>

#include "pipeline/design_run.hpp"
#include "polytope/polytope.hpp"
#include "solver/sdp.hpp"
#include "spec/spec.hpp"

namespace obsctl::relax {

// Above this many step-2 vertex blocks (4^q 2^r), `relaxation = "auto"` uses the D-scaled
// LMI. The vertex enumeration never loses against the relaxation (it is exact for the
// polytope), and up to 16 blocks (two robots in a chain) it costs about half a CPU second;
// at 64 blocks it costs a minute (bench/relax_bench, docs/benchmarks.md, "Relaxations").
inline constexpr double kAutoVertexLimit = 16.0;

struct Choice {
  std::string relaxation;  // "vertices" or "d-scaling"
  std::string reason;      // one line, for the output
};
Choice chooseRelaxation(const Spec& spec, const Polytope& poly);

// Step 1, step 2, the exact checks; one more solve of a step whose certificate falls short,
// with the margin it needs imposed in the original coordinates, and the cost still
// minimised (so the reported bound is the solve's own V(0)).
pipeline::DesignRun designRelaxed(const Spec& spec, const Polytope& poly, const solver::SdpSolver& solver,
                                  const solver::SdpOptions& options);

}  // namespace obsctl::relax
