#include <unistd.h>

#include <cmath>
#include <iostream>

#include "campaign/shard.hpp"
#include "campaign/threads.hpp"
#include "cli/commands.hpp"
#include "cli/exit_codes.hpp"
#include "spec/input_error.hpp"
#include "sweep/format.hpp"
#include "sweep/progress.hpp"
#include "sweep/sweep.hpp"
#include "util/atomic_file.hpp"

namespace obsctl::cli {

int runSweep(const std::string& specPath, const SweepOptions& sweepOptions, const CommonOptions& common) {
  for (double v : sweepOptions.values)
    if (!std::isfinite(v)) throw InputError("command line", "--values", "values must be finite");
  // A shard sweeps its contiguous block of the values, as a campaign shard runs its runs.
  campaign::useOneBlasThread();
  const campaign::Shard shard = campaign::resolveShard(sweepOptions.index, sweepOptions.count,
                                                       static_cast<long>(sweepOptions.values.size()));
  const std::vector<double> values(sweepOptions.values.begin() + shard.begin, sweepOptions.values.begin() + shard.end);
  if (shard.count > 1)
    std::cout << "sweep: shard " << shard.index << " of " << shard.count << " (index from " << shard.source << "): values "
              << shard.begin + 1 << " .. " << shard.end << " of " << sweepOptions.values.size() << "\n";
  const auto solver = solver::makeCsdpSolver();
  solver::SdpOptions options;
  options.verbose = common.verbose;
  sweep::SweepResult result;
  {
    sweep::ProgressBar bar(std::cerr, sweepOptions.parameter, ::isatty(STDERR_FILENO) != 0);
    result = sweep::runSweep(specPath, sweepOptions.parameter, values, *solver, options,
                             [&bar](std::size_t done, std::size_t total, double value, double elapsed) {
                               bar.update(done, total, value, elapsed);
                             });
  }
  sweep::printTable(std::cout, result);
  // Both renderings are made before either file is written, so a failure leaves neither.
  const std::string csv = sweepOptions.csvPath.empty() ? "" : sweep::toCsv(result);
  const std::string md = sweepOptions.markdownPath.empty() ? "" : sweep::toMarkdown(result);
  if (!sweepOptions.csvPath.empty()) {
    writeFileAtomically(sweepOptions.csvPath, csv);
    std::cout << "wrote " << sweepOptions.csvPath << "\n";
  }
  if (!sweepOptions.markdownPath.empty()) {
    writeFileAtomically(sweepOptions.markdownPath, md);
    std::cout << "wrote " << sweepOptions.markdownPath << "\n";
  }
  // The sweep ran: whatever the C/D pattern, that is its result, not an error.
  return exit_code::ok;
}

}  // namespace obsctl::cli
