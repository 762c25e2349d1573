#include "spec/run_length.hpp"

#include <cmath>
#include <sstream>
#include <string>

#include "spec/input_error.hpp"
#include "spec/limits.hpp"

namespace obsctl {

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
  if (!(steps >= 1.0 && steps <= limits::kMaxSteps)) {
    std::ostringstream why;
    why << "gives " << steps << " steps at the spec's rate " << rateHz << " Hz; needs 1 .. " << limits::kMaxSteps;
    throw InputError("command line", "--seconds", why.str());
  }
  return static_cast<std::uint32_t>(steps);
}

}  // namespace obsctl
