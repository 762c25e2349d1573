#include "cli/run_length.hpp"

#include <cmath>
#include <sstream>
#include <string>

#include "spec/input_error.hpp"
#include "spec/limits.hpp"

namespace obsctl::cli {

void checkSeconds(double seconds) {
  if (!(seconds > 0 && seconds <= limits::kMaxSimulatedSeconds)) {
    std::ostringstream why;
    why << "must be a number of seconds in (0, " << limits::kMaxSimulatedSeconds << "]";
    throw InputError("command line", "--seconds", why.str());
  }
}

std::uint32_t stepsFor(double seconds, double rateHz) {
  checkSeconds(seconds);
  const double steps = std::round(seconds * rateHz);
  if (!(steps >= 1.0 && steps <= 4294967295.0))
    throw InputError("command line", "--seconds", "gives " + std::to_string(steps) + " steps at the spec's rate; needs 1 .. 2^32-1");
  return static_cast<std::uint32_t>(steps);
}

}  // namespace obsctl::cli
