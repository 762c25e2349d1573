// Prints the spec of a chain of N robots (bench/chain_spec.hpp), so the chain figures of
// docs/benchmarks.md can be rerun through `obsctl synth` too.
#include <cstdlib>
#include <iostream>

#include "chain_spec.hpp"

int main(int argc, char** argv) {
  const int robots = argc > 1 ? std::atoi(argv[1]) : 0;
  if (robots < 1 || robots > 8) {
    std::cerr << "usage: chain_spec N   (1 <= N <= 8)\n";
    return 2;
  }
  std::cout << obsctl::bench::chainSpec(robots);
  return 0;
}
