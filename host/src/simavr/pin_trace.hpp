// Edges recorded on one digital pin, and the PWM duty they imply. simavr's timer PWM IRQ
// reports OCR writes, not the waveform, so duty is measured from the pin itself.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace obsctl::sim {

struct Edge {
  std::uint64_t cycle = 0;
  bool level = false;  // level after the edge
};

// One PWM period, rising edge to the next rising edge.
struct PwmPeriod {
  std::uint64_t start = 0;   // cycle of the rising edge
  std::uint64_t length = 0;  // cycles to the next rising edge
  std::uint64_t high = 0;    // cycles high within it
  double duty() const { return length ? static_cast<double>(high) / static_cast<double>(length) : 0.0; }
};

class PinTrace {
 public:
  PinTrace(std::string name, char port, int bit, bool initialLevel, std::uint64_t startCycle);

  const std::string& name() const { return name_; }
  char port() const { return port_; }
  int bit() const { return bit_; }
  bool level() const { return level_; }
  std::uint64_t startCycle() const { return start_; }
  const std::vector<Edge>& edges() const { return edges_; }

  // Ignores repeats of the current level: simavr raises a pin IRQ on every PORT write.
  void record(std::uint64_t cycle, bool level);
  // Drops the history but keeps the current level, so long runs need not keep every edge.
  void clear(std::uint64_t now);

  // Complete periods (both rising edges inside [from, to)).
  std::vector<PwmPeriod> periods(std::uint64_t from = 0, std::uint64_t to = UINT64_MAX) const;
  // Fraction of [from, to) spent high; also right for a pin stuck at 0 or 1, which has no
  // periods. `to` beyond the last recorded cycle extends the current level.
  double highFraction(std::uint64_t from, std::uint64_t to) const;
  bool levelAt(std::uint64_t cycle) const;

 private:
  std::string name_;
  char port_;
  int bit_;
  bool initial_;  // level at start_
  bool level_;
  std::uint64_t start_;
  std::vector<Edge> edges_;
};

}  // namespace obsctl::sim
