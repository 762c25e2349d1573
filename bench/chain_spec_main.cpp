// Prints the spec of a chain of N robots (bench/chain_spec.hpp), so the chain figures of
// docs/benchmarks.md can be rerun through `obsctl synth` too.
#include <cstdlib>
#include <iostream>

#include "chain_spec.hpp"

int main(int argc, char** argv) {
  const int robots = argc > 1 ? std::atoi(argv[1]) : 0;
  const int nonlinear = argc > 2 ? std::atoi(argv[2]) : robots;
  if (robots < 1 || robots > 32 || nonlinear < 0 || nonlinear > robots) {
    std::cerr << "usage: chain_spec N [Q]   (1 <= N <= 32 robots, the first 0 <= Q <= N of them nonlinear)\n";
    return 2;
  }
  std::cout << obsctl::bench::chainSpec(robots, 0.5, nonlinear);
  return 0;
}
