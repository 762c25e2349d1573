// The firmware build's check of the loop rate against the step's measured cost. The bare
// step's cycles come from step_cycles.elf under simavr (firmware/bench/step_cycles.c:
// 10,000 steps of each scenario, deterministic), which also prints the numbers it was
// compiled with (the rate, the clock, and the tick's share, latency and RX burst of
// firmware/obsctl_fw_config.h), so nothing is read from a header here.
#pragma once

#include <string>

namespace obsctl::budget {

struct StepBudget {
  long rateHz = 0, fCpu = 0, sharePercent = 0, latency = 0, rxBurst = 0;
  long worstStep = 0;  // the largest "max" over the scenarios
  int scenarios = 0;

  long tick() const { return fCpu / rateHz; }
  long budget() const { return tick() * sharePercent / 100; }
  long need() const { return worstStep + latency; }
  long peak() const { return need() + rxBurst; }
  // The highest rate at which both conditions still hold.
  long highestRate() const;
  // step + latency within the share of the tick, and with the RX burst within the tick.
  bool fits() const { return need() <= budget() && peak() <= tick(); }
};

// Reads step_cycles' output (terminal colour codes and other lines ignored). Throws
// InputError naming the file when a figure is missing.
StepBudget readStepCycles(const std::string& text, const std::string& path);

// The one-line verdicts the build prints.
std::string budgetLine(const StepBudget& b);
std::string refusalLine(const StepBudget& b);

}  // namespace obsctl::budget
