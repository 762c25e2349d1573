#include "scope/page_data.hpp"

#include <cmath>
#include <cstdio>

#include <nlohmann/json.hpp>

namespace obsctl::scope {

namespace {

void appendNumber(std::string& out, double v) {
  if (!std::isfinite(v)) {  // JSON has no NaN or infinity; the page shows a gap
    out += "null";
    return;
  }
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  out += buf;
}

}  // namespace

std::string layoutJson(const Layout& layout, const PwmModel& pwm, bool live, std::size_t historyRows, bool commands) {
  nlohmann::json j;
  j["columns"] = layout.columns;
  j["n"] = layout.n;
  j["m"] = layout.m;
  j["p"] = layout.p;
  j["rateHz"] = layout.rateHz;
  j["live"] = live;
  j["commands"] = commands;
  j["historyRows"] = historyRows;
  nlohmann::json channels = nlohmann::json::array();
  for (const PwmChannel& c : pwm.channels)
    channels.push_back({{"pin", c.pin}, {"signal", c.signal}, {"atDuty0", c.min}, {"atDuty255", c.max}});
  j["pwm"] = channels;
  j["rc"] = {{"tau", pwm.rc.tau()}, {"vHigh", pwm.rc.vHigh}, {"v0", pwm.rc.v0}};
  return j.dump();
}

std::string rowsJson(const double* values, std::size_t rows, std::size_t width, std::uint64_t skipped) {
  std::string out = "{\"skipped\":" + std::to_string(skipped) + ",\"rows\":[";
  out.reserve(out.size() + rows * width * 20);
  for (std::size_t r = 0; r < rows; ++r) {
    if (r) out += ',';
    out += '[';
    for (std::size_t c = 0; c < width; ++c) {
      if (c) out += ',';
      appendNumber(out, values[r * width + c]);
    }
    out += ']';
  }
  out += "]}";
  return out;
}

std::string countersJson(const log::LinkCounters& c, double seconds, std::uint64_t displaySkipped) {
  nlohmann::json j{{"seconds", seconds},           {"frames", c.frames},   {"samples", c.samples},
                   {"crcErrors", c.corrupt},       {"corruptAtAttach", c.corruptAtAttach},
                   {"seqGaps", c.seqGaps},         {"overruns", c.overruns}, {"drops", c.drops},
                   {"displaySkipped", displaySkipped}};
  return j.dump();
}

std::string sseEvent(const std::string& event, const std::string& data, const std::string& id) {
  std::string out;
  if (!id.empty()) out += "id: " + id + "\n";
  out += "event: " + event + "\ndata: " + data + "\n\n";
  return out;
}

}  // namespace obsctl::scope
