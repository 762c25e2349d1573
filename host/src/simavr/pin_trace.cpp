#include "simavr/pin_trace.hpp"

#include <algorithm>
#include <utility>

namespace obsctl::sim {

PinTrace::PinTrace(std::string name, char port, int bit, bool initialLevel, std::uint64_t startCycle)
    : name_(std::move(name)), port_(port), bit_(bit), initial_(initialLevel), level_(initialLevel), start_(startCycle) {}

void PinTrace::record(std::uint64_t cycle, bool level) {
  if (level == level_) return;
  level_ = level;
  edges_.push_back({cycle, level});
}

void PinTrace::clear(std::uint64_t now) {
  edges_.clear();
  initial_ = level_;
  start_ = now;
}

bool PinTrace::levelAt(std::uint64_t cycle) const {
  // Last edge at or before `cycle`: edges are in cycle order.
  const auto it = std::upper_bound(edges_.begin(), edges_.end(), cycle,
                                   [](std::uint64_t c, const Edge& e) { return c < e.cycle; });
  return it == edges_.begin() ? initial_ : std::prev(it)->level;
}

std::vector<PwmPeriod> PinTrace::periods(std::uint64_t from, std::uint64_t to) const {
  std::vector<PwmPeriod> out;
  const Edge* rise = nullptr;
  std::uint64_t fall = 0;
  bool fell = false;
  for (const Edge& e : edges_) {
    if (e.cycle < from) continue;
    if (e.cycle >= to) break;
    if (e.level) {
      if (rise) {
        const std::uint64_t highEnd = fell ? fall : e.cycle;
        out.push_back({rise->cycle, e.cycle - rise->cycle, highEnd - rise->cycle});
      }
      rise = &e;
      fell = false;
    } else if (rise && !fell) {
      fall = e.cycle;
      fell = true;
    }
  }
  return out;
}

double PinTrace::highFraction(std::uint64_t from, std::uint64_t to) const {
  if (to <= from) return levelAt(from) ? 1.0 : 0.0;
  std::uint64_t high = 0;
  std::uint64_t t = from;
  bool lvl = levelAt(from);
  for (const Edge& e : edges_) {
    if (e.cycle <= from) continue;
    if (e.cycle >= to) break;
    if (lvl) high += e.cycle - t;
    t = e.cycle;
    lvl = e.level;
  }
  if (lvl) high += to - t;
  return static_cast<double>(high) / static_cast<double>(to - from);
}

}  // namespace obsctl::sim
