#include "run/summary.hpp"

#include <algorithm>
#include <cstdio>
#include <vector>

namespace obsctl::run {

RunSummary summarize(const link::FrameStats& stats, const trajectory::Trajectory& samples) {
  RunSummary s;
  s.frames = stats.frames;
  s.corrupt = stats.corrupt();
  s.seqGaps = stats.seqGaps;
  s.samples = samples.samples.size();
  if (!samples.samples.empty()) {
    s.overruns = samples.samples.back().overruns;
    s.dropped = samples.samples.back().dropped;
    std::vector<std::uint32_t> cycles;
    cycles.reserve(samples.samples.size());
    for (const auto& row : samples.samples) cycles.push_back(row.cycles);
    std::sort(cycles.begin(), cycles.end());
    s.cyclesMin = cycles.front();
    s.cyclesMedian = cycles[cycles.size() / 2];
    s.cyclesMax = cycles.back();
  }
  return s;
}

std::string formatSummary(const RunSummary& s) {
  char buf[512];
  std::snprintf(buf, sizeof buf,
                "simavr: %llu frames (%llu samples), %llu corrupt, %llu seq gaps, %lu overruns, %lu drops, "
                "cycles/step min %lu median %lu max %lu, %.3f s simulated in %.3f s wall (%.1f simulated MHz)%s%s",
                static_cast<unsigned long long>(s.frames), static_cast<unsigned long long>(s.samples),
                static_cast<unsigned long long>(s.corrupt), static_cast<unsigned long long>(s.seqGaps),
                static_cast<unsigned long>(s.overruns), static_cast<unsigned long>(s.dropped),
                static_cast<unsigned long>(s.cyclesMin), static_cast<unsigned long>(s.cyclesMedian),
                static_cast<unsigned long>(s.cyclesMax), s.simulatedSeconds, s.wallSeconds, s.simulatedMHz,
                s.stopReason.empty() ? "" : ", stopped: ", s.stopReason.c_str());
  return buf;
}

}  // namespace obsctl::run
