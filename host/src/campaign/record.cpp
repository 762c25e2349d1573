#include "campaign/record.hpp"

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <sstream>

#include "spec/input_error.hpp"
#include "util/atomic_file.hpp"

namespace obsctl::campaign {
namespace {

std::string num(double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> out;
  std::string cell;
  std::istringstream in(line);
  while (std::getline(in, cell, ',')) out.push_back(cell);
  if (!line.empty() && line.back() == ',') out.emplace_back();
  return out;
}

}  // namespace

std::string recordPath(const std::string& dir, long index) {
  char name[32];
  std::snprintf(name, sizeof name, "run-%08ld.csv", index);
  return (std::filesystem::path(dir) / "runs" / name).string();
}

std::string recordHeader(const Campaign& c, int n) {
  std::string h = "index,seed,campaign_sha256,scenario,amplitude";
  for (int i = 1; i <= n; ++i) h += ",x0_" + std::to_string(i);
  for (int i = 1; i <= n; ++i) h += ",xhat0_" + std::to_string(i);
  for (const Mismatch& m : c.mismatch) h += ",d_" + m.name;
  return h + ",converged,final_x,final_e,peak_u,cost,overruns,saturations,time_to_band";
}

std::string formatRecord(const Campaign& c, const Record& r) {
  std::string row = std::to_string(r.in.index) + "," + std::to_string(r.in.seed) + "," + c.sha256 + "," + r.in.scenario +
                    "," + num(r.in.amplitude);
  for (Eigen::Index i = 0; i < r.in.x0.size(); ++i) row += "," + num(r.in.x0(i));
  for (Eigen::Index i = 0; i < r.in.xhat0.size(); ++i) row += "," + num(r.in.xhat0(i));
  for (double d : r.in.mismatch) row += "," + num(d);
  row += std::string(",") + (r.converged ? "1" : "0") + "," + num(r.finalX) + "," + num(r.finalE) + "," + num(r.peakU) +
         "," + num(r.cost) + "," + std::to_string(r.overruns) + "," + std::to_string(r.saturations) + "," +
         (r.timeToBand ? num(*r.timeToBand) : std::string("none"));
  return recordHeader(c, static_cast<int>(r.in.x0.size())) + "\n" + row + "\n";
}

std::optional<Record> readRecord(const Campaign& c, int n, const std::string& path) {
  if (!std::filesystem::exists(path)) return std::nullopt;
  std::string text;
  try {
    text = readFile(path);
  } catch (const std::runtime_error&) {
    throw InputError(path, "", "cannot read the run record");
  }
  const std::size_t nl = text.find('\n');
  if (nl == std::string::npos || text.substr(0, nl) != recordHeader(c, n) || text.back() != '\n')
    throw InputError(path, "", "not a record of this campaign's columns (another campaign's results folder?)");
  const std::vector<std::string> v = split(text.substr(nl + 1, text.size() - nl - 2));
  const std::size_t want = 5 + 2 * static_cast<std::size_t>(n) + c.mismatch.size() + 8;
  if (v.size() != want) throw InputError(path, "", "has " + std::to_string(v.size()) + " values, expected " + std::to_string(want));
  if (v[2] != c.sha256) throw InputError(path, "campaign_sha256", "the record is of another version of the campaign file: move the results folder aside");
  std::size_t k = 0;
  const auto number = [&](const std::string& field) {
    const std::string& s = v[k++];
    char* end = nullptr;
    const double d = std::strtod(s.c_str(), &end);
    if (s.empty() || end != s.c_str() + s.size()) throw InputError(path, field, "'" + s + "' is not a number");
    return d;
  };
  Record r;
  r.in.index = static_cast<long>(number("index"));
  r.in.seed = std::strtoull(v[k++].c_str(), nullptr, 10);
  ++k;
  r.in.scenario = v[k++];
  r.in.amplitude = number("amplitude");
  r.in.x0.resize(n);
  r.in.xhat0.resize(n);
  for (int i = 0; i < n; ++i) r.in.x0(i) = number("x0");
  for (int i = 0; i < n; ++i) r.in.xhat0(i) = number("xhat0");
  for (std::size_t i = 0; i < c.mismatch.size(); ++i) r.in.mismatch.push_back(number("d_" + c.mismatch[i].name));
  r.converged = number("converged") != 0.0;
  r.finalX = number("final_x");
  r.finalE = number("final_e");
  r.peakU = number("peak_u");
  r.cost = number("cost");
  r.overruns = static_cast<std::uint32_t>(number("overruns"));
  r.saturations = static_cast<std::uint32_t>(number("saturations"));
  if (v[k] != "none") r.timeToBand = number("time_to_band");
  return r;
}

}  // namespace obsctl::campaign
