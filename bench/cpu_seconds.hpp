// CPU seconds of this process plus its waited-for children (the solver runs in a child), for
// the benchmarks that report CPU beside wall time.
#pragma once

#include <sys/resource.h>

namespace obsctl::bench {

inline double cpuSeconds() {
  double total = 0.0;
  for (const int who : {RUSAGE_SELF, RUSAGE_CHILDREN}) {
    rusage u{};
    ::getrusage(who, &u);
    total += static_cast<double>(u.ru_utime.tv_sec + u.ru_stime.tv_sec) +
             1e-6 * static_cast<double>(u.ru_utime.tv_usec + u.ru_stime.tv_usec);
  }
  return total;
}

}  // namespace obsctl::bench
