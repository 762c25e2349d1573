// The sweep's three renderings: a table for the terminal, CSV (one row per value, method
// and step) and markdown (the Table I grid, then the details).
#pragma once

#include <ostream>
#include <string>

#include "sweep/sweep.hpp"

namespace obsctl::sweep {

void printTable(std::ostream& out, const SweepResult& result);
std::string toCsv(const SweepResult& result);
std::string toMarkdown(const SweepResult& result);

}  // namespace obsctl::sweep
