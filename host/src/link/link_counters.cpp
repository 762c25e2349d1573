#include "link/link_counters.hpp"

namespace obsctl::link {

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
