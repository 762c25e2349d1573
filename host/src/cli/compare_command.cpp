// obsctl compare: two trajectory CSVs, per signal; exit 1 when a signal is over tolerance.
#include <iostream>

#include "cli/commands.hpp"
#include "cli/exit_codes.hpp"
#include "run/compare.hpp"
#include "spec/input_error.hpp"
#include "trajectory/trajectory.hpp"

namespace obsctl::cli {

int runCompare(const CompareOptions& options, const CommonOptions& /*common*/) {
  if (!(options.tolerance >= 0)) throw InputError("--tol", "", "must be a non-negative number");
  const trajectory::Trajectory a = trajectory::readCsv(options.pathA);
  const trajectory::Trajectory b = trajectory::readCsv(options.pathB);
  const run::Comparison c = run::compareTrajectories(a, b, options.tolerance, options.pathA, options.pathB);
  std::cout << run::formatComparison(c, options.tolerance);
  return c.over() ? exit_code::internal : exit_code::ok;
}

}  // namespace obsctl::cli
