// The firmware build's step-cost rule on what step_cycles.elf prints under simavr.
#include <gtest/gtest.h>

#include "budget/step_budget.hpp"
#include "spec/input_error.hpp"

namespace obsctl::budget {
namespace {

// As simavr echoes it: colour codes around each line, other lines between.
std::string run(long rate, long worst) {
  return "Loaded 4242 bytes of flash\n\x1b[32mbudget rate_hz " + std::to_string(rate) +
         " f_cpu 16000000 share_percent 80 latency_cycles 340 rx_burst_cycles 640\x1b[0m\n"
         "\x1b[32mscenario 0 min 1914 max 1914 mean 1914\x1b[0m\n"
         "scenario 1 min 2092 max 2092 mean 2092\n"
         "scenario 2 min 2093 max " + std::to_string(worst) + " mean 2118\n"
         "scenario 3 min 2178 max 2207 mean 2206\nsin_table 120\n";
}

TEST(StepBudget, TheShippedFiguresFitAt1kHz) {
  const StepBudget b = readStepCycles(run(1000, 2119), "run.txt");
  EXPECT_EQ(b.worstStep, 2207);
  EXPECT_EQ(b.tick(), 16000);
  EXPECT_EQ(b.budget(), 12800);
  EXPECT_TRUE(b.fits());
  EXPECT_EQ(b.highestRate(), 5020);  // 12,800,000 / 2547 and 16,000,000 / 3187, the smaller
  EXPECT_EQ(budgetLine(b),
            "step budget: rate 1000 Hz, worst step 2207 + tick latency 340 = 2547 of 12800 cycles (80 % of the 16000-cycle "
            "tick), + the RX interrupts a step may take 640 = 3187; highest rate 5020 Hz");
}

TEST(StepBudget, ARateTheStepCannotHoldIsRefusedWithTheFigures) {
  const StepBudget b = readStepCycles(run(5000, 12000), "run.txt");
  EXPECT_FALSE(b.fits());
  EXPECT_EQ(refusalLine(b).rfind("error: firmware.rate_hz = 5000 is more than this step can sustain (3200-cycle tick at "
                                 "16000000 Hz): measured 12000 (worst bare step",
                                 0),
            0u);
  EXPECT_NE(refusalLine(b).find(" of the 2560 cycles (80 %) the step may use"), std::string::npos);
  // Within the share but not with the RX burst on top: refused too.
  StepBudget edge = b;
  edge.worstStep = 2560 - 340;
  edge.rxBurst = 1000;
  EXPECT_FALSE(edge.fits());
  edge.rxBurst = 640;
  EXPECT_TRUE(edge.fits());
}

TEST(StepBudget, MissingFiguresAreBadInput) {
  EXPECT_THROW(readStepCycles("scenario 0 min 1 max 2 mean 1\n", "run.txt"), InputError);
  EXPECT_THROW(readStepCycles("budget rate_hz 1000 f_cpu 16000000 share_percent 80 latency_cycles 340 rx_burst_cycles 640\n",
                              "run.txt"),
               InputError);
  std::string bad = run(1000, 2119);
  bad.replace(bad.find("max 1914"), 8, "max many");
  EXPECT_THROW(readStepCycles(bad, "run.txt"), InputError);
}

}  // namespace
}  // namespace obsctl::budget
