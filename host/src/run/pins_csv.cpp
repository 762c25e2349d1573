#include "run/pins_csv.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "util/atomic_file.hpp"

namespace obsctl::run {

namespace {

void appendDouble(std::string& out, double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  out += buf;
}

}  // namespace

double signalFromDuty(const PwmChannel& channel, double duty) {
  const double reg = duty <= 0.0 ? 0.0 : std::clamp(std::round(duty * 256.0) - 1.0, 0.0, 255.0);
  return channel.min + (channel.max - channel.min) * reg / 255.0;
}

void writePinsCsv(const std::string& path, const std::vector<PinSeries>& pins) {
  std::string text = "t";
  std::size_t rows = pins.empty() ? 0 : pins.front().points.size();
  for (const PinSeries& p : pins) {
    text += "," + p.label + "_duty";
    if (p.channel) text += "," + p.label + "_value";
    text += "," + p.label + "_v";
    // All filters share the output times; a pin traced for less long would be a bug.
    if (p.points.size() != rows) throw std::runtime_error(path + ": pins have different numbers of points");
  }
  text += '\n';
  for (std::size_t r = 0; r < rows; ++r) {
    appendDouble(text, pins.front().points[r].t);
    for (const PinSeries& p : pins) {
      const RcPoint& pt = p.points[r];
      text += ',';
      appendDouble(text, pt.duty);
      if (p.channel) {
        text += ',';
        appendDouble(text, signalFromDuty(*p.channel, pt.duty));
      }
      text += ',';
      appendDouble(text, pt.volts);
    }
    text += '\n';
  }
  writeFileAtomically(path, text);
}

}  // namespace obsctl::run
