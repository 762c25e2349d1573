// One run's inputs, drawn from the campaign's distributions by a generator seeded from
// (campaign seed, run index) alone: run i is the same whichever process draws it, alone or
// among others, so a run replays by its index and a split campaign equals an unsplit one.
#pragma once

#include <Eigen/Dense>
#include <cstdint>
#include <string>
#include <vector>

#include "campaign/campaign_file.hpp"
#include "spec/spec.hpp"

namespace obsctl::campaign {

// splitmix64 (Steele, Lea and Flood 2014): small, fast, and the same on every platform, as
// the standard library's distributions are not.
class Random {
 public:
  explicit Random(std::uint64_t seed) : state_(seed) {}
  std::uint64_t next();
  double uniform();  // in [0, 1), 53 bits
  double normal();   // Box-Muller
  double draw(const Distribution& d);

 private:
  std::uint64_t state_;
};

// The seed of run index: the campaign seed and the index mixed, so neighbouring runs and
// neighbouring campaign seeds get unrelated streams.
std::uint64_t runSeed(std::uint64_t campaignSeed, long index);

struct RunInputs {
  long index = 0;
  std::uint64_t seed = 0;
  Eigen::VectorXd x0, xhat0;
  std::vector<double> mismatch;  // relative, one per campaign mismatch
  std::string scenario;
  double amplitude = 0.0;        // the noise amplitude applied (the scenario's times the factor)
};

RunInputs drawRun(const Campaign& campaign, const Spec& spec, long index);

}  // namespace obsctl::campaign
