#include "run/vcd_writer.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>

namespace obsctl::run {

namespace {

// VCD identifiers: printable ASCII 33..126, one character for the first 94 signals.
std::string identifier(std::size_t index) {
  std::string id;
  do {
    id += static_cast<char>(33 + index % 94);
    index /= 94;
  } while (index > 0);
  return id;
}

}  // namespace

VcdWriter::VcdWriter(const std::vector<std::string>& names, const std::vector<bool>& initialLevels, double clockHz)
    : count_(names.size()), psPerCycle_(1e12 / clockHz), level_(initialLevels) {
  if (initialLevels.size() != names.size()) throw std::invalid_argument("VCD: one initial level per signal");
  header_ = "$version obsctl simavr $end\n$timescale 1ps $end\n$scope module firmware $end\n";
  for (std::size_t i = 0; i < count_; ++i)
    header_ += "$var wire 1 " + identifier(i) + " " + names[i] + " $end\n";
  header_ += "$upscope $end\n$enddefinitions $end\n#0\n$dumpvars\n";
  for (std::size_t i = 0; i < count_; ++i) header_ += std::string(level_[i] ? "1" : "0") + identifier(i) + "\n";
  header_ += "$end\n";
}

std::uint64_t VcdWriter::picoseconds(std::uint64_t cycle) const {
  return static_cast<std::uint64_t>(std::llround(static_cast<double>(cycle) * psPerCycle_));
}

void VcdWriter::change(std::uint64_t cycle, std::size_t signal, bool level) {
  if (level_[signal] == level) return;
  level_[signal] = level;
  const std::uint64_t t = picoseconds(cycle);
  if (t != lastTime_) {
    body_ += '#' + std::to_string(t) + '\n';
    lastTime_ = t;
  }
  body_ += (level ? '1' : '0') + identifier(signal) + '\n';
}

void VcdWriter::add(const std::vector<const std::vector<sim::Edge>*>& edgesPerSignal) {
  if (edgesPerSignal.size() != count_) throw std::invalid_argument("VCD: one edge list per signal");
  // A k-way merge by cycle; k is the handful of PWM pins, so a linear scan is enough.
  std::vector<std::size_t> next(count_, 0);
  for (;;) {
    std::size_t best = count_;
    std::uint64_t bestCycle = std::numeric_limits<std::uint64_t>::max();
    for (std::size_t i = 0; i < count_; ++i)
      if (next[i] < edgesPerSignal[i]->size() && (*edgesPerSignal[i])[next[i]].cycle < bestCycle) {
        best = i;
        bestCycle = (*edgesPerSignal[i])[next[i]].cycle;
      }
    if (best == count_) break;
    change(bestCycle, best, (*edgesPerSignal[best])[next[best]].level);
    ++next[best];
  }
}

std::string VcdWriter::finish(std::uint64_t endCycle) const {
  std::string out = header_ + body_;
  const std::uint64_t end = picoseconds(endCycle);
  if (end > lastTime_) out += '#' + std::to_string(end) + '\n';
  return out;
}

}  // namespace obsctl::run
