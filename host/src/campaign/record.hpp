// A run's result record: one small CSV file per run (a header line and one row), written
// atomically, so a run either has its whole record or none and a killed campaign resumes
// by skipping the runs that have one.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "campaign/campaign_file.hpp"
#include "campaign/draw.hpp"

namespace obsctl::campaign {

struct Record {
  RunInputs in;
  bool converged = false;    // |x| entered band |x(0)| and stayed there to the end
  double finalX = 0.0;       // |x| at the last step
  double finalE = 0.0;       // |x - xhat| at the last step
  double peakU = 0.0;        // max over steps and inputs of |u_j|
  double cost = 0.0;         // dt sum [x; u]^T M [x; u], M = [[Q, S], [S^T, R]] of the design
  std::uint32_t overruns = 0;     // ticks that missed their deadline (0 on the host: no ticks)
  std::uint32_t saturations = 0;  // of the fixed step's state updates (0 in float and double)
  std::optional<double> timeToBand;  // s; none when the run did not converge
};

// DIR/runs/run-<index, 8 digits>.csv
std::string recordPath(const std::string& dir, long index);

// The header line for this campaign's columns.
std::string recordHeader(const Campaign& c, int n);
// Header line and row; every number with 17 significant digits, so a record is a
// deterministic function of the run.
std::string formatRecord(const Campaign& c, const Record& r);
// nullopt when there is no file at path; throws InputError naming the file for one that is
// not a record of this campaign (another campaign's, or damaged).
std::optional<Record> readRecord(const Campaign& c, int n, const std::string& path);

}  // namespace obsctl::campaign
