// `obsctl step-budget RUN`: the firmware build's rule on the step's cost, on the output of
// step_cycles.elf under simavr (budget/step_budget.hpp).
#include <iostream>

#include "budget/step_budget.hpp"
#include "cli/commands.hpp"
#include "cli/exit_codes.hpp"
#include "spec/input_file.hpp"

namespace obsctl::cli {

int runStepBudget(const std::string& runPath, const CommonOptions&) {
  const budget::StepBudget b = budget::readStepCycles(readInputFile(runPath, "step-cycles output"), runPath);
  if (!b.fits()) {
    std::cerr << budget::refusalLine(b) << "\n";
    return exit_code::notCertified;
  }
  std::cout << budget::budgetLine(b) << "\n";
  return exit_code::ok;
}

}  // namespace obsctl::cli
