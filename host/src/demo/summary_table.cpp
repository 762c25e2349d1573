#include "demo/summary_table.hpp"

#include <algorithm>
#include <cstdio>

namespace obsctl::demo {

namespace {

std::string sci(double v, int digits) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*e", digits, v);
  return buf;
}

std::string vsFloat(const ScenarioResult& r) {
  if (r.matchedFloat == 0) return "no common steps";
  if (r.bitIdentical) return "bit-identical (" + std::to_string(r.matchedFloat) + " rows)";
  return "DIFFERS, max abs " + sci(r.maxAbsVsFloat, 2);
}

std::string vsDouble(const ScenarioResult& r) {
  if (r.worstSignal.empty()) return "-";
  return r.worstSignal + " " + sci(r.worstRelative, 2);
}

}  // namespace

std::string formatSummaryTable(const std::vector<ScenarioResult>& results) {
  const std::vector<std::string> head{"scenario", "frames", "overruns", "drops", "cycles min/median/max",
                                      "firmware vs float", "firmware vs double (worst, rel.)", "plots"};
  std::vector<std::vector<std::string>> rows{head};
  for (const ScenarioResult& r : results) {
    const run::RunSummary& s = r.firmware;
    std::string frames = std::to_string(s.frames);
    if (s.corrupt > 0) frames += " (" + std::to_string(s.corrupt) + " corrupt)";
    if (s.crashed) frames += " CRASHED";
    rows.push_back({r.name, frames, std::to_string(s.overruns), std::to_string(s.dropped),
                    std::to_string(s.cyclesMin) + "/" + std::to_string(s.cyclesMedian) + "/" + std::to_string(s.cyclesMax),
                    vsFloat(r), vsDouble(r), std::to_string(r.plots.size()) + " PNG"});
  }
  std::vector<std::size_t> width(head.size(), 0);
  for (const auto& row : rows)
    for (std::size_t c = 0; c < row.size(); ++c) width[c] = std::max(width[c], row[c].size());
  std::string out;
  const auto line = [&](const std::vector<std::string>& row) {
    out += "  |";
    for (std::size_t c = 0; c < row.size(); ++c) out += " " + row[c] + std::string(width[c] - row[c].size(), ' ') + " |";
    out += "\n";
  };
  line(rows[0]);
  out += "  |";
  for (std::size_t w : width) out += std::string(w + 2, '-') + "|";
  out += "\n";
  for (std::size_t i = 1; i < rows.size(); ++i) line(rows[i]);
  return out;
}

}  // namespace obsctl::demo
