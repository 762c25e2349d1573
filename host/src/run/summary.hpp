// The figures a run reports and the verdict derived from them.
#pragma once

#include <cstdint>
#include <string>

#include "link/frame_decoder.hpp"
#include "trajectory/trajectory.hpp"

namespace obsctl::run {

struct RunSummary {
  double simulatedSeconds = 0.0;
  double wallSeconds = 0.0;
  double simulatedMHz = 0.0;
  std::uint64_t frames = 0;   // good frames of any type
  std::uint64_t samples = 0;  // of which SAMPLE
  std::uint64_t corrupt = 0;  // bad CRC, short, truncated or overlong
  std::uint64_t seqGaps = 0;  // frames missing from the firmware's sequence
  std::uint32_t overruns = 0; // from the last sample's extended counter
  std::uint32_t dropped = 0;
  std::uint32_t cyclesMin = 0, cyclesMedian = 0, cyclesMax = 0;  // per step, over the samples
  bool crashed = false;
  std::string stopReason;  // simavr's, when it stopped early
};

RunSummary summarize(const link::FrameStats& stats, const trajectory::Trajectory& samples);

// One line: "simavr: 1000 frames (999 samples), 0 corrupt, 0 seq gaps, 0 overruns, 0 drops,
// cycles/step 10512/10890/11230, 10.00 s simulated in 1.45 s wall (110.3 MHz)".
std::string formatSummary(const RunSummary& s);

}  // namespace obsctl::run
