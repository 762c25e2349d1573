#include <iostream>

#include "cli/commands.hpp"
#include "cli/exit_codes.hpp"
#include "spec/run_length.hpp"
#include "demo/gnuplot.hpp"
#include "reference/c_compiler.hpp"
#include "report/claim.hpp"
#include "run/firmware_run.hpp"

namespace obsctl::cli {

// A stage that cannot run, or a claim left without its value, is a run failure (exit 1):
// the report is never written with a hole in it.
int runReport(const report::ReportOptions& options, const CommonOptions& common) {
  checkSeconds(options.seconds);
  report::ReportOptions o = options;
  o.verbose = common.verbose;
  try {
    const report::ReportFiles files = report::generateReport(o, std::cerr);
    std::cout << "wrote " << files.markdown;
    for (const std::string& f : files.figures) std::cout << "\n  and " << f;
    std::cout << "\n";
    return exit_code::ok;
  } catch (const report::MissingMeasurement& e) {
    std::cerr << "obsctl report: nothing written: " << e.what() << "\n";
  } catch (const demo::PlotError& e) {
    std::cerr << "obsctl report: " << e.what() << "\n";
  } catch (const run::RunFailure& e) {
    std::cerr << "obsctl report: simavr: " << e.what() << "\n";
  } catch (const reference::CompileError& e) {
    std::cerr << "obsctl report: host reference: " << e.what() << "\n";
  }
  return exit_code::internal;
}

}  // namespace obsctl::cli
