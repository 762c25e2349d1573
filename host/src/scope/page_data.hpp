// What the page is told about a run, as JSON: the row layout, the PWM channels (to model
// the RC filter outputs from the rows), the link counters, and batches of rows. The live
// stream (Server-Sent Events) and the offline HTML carry the same documents, so the page
// has one reader for both. Numbers are written with 17 significant digits: a value read
// back in the page is the double the trajectory CSV holds.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "link/link_counters.hpp"
#include "spec/pwm_channel.hpp"
#include "scope/scope_feed.hpp"

namespace obsctl::scope {

struct PwmModel {
  std::vector<PwmChannel> channels;  // empty: no firmware.json given, no PWM view
  RcParams rc;
};

// live: streamed (else offline); commands: the page's command buttons reach the firmware.
std::string layoutJson(const Layout& layout, const PwmModel& pwm, bool live, std::size_t historyRows,
                       bool commands = false);
// {"rows":[[...],...],"skipped":K}
std::string rowsJson(const double* values, std::size_t rows, std::size_t width, std::uint64_t skipped);
std::string countersJson(const link::LinkCounters& c, double seconds, std::uint64_t displaySkipped);
// One Server-Sent Event; `data` must not contain a newline (JSON here does not).
std::string sseEvent(const std::string& event, const std::string& data, const std::string& id = "");

}  // namespace obsctl::scope
