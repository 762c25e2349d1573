// Synthesis wall time against the number of varying entries q and the state dimension n,
// for each relaxation: the whole of `obsctl synth` up to the certificate (both steps, any
// retry, the exact checks), on chains of robots (bench/chain_spec.hpp).
//
//   relax_bench [--csv FILE] [--vertex-limit BLOCKS] CASE...
//   CASE = N (a chain of N robots, q = N) or N:Q (N robots, the first Q nonlinear)
//
// The vertex method runs only where it has at most BLOCKS step-2 blocks (default 64, the
// chain of 3, which takes over a minute of CPU). Prints the BLAS library, the load
// average and the core count first: on a shared machine the wall time is the machine's, and
// the CPU time (this process and its solver children) is the figure to compare.
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include "chain_spec.hpp"
#include "util/phase_clock.hpp"
#include "pipeline/design_run.hpp"
#include "polytope/polytope.hpp"
#include "relax/lft.hpp"
#include "solver/linear_algebra_libraries.hpp"
#include "util/atomic_file.hpp"

namespace {

using namespace obsctl;
using obsctl::util::cpuSecondsWithChildren;

std::string loadAverage() {
  std::ifstream f("/proc/loadavg");
  std::string a, b, c;
  f >> a >> b >> c;
  return a + " " + b + " " + c;
}

struct Case {
  int robots = 1;
  int nonlinear = 1;
};

Case parseCase(const std::string& text) {
  Case c;
  const auto colon = text.find(':');
  c.robots = std::atoi(text.substr(0, colon).c_str());
  c.nonlinear = colon == std::string::npos ? c.robots : std::atoi(text.substr(colon + 1).c_str());
  if (c.robots < 1 || c.nonlinear < 0 || c.nonlinear > c.robots) {
    std::cerr << "relax_bench: bad case " << text << " (N or N:Q, 0 <= Q <= N)\n";
    std::exit(2);
  }
  return c;
}

}  // namespace

int main(int argc, char** argv) {
  std::string csvPath;
  double vertexLimit = 64.0;
  std::vector<Case> cases;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--csv" && i + 1 < argc) {
      csvPath = argv[++i];
    } else if (a == "--vertex-limit" && i + 1 < argc) {
      vertexLimit = std::atof(argv[++i]);
    } else {
      cases.push_back(parseCase(a));
    }
  }
  if (cases.empty()) {
    std::cerr << "usage: relax_bench [--csv FILE] [--vertex-limit BLOCKS] N[:Q]...\n";
    return 2;
  }
  std::ostringstream csv;
  const solver::LinearAlgebraLibraries la = solver::linkedLinearAlgebra();
  csv << "# blas " << la.blas << ", lapack " << la.lapack << "; load average at start " << loadAverage() << "; cores "
      << ::sysconf(_SC_NPROCESSORS_ONLN) << "\n";
  csv << "robots,n,q,relaxation,blocks,certified,solves,wall_s,cpu_s,solve_s,cost_bound,relative_margin\n";
  std::cout << csv.str();
  const auto solver = solver::makeCsdpSolver();
  for (const Case& c : cases) {
    for (const std::string relaxation : {"vertices", "d-scaling"}) {
      // A chain has 4^q step-2 blocks; past the limit the vertex method's polytope is not
      // even built (it refuses more than 10 varying entries).
      if (relaxation == std::string("vertices") && std::pow(4.0, c.nonlinear) > vertexLimit) continue;
      Spec spec = parseSpec(bench::chainSpec(c.robots, 0.5, c.nonlinear), "chain.toml");
      spec.design.relaxation = relaxation;
      const Polytope poly = buildPolytope(spec);
      const double blocks = relax::augmentedVertexCount(poly);
      if (relaxation == std::string("vertices") && blocks > vertexLimit) continue;
      const double cpu0 = cpuSecondsWithChildren();
      const auto t0 = std::chrono::steady_clock::now();
      const pipeline::DesignRun run = pipeline::designAndCertify(spec, poly, *solver, {});
      const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      const double cpu = cpuSecondsWithChildren() - cpu0;
      std::ostringstream row;
      row << c.robots << ',' << spec.n() << ',' << poly.fCoords.size() << ',' << run.relaxation << ',' << blocks << ','
          << (run.certified() && run.controller.certified ? "yes" : "no") << ',' << run.solves << ',' << wall << ',' << cpu
          << ',' << run.design.step1.solve.seconds + run.design.step2.solve.seconds << ',' << run.design.costBound << ','
          << run.augmented.minRelativeMargin << "\n";
      std::cout << row.str() << std::flush;
      csv << row.str();
    }
  }
  if (!csvPath.empty()) writeFileAtomically(csvPath, csv.str());
  return 0;
}
