// A campaign file (TOML, docs/campaigns.md): the design it runs, how many runs, and the
// distributions each run's start, plant and noise are drawn from.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace obsctl::campaign {

// uniform: a value in [a, b]; normal: mean a, standard deviation b.
struct Distribution {
  enum class Kind { Uniform, Normal };
  Kind kind = Kind::Uniform;
  double a = 0.0, b = 0.0;
  // Where its bins lie: [a, b], or mean +- 3 sd.
  double lo() const { return kind == Kind::Uniform ? a : a - 3.0 * b; }
  double hi() const { return kind == Kind::Uniform ? b : a + 3.0 * b; }
};

// The design's initial state, or one per state drawn from a box or a Gaussian.
struct StartDistribution {
  bool drawn = false;
  std::vector<Distribution> perState;
};

// One mismatch: the plant's value is (1 + d) times the design's, d drawn from relative,
// for a [parameters] entry or for entries of A scaled together.
struct Mismatch {
  std::string name;
  std::string parameter;                  // empty: entries of A
  std::vector<std::pair<int, int>> entries;  // of A, 0-based
  Distribution relative;
  int bins = 6;
  // 0: d as drawn; K >= 2: d moved to the nearest of K values evenly spaced over the
  // distribution's [lo, hi], so a campaign has K plants of this mismatch (the simavr
  // backend builds one firmware per plant).
  int levels = 0;
};

struct Campaign {
  std::string path;    // as given
  std::string sha256;  // of the file's, the spec's and the gains' bytes: every record carries it
  std::string specPath, gainsPath;  // resolved against the campaign file's folder
  std::uint64_t seed = 0;
  long runs = 0;
  double seconds = 10.0;
  std::string backend = "double";  // double | float | fixed | simavr
  // simavr: the firmware streams every decimation-th step (the UART does not carry every
  // step at the robot's 1 kHz); the record's sums are over those.
  int decimation = 2;
  StartDistribution x0, xhat0;
  std::vector<Mismatch> mismatch;
  std::vector<std::string> scenarios;    // drawn with equal probability
  std::optional<Distribution> amplitude;  // factor on the scenario's amplitude
  double band = 0.02;                     // converged: |x| stays within band |x(0)|
  int startBins = 5;                      // bins of max_i |x0_i| in the summary
};

// Reads and checks a campaign file against the spec it names (dimensions, parameter names,
// A's entries). gains, when not empty, replaces the file's gains (a command line's).
// Throws InputError naming the file, the field and the reason.
Campaign loadCampaign(const std::string& path, const std::string& gains = {});

}  // namespace obsctl::campaign
