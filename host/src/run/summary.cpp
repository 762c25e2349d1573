#include "run/summary.hpp"

#include <algorithm>
#include <cstdio>
#include <vector>

#include "link/link_counters.hpp"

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
  link::LinkCounters counts;
  counts.frames = s.frames;
  counts.samples = s.samples;
  counts.corrupt = s.corrupt;
  counts.seqGaps = s.seqGaps;
  counts.overruns = s.overruns;
  counts.drops = s.dropped;
  char buf[384];
  std::snprintf(buf, sizeof buf,
                ", cycles/step min %lu median %lu max %lu, %.3f s simulated in %.3f s wall (%.1f simulated MHz)%s%s",
                static_cast<unsigned long>(s.cyclesMin), static_cast<unsigned long>(s.cyclesMedian),
                static_cast<unsigned long>(s.cyclesMax), s.simulatedSeconds, s.wallSeconds, s.simulatedMHz,
                s.stopReason.empty() ? "" : ", stopped: ", s.stopReason.c_str());
  return "simavr: " + link::countsText(counts) + buf;
}

}  // namespace obsctl::run
