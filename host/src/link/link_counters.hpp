// The link's health as the logger reports it: the decoder's counters, minus whatever came
// before the first good frame. Opening a port onto a board that is already streaming
// lands mid-frame; that tail is not a transmission error and is reported apart.
// Overruns and drops are the firmware's own counters, from the latest sample.
#pragma once

#include <cstdint>
#include <optional>
#include <string>

#include "link/frame_decoder.hpp"

namespace obsctl::link {

struct LinkCounters {
  std::uint64_t frames = 0;
  std::uint64_t samples = 0;
  std::uint64_t corrupt = 0;        // CRC, short, truncated or overlong, after the first good frame
  std::uint64_t corruptAtAttach = 0;  // before it
  std::uint64_t seqGaps = 0;        // frames missing from the firmware's sequence
  std::uint32_t overruns = 0;       // since power-up, from the latest sample
  std::uint32_t drops = 0;
};

// "F frames (S samples), C corrupt, G seq gaps, O overruns, D drops": the counts as every
// run's summary line gives them (corruptAtAttach is the caller's to add).
std::string countsText(const LinkCounters& c);

class LinkCountersTracker {
 public:
  // Call for every good frame, after the decoder counted it.
  void onFrame(const FrameStats& stats, bool isSample);
  void onSampleCounters(std::uint32_t overruns, std::uint32_t drops);
  LinkCounters current(const FrameStats& stats) const;

 private:
  std::optional<std::uint64_t> corruptBeforeSync_;
  std::uint64_t samples_ = 0;
  std::uint32_t overruns_ = 0, drops_ = 0;
};

}  // namespace obsctl::link
