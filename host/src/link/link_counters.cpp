#include "link/link_counters.hpp"

#include <cstdio>

namespace obsctl::link {

std::string countsText(const LinkCounters& c) {
  char buf[256];
  std::snprintf(buf, sizeof buf, "%llu frames (%llu samples), %llu corrupt, %llu seq gaps, %lu overruns, %lu drops",
                static_cast<unsigned long long>(c.frames), static_cast<unsigned long long>(c.samples),
                static_cast<unsigned long long>(c.corrupt), static_cast<unsigned long long>(c.seqGaps),
                static_cast<unsigned long>(c.overruns), static_cast<unsigned long>(c.drops));
  return buf;
}

void LinkCountersTracker::onFrame(const FrameStats& stats, bool isSample) {
  if (!corruptBeforeSync_) corruptBeforeSync_ = stats.corrupt();
  if (isSample) ++samples_;
}

void LinkCountersTracker::onSampleCounters(std::uint32_t overruns, std::uint32_t drops) {
  overruns_ = overruns;
  drops_ = drops;
}

LinkCounters LinkCountersTracker::current(const FrameStats& stats) const {
  LinkCounters c;
  c.frames = stats.frames;
  c.samples = samples_;
  // Before any good frame everything seen so far may still be the attach tail.
  c.corruptAtAttach = corruptBeforeSync_.value_or(stats.corrupt());
  c.corrupt = stats.corrupt() - c.corruptAtAttach;
  c.seqGaps = stats.seqGaps;
  c.overruns = overruns_;
  c.drops = drops_;
  return c;
}

}  // namespace obsctl::link
