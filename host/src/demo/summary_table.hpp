// The main job's closing table, one row per scenario:
// scenario | frames | overruns | drops | cycles min/median/max | firmware vs float |
// firmware vs double (worst signal, rel. error) | plots
#pragma once

#include <string>
#include <vector>

#include "demo/scenario_run.hpp"

namespace obsctl::demo {

std::string formatSummaryTable(const std::vector<ScenarioResult>& results);

}  // namespace obsctl::demo
