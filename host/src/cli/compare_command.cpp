// obsctl compare: two trajectory CSVs, per signal; exit 1 when a signal is over tolerance.
#include <cmath>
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
  if (!std::isfinite(options.tolerance)) throw InputError("command line", "--tol", "must be finite");
  const run::Comparison c = run::compareTrajectories(a, b, options.tolerance, options.pathA, options.pathB);
  // A verdict on the steps both files hold says nothing about the rest: two files that do
  // not hold the same steps are refused, not passed on what they share.
  if (c.onlyA > 0 || c.onlyB > 0)
    throw InputError(options.pathB, "rows",
                     std::to_string(b.samples.size()) + " rows against " + std::to_string(a.samples.size()) + " in " +
                         options.pathA + ": " + std::to_string(c.onlyA) + " step(s) only in " + options.pathA + ", " +
                         std::to_string(c.onlyB) + " only in " + options.pathB + "; compare needs the same steps in both");
  std::cout << run::formatComparison(c, options.tolerance);
  return c.over() ? exit_code::internal : exit_code::ok;
}

}  // namespace obsctl::cli
