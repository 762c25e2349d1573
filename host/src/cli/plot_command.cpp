// obsctl plot: a trajectory CSV as one self-contained HTML page (scope/offline_page.hpp).
#include <cmath>
#include <filesystem>
#include <iostream>

#include "cli/commands.hpp"
#include "cli/exit_codes.hpp"
#include "io/firmware_file.hpp"
#include "scope/offline_page.hpp"
#include "scope/page.hpp"
#include "spec/input_error.hpp"
#include "trajectory/trajectory.hpp"
#include "util/atomic_file.hpp"
#include "util/sha256.hpp"

namespace obsctl::cli {

int runPlot(const PlotOptions& o, const CommonOptions& /*common*/) {
  if (!(std::isfinite(o.rateHz) && o.rateHz >= 0)) throw InputError("command line", "--rate", "must be positive");
  scope::OfflineInputs in;
  in.name = std::filesystem::path(o.csvPath).filename().string();
  in.run = trajectory::readCsv(o.csvPath);
  if (in.run.samples.empty()) throw InputError(o.csvPath, "rows", "the file has no rows to plot");
  in.rateHz = o.rateHz;
  if (in.rateHz == 0 && scope::rateFromRows(in.run) == 0)
    throw InputError(o.csvPath, "t", "no row has t > 0, so the rate is unknown (give --rate)");
  std::string inputs = in.name + '\n' + readFile(o.csvPath);
  if (!o.firmwarePath.empty()) {
    in.pwm.channels = io::readFirmwareFile(o.firmwarePath).pwm;
    inputs += readFile(o.firmwarePath);
  }
  in.chartJs = scope::readChartJs();
  in.inputsDigest = sha256Hex(inputs + in.chartJs + scope::pageHtml() + scope::scopeJs());
  writeFileAtomically(o.outPath, scope::offlinePage(in));
  std::cout << "plot: " << o.outPath << " (" << in.run.samples.size() << " rows)" << std::endl;
  return exit_code::ok;
}

}  // namespace obsctl::cli
