#include "budget/step_budget.hpp"

#include <algorithm>
#include <cctype>
#include <sstream>
#include <vector>

#include "spec/input_error.hpp"
#include "util/text.hpp"

namespace obsctl::budget {
namespace {

// simavr colours what the firmware prints: ESC [ ... m sequences are dropped.
std::string withoutEscapes(const std::string& text) {
  std::string out;
  for (std::size_t i = 0; i < text.size(); ++i) {
    if (text[i] == '\x1b' && i + 1 < text.size() && text[i + 1] == '[') {
      std::size_t j = i + 2;
      while (j < text.size() && (std::isdigit(static_cast<unsigned char>(text[j])) || text[j] == ';')) ++j;
      if (j < text.size() && text[j] == 'm') {
        i = j;
        continue;
      }
    }
    out += text[i];
  }
  return out;
}

long number(const std::string& text, const std::string& path, const std::string& what) {
  std::size_t used = 0;
  long v = 0;
  try {
    v = std::stol(text, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used == 0 || (used < text.size() && text[used] != '.')) throw InputError(path, what, "not an integer: '" + text + "'");
  return v;
}

}  // namespace

long StepBudget::highestRate() const {
  const long byShare = fCpu * sharePercent / 100 / need();
  const long byTick = fCpu / peak();
  return std::min(byShare, byTick);
}

StepBudget readStepCycles(const std::string& text, const std::string& path) {
  StepBudget b;
  bool constants = false;
  std::istringstream in(withoutEscapes(text));
  std::string line;
  while (std::getline(in, line)) {
    const std::vector<std::string> w = splitWords(line);
    if (w.empty()) continue;
    if (w[0] == "scenario") {
      for (std::size_t i = 1; i + 1 < w.size(); ++i)
        if (w[i] == "max") b.worstStep = std::max(b.worstStep, number(w[i + 1], path, "scenario max"));
      ++b.scenarios;
    } else if (w[0] == "budget" && w.size() == 11) {
      b.rateHz = number(w[2], path, "budget rate_hz");
      b.fCpu = number(w[4], path, "budget f_cpu");
      b.sharePercent = number(w[6], path, "budget share_percent");
      b.latency = number(w[8], path, "budget latency_cycles");
      b.rxBurst = number(w[10], path, "budget rx_burst_cycles");
      constants = true;
    }
  }
  if (b.scenarios != 4 || b.worstStep == 0)
    throw InputError(path, "scenario", "step-cycles under simavr printed no figures for the four scenarios");
  if (!constants) throw InputError(path, "budget", "step-cycles printed no budget line");
  if (b.rateHz <= 0 || b.fCpu <= 0) throw InputError(path, "budget", "rate and clock must be positive");
  return b;
}

std::string budgetLine(const StepBudget& b) {
  std::ostringstream s;
  s << "step budget: rate " << b.rateHz << " Hz, worst step " << b.worstStep << " + tick latency " << b.latency << " = "
    << b.need() << " of " << b.budget() << " cycles (" << b.sharePercent << " % of the " << b.tick()
    << "-cycle tick), + the RX interrupts a step may take " << b.rxBurst << " = " << b.peak() << "; highest rate "
    << b.highestRate() << " Hz";
  return s.str();
}

std::string refusalLine(const StepBudget& b) {
  std::ostringstream s;
  s << "error: firmware.rate_hz = " << b.rateHz << " is more than this step can sustain (" << b.tick() << "-cycle tick at "
    << b.fCpu << " Hz): measured " << b.worstStep << " (worst bare step, step-cycles under simavr) + " << b.latency
    << " (tick latency) = " << b.need() << " of the " << b.budget() << " cycles (" << b.sharePercent
    << " %) the step may use, and + " << b.rxBurst << " (the RX interrupts a step may take) = " << b.peak()
    << " of the tick. Highest rate for this step: " << b.highestRate() << " Hz.";
  return s.str();
}

}  // namespace obsctl::budget
