#include "hil/timing_csv.hpp"

#include <algorithm>
#include <functional>
#include <iomanip>
#include <sstream>

#include "util/atomic_file.hpp"

namespace obsctl::hil {

void writeTimingCsv(const std::string& path, const std::vector<StepTiming>& timing) {
  std::ostringstream s;
  s << "step,fresh,lost,round_trip_us,host_turnaround_us,u_after_y_us,chip_cycles,chip_missed,host_late\n";
  s << std::setprecision(9);
  for (const StepTiming& t : timing) {
    s << t.step << ',' << (t.fresh ? 1 : 0) << ',' << (t.lost ? 1 : 0) << ',';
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

Spread roundTripSpread(const std::vector<StepTiming>& timing) {
  return spread(timing, [](const StepTiming& t) { return t.roundTripUs; });
}

Spread hostTurnaroundSpread(const std::vector<StepTiming>& timing) {
  return spread(timing, [](const StepTiming& t) { return t.hostTurnaroundUs; });
}

}  // namespace obsctl::hil
