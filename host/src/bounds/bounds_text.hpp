// The loop's bounds as text (synth's and verify's stdout) and as gains.json's member: the fixed-point ultimate bound per
// scenario, the noise verdicts (bounds/loop_analysis.hpp).
#pragma once

#include <Eigen/Dense>
#include <ostream>
#include <string>
#include <vector>

#include "bounds/loop_analysis.hpp"
#include "bounds/region.hpp"

namespace obsctl::bounds {

// peaks: codegen::loopPeaks (n state peaks first), for each bound's ratio to its state's peak.
void printFixedPointBounds(std::ostream& out, const Spec& spec, const std::vector<ScenarioBound>& b,
                           const Eigen::VectorXd& peaks);
void printNoiseReport(std::ostream& out, const Spec& spec, const NoiseReport& r);

void printRegion(std::ostream& out, const ProvenRegion& r);

// A JSON object with members "fixed_point_bound", "noise" and "proven_region" (each may be
// absent).
std::string loopBoundsJson(const Spec& spec, const std::vector<ScenarioBound>& b, const Eigen::VectorXd& peaks,
                           const NoiseReport* noise, const ProvenRegion* region = nullptr);

}  // namespace obsctl::bounds
