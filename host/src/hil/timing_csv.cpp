#include "hil/timing_csv.hpp"

#include <algorithm>
#include <functional>
#include <iomanip>
#include <sstream>

#include "spec/input_error.hpp"
#include "spec/input_file.hpp"
#include "spec/limits.hpp"
#include "util/atomic_file.hpp"

namespace obsctl::hil {

void writeTimingCsv(const std::string& path, const std::vector<StepTiming>& timing) {
  std::ostringstream s;
  s << "step,fresh,lost,y_step,round_trip_us,host_turnaround_us,u_after_y_us,chip_cycles,chip_missed,host_late\n";
  s << std::setprecision(9);
  for (const StepTiming& t : timing) {
    s << t.step << ',' << (t.fresh ? 1 : 0) << ',' << (t.lost ? 1 : 0) << ',' << t.yStep << ',';
    if (t.fresh && !t.lost && t.step > 0) s << t.roundTripUs;
    s << ',' << t.hostTurnaroundUs << ',' << t.uAfterYUs << ',' << t.chipCycles << ',' << t.chipMissed << ','
      << t.hostLate << '\n';
  }
  writeFileAtomically(path, s.str());
}

namespace {

Spread spread(const std::vector<StepTiming>& timing, const std::function<double(const StepTiming&)>& value) {
  std::vector<double> v;
  for (const StepTiming& t : timing)
    if (t.fresh && !t.lost && t.step > 0) v.push_back(value(t));
  Spread s;
  s.count = v.size();
  if (v.empty()) return s;
  std::sort(v.begin(), v.end());
  s.min = v.front();
  s.max = v.back();
  s.median = v[v.size() / 2];
  return s;
}

}  // namespace

std::vector<std::uint32_t> readYSteps(const std::string& path) {
  std::istringstream in(readInputFile(path, "file", limits::kMaxCsvBytes));
  std::string line;
  if (!std::getline(in, line) || line.rfind("step,fresh,lost,y_step,", 0) != 0)
    throw InputError(path, "line 1", "not a HIL timing CSV (obsctl hil --timing-csv)");
  std::vector<std::uint32_t> ySteps;
  for (std::size_t n = 2; std::getline(in, line); ++n) {
    unsigned long step = 0, fresh = 0, lost = 0, yStep = 0;
    char c1 = 0, c2 = 0, c3 = 0;
    std::istringstream row(line);
    if (!(row >> step >> c1 >> fresh >> c2 >> lost >> c3 >> yStep) || c1 != ',' || c2 != ',' || c3 != ',')
      throw InputError(path, "line " + std::to_string(n), "expected step,fresh,lost,y_step,...");
    if (step != ySteps.size())
      throw InputError(path, "line " + std::to_string(n), "step " + std::to_string(step) + " out of order");
    if (yStep > step) throw InputError(path, "line " + std::to_string(n), "y_step after its step");
    ySteps.push_back(static_cast<std::uint32_t>(yStep));
  }
  return ySteps;
}

Spread roundTripSpread(const std::vector<StepTiming>& timing) {
  return spread(timing, [](const StepTiming& t) { return t.roundTripUs; });
}

Spread hostTurnaroundSpread(const std::vector<StepTiming>& timing) {
  return spread(timing, [](const StepTiming& t) { return t.hostTurnaroundUs; });
}

}  // namespace obsctl::hil
