// What the design's certificate covers, as gains.json states it (docs/sampled-data.md):
// the proven region {V(x0, x0 - xhat0) <= c} of the Euler loop at rate_hz for a spec with a
// box (every start for one without: its bounds hold everywhere), and the largest noise
// amplitude certified for the Euler loop, noise on y and noise on y and f. The merge sets
// each run beside them. They are facts about the design model: a run whose plant is
// mismatched is outside what they claim whatever its start and amplitude.
#pragma once

#include <Eigen/Dense>
#include <optional>
#include <string>

#include "spec/spec.hpp"

namespace obsctl::campaign {

struct Certificate {
  bool certified = false;  // the Euler loop at rate_hz is proven (gains.json "sampled")
  // The region: nullopt when gains.json does not say (no "proven_region" for a box spec).
  bool global = false;     // no box: every start
  std::optional<Eigen::MatrixXd> P;  // V(z) = z^T P z, z = (x, x - xhat)
  double c = 0.0;
  // Largest amplitude proven for the Euler loop, noise on y, and on y and f; nullopt when
  // gains.json has no "noise" section.
  std::optional<double> amplitudeY, amplitudeYF;
  std::string note;  // what gains.json lacks, for the summary; empty when it has it all

  bool regionKnown() const { return global || P.has_value(); }
  // nullopt when the region is not known.
  std::optional<bool> startInside(const Eigen::VectorXd& x0, const Eigen::VectorXd& xhat0) const;
  std::optional<bool> amplitudeCertified(double amplitude, bool onF) const;
};

// Throws InputError naming the file for a gains.json that does not parse or whose sections
// are malformed.
Certificate readCertificate(const std::string& gainsPath, const Spec& spec);

}  // namespace obsctl::campaign
