// obsctl report end to end on a CI-sized horizon (0.5 simulated s, gamma 3.33 and 33.3):
// the markdown and its three figures, every claim row with its measured value, no
// placeholder, deterministic output; a claim that cannot be measured fails the run,
// naming the claim, and nothing is written.
#include <gtest/gtest.h>

#include <filesystem>
#include <regex>
#include <sstream>

#include "../run_command.hpp"
#include "util/atomic_file.hpp"

namespace {

namespace fs = std::filesystem;
using obsctl::test::obsctl;
using obsctl::test::Outcome;

std::string reportArgs(const fs::path& out, const std::string& spec = OBSCTL_SOURCE_DIR "/specs/flexible_joint.toml") {
  return "report -o " + out.string() + " --claims " OBSCTL_SOURCE_DIR "/specs/paper_claims.toml --spec " + spec +
         " --table-spec " OBSCTL_SOURCE_DIR "/specs/table1.toml --elf " OBSCTL_FIRMWARE_ELF " --seconds 0.5 --values 3.33,33.3";
}

// The cells of a markdown table row, '\|' kept inside a cell.
std::vector<std::string> cells(const std::string& row) {
  std::vector<std::string> out;
  std::string cell;
  for (std::size_t i = 1; i < row.size(); ++i) {
    if (row[i] == '|' && row[i - 1] != '\\') {
      out.push_back(cell);
      cell.clear();
    } else {
      cell += row[i];
    }
  }
  return out;
}

std::string trim(std::string s) {
  while (!s.empty() && s.front() == ' ') s.erase(0, 1);
  while (!s.empty() && s.back() == ' ') s.pop_back();
  return s;
}

// One test, because each test is its own process under CTest and the run is the slow part:
// run twice (the second for determinism), then check the first run's files.
TEST(Report, EndToEndOnAShortHorizon) {
  ASSERT_TRUE(fs::exists(OBSCTL_FIRMWARE_ELF)) << OBSCTL_FIRMWARE_ELF << " is not built (target obsctl_firmware)";
  const fs::path out = fs::path(OBSCTL_BINARY_DIR) / "report_test" / "out";
  const fs::path again = fs::path(OBSCTL_BINARY_DIR) / "report_test" / "again";
  fs::remove_all(out);
  fs::remove_all(again);
  const Outcome run = obsctl(reportArgs(out));
  ASSERT_EQ(run.code, 0) << run.output;
  const Outcome rerun = obsctl(reportArgs(again));
  ASSERT_EQ(rerun.code, 0) << rerun.output;
  const std::string md = obsctl::readFile((out / "paper-reproduction.md").string());

  // The figures, written and linked.
  const std::vector<std::string> pngs{"fig1-sine140-x1.png", "fig2-sine240-x3.png", "fig3-sweep-x2.png"};
  for (const std::string& png : pngs) {
    const fs::path p = out / "paper-reproduction" / png;
    ASSERT_TRUE(fs::exists(p)) << p;
    EXPECT_GT(fs::file_size(p), 1000u) << p;
    EXPECT_NE(md.find("](paper-reproduction/" + png + ")"), std::string::npos) << png;
  }

  // Every claim row has its measured value.
  std::istringstream lines(md);
  std::string line;
  int claims = 0;
  while (std::getline(lines, line)) {
    if (line.rfind("| `", 0) != 0) continue;
    const std::vector<std::string> c = cells(line);
    ASSERT_EQ(c.size(), 5u) << line;
    const std::string measured = trim(c[3]);
    EXPECT_FALSE(measured.empty()) << line;
    EXPECT_NE(measured, "-") << line;
    ++claims;
  }
  EXPECT_GE(claims, 40) << md;
  for (const char* id : {"cost.min_eigenvalue_M", "audit.observer.abscissa", "audit.observer.worst_vertex", "design.cost_bound",
                         "table1.proposed.33.3", "table1.limit.observer", "fig1.estimate", "fig3.applied",
                         "correction.independent_parameters", "correction.schur_form", "correction.gain_bounds"})
    EXPECT_NE(md.find("| `" + std::string(id) + "` |"), std::string::npos) << id;

  // No placeholder; the banner, the input hash and the exact command.
  const std::regex placeholder("\\b(nan|NaN|-?inf|TODO|TBD|XXX|FIXME|missing|placeholder)\\b|\\?\\?");
  std::smatch m;
  EXPECT_FALSE(std::regex_search(md, m, placeholder)) << "placeholder '" << m.str() << "' in the report";
  EXPECT_NE(md.find("Generated, do not edit"), std::string::npos);
  EXPECT_TRUE(std::regex_search(md, std::regex("Inputs sha256: `[0-9a-f]{64}`")));
  EXPECT_NE(md.find("`obsctl " + reportArgs(out) + "`"), std::string::npos) << "the exact command";

  // Deterministic: only the output folder in the command line differs.
  const std::string a = std::regex_replace(md, std::regex(out.string()), "OUT");
  const std::string b = std::regex_replace(obsctl::readFile((again / "paper-reproduction.md").string()),
                                           std::regex(again.string()), "OUT");
  EXPECT_EQ(a, b);
  for (const std::string& png : pngs)
    EXPECT_EQ(obsctl::readFile((out / "paper-reproduction" / png).string()),
              obsctl::readFile((again / "paper-reproduction" / png).string()))
        << png;
}

// Table I's spec has no sin(2 x2) sensor, so the slope its run meets cannot be measured:
// the run must fail naming that claim, and write nothing.
TEST(ReportRefusal, AClaimThatCannotBeMeasuredFailsTheRunAndWritesNothing) {
  const fs::path out = fs::path(OBSCTL_BINARY_DIR) / "report_test" / "refused";
  fs::remove_all(out);
  const Outcome r = obsctl(reportArgs(out, OBSCTL_SOURCE_DIR "/specs/table1.toml"));
  EXPECT_EQ(r.code, 1) << r.output;
  EXPECT_NE(r.output.find("audit.run.discrete.min_slope"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("audit.run.continuous.negative_slope"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(out / "paper-reproduction.md"));
  EXPECT_FALSE(fs::exists(out / "paper-reproduction"));
}

TEST(ReportRefusal, BadInputIsExitTwo) {
  const Outcome r = obsctl("report -o " OBSCTL_BINARY_DIR "/report_test/bad --seconds -1");
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("--seconds"), std::string::npos) << r.output;
  const Outcome noElf = obsctl("report -o " OBSCTL_BINARY_DIR "/report_test/bad --elf " OBSCTL_BINARY_DIR "/no-such.elf");
  EXPECT_EQ(noElf.code, 2) << noElf.output;
  EXPECT_NE(noElf.output.find("no-such.elf"), std::string::npos) << noElf.output;
  EXPECT_FALSE(fs::exists(OBSCTL_BINARY_DIR "/report_test/bad/paper-reproduction.md"));
}

}  // namespace
