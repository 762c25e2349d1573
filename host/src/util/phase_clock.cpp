#include "util/phase_clock.hpp"

#include <sys/resource.h>

namespace obsctl::util {

double cpuSecondsWithChildren() {
  double total = 0.0;
  for (const int who : {RUSAGE_SELF, RUSAGE_CHILDREN}) {
    rusage u{};
    ::getrusage(who, &u);
    total += static_cast<double>(u.ru_utime.tv_sec + u.ru_stime.tv_sec) +
             1e-6 * static_cast<double>(u.ru_utime.tv_usec + u.ru_stime.tv_usec);
  }
  return total;
}

PhaseClock::PhaseClock() : wall_(std::chrono::steady_clock::now()), cpu_(cpuSecondsWithChildren()) {}

void PhaseClock::lap(const std::string& name, int solvesSoFar) {
  const auto now = std::chrono::steady_clock::now();
  const double cpu = cpuSecondsWithChildren();
  phases_.push_back({name, std::chrono::duration<double>(now - wall_).count(), cpu - cpu_, solvesSoFar - solves_});
  wall_ = now;
  cpu_ = cpu;
  solves_ = solvesSoFar;
}

}  // namespace obsctl::util
