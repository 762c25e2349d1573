// A run of the loop, one row per sample, as the firmware streams it and as the host
// reference computes it. One CSV layout serves `obsctl simavr`, `obsctl simulate`,
// `obsctl log` and `obsctl compare`:
//   seq,step,t,x1..xn,xhat1..xhatn,u1..um,y1..yp,cycles,overruns,dropped
// (t = step / rate in seconds; cycles/overruns/dropped are 0 in host references).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace obsctl::trajectory {

struct Sample {
  std::uint32_t seq = 0;
  std::uint32_t step = 0;
  double t = 0.0;
  std::vector<double> x, xhat, u, y;
  std::uint32_t cycles = 0;
  std::uint32_t overruns = 0;
  std::uint32_t dropped = 0;
};

struct Trajectory {
  int n = 0, m = 0, p = 0;
  std::vector<Sample> samples;
  // Column names in file order ("seq", "step", "t", "x1", ...).
  std::vector<std::string> columns() const;
};

// Doubles are written with 17 significant digits so a float or double value reads back
// exactly. Atomic (temp file, then rename). Throws std::runtime_error.
void writeCsv(const std::string& path, const Trajectory& trajectory);
// Throws InputError naming the file, the line and the column on a malformed file.
Trajectory readCsv(const std::string& path);
// The same on the file's text, which `path` names in messages.
Trajectory parseCsv(const std::string& content, const std::string& path);

}  // namespace obsctl::trajectory
