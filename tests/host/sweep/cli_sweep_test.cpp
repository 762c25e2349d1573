// `obsctl sweep` end to end: exit codes, progress on stderr, files written.
#include <gtest/gtest.h>

#include "../run_command.hpp"
#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <regex>

namespace {

namespace fs = std::filesystem;

using obsctl::test::Outcome;

// stderr is left to each call: the progress bar's tests read it separately.
obsctl::test::Outcome obsctl(const std::string& args) {
  return obsctl::test::runCommand(OBSCTL_BINARY_DIR "/obsctl " + args);
}

const std::string kTable1 = OBSCTL_SOURCE_DIR "/specs/table1.toml";

TEST(SweepCli, WritesTableCsvAndMarkdownAndProgressOnStderr) {
  const fs::path dir = fs::path(OBSCTL_BINARY_DIR) / "sweep_test";
  fs::remove_all(dir);
  fs::create_directories(dir);
  const fs::path err = dir / "stderr.txt";
  const Outcome r = obsctl("sweep " + kTable1 + " --param gamma --values 3.33,33.3 --csv " + (dir / "s.csv").string() +
                           " --md " + (dir / "s.md").string() + " 2>" + err.string());
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_NE(r.output.find("sigma_min(A^T N_B) = 2.4518"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("s-procedure controller"), std::string::npos);
  EXPECT_TRUE(fs::exists(dir / "s.csv"));
  EXPECT_TRUE(fs::exists(dir / "s.md"));
  std::ifstream in(err);
  const std::string progress((std::istreambuf_iterator<char>(in)), {});
  EXPECT_NE(progress.find("gamma = 33.3"), std::string::npos) << progress;
  EXPECT_NE(progress.find("2/2  done"), std::string::npos) << progress;
  // Elapsed time on every line: "[...] 1/2  gamma = 33.3  0.4 s".
  EXPECT_TRUE(std::regex_search(progress, std::regex(R"(gamma = 33\.3  [0-9]+\.[0-9] s)"))) << progress;
  EXPECT_EQ(r.output.find("done"), std::string::npos) << "progress belongs on stderr";
}

std::string readAll(const fs::path& p) {
  std::ifstream in(p);
  return std::string((std::istreambuf_iterator<char>(in)), {});
}

// Values solved in parallel come out in the values' order, identical to the serial run;
// --relaxation-rows adds the D-scaled DMVT rows beside the vertex ones.
TEST(SweepCli, ParallelValuesGiveTheSerialTableAndRelaxationRows) {
  const fs::path dir = fs::path(OBSCTL_BINARY_DIR) / "sweep_parallel_test";
  fs::remove_all(dir);
  fs::create_directories(dir);
  const std::string args = "sweep " + kTable1 + " --param gamma --values 33.3,3.33 --relaxation-rows --md ";
  ASSERT_EQ(obsctl(args + (dir / "serial.md").string() + " 2>/dev/null").code, 0);
  ASSERT_EQ(obsctl(args + (dir / "parallel.md").string() + " -j 2 2>/dev/null").code, 0);
  const std::string serial = readAll(dir / "serial.md");
  EXPECT_EQ(serial, readAll(dir / "parallel.md"));
  EXPECT_LT(serial.find("gamma = 33.3"), serial.find("gamma = 3.33"));
  EXPECT_NE(serial.find("| dmvt d-scaling step 2 (L) | C | C | "), std::string::npos) << serial;
  EXPECT_NE(serial.find("| dmvt step 2 (L) | C | C | "), std::string::npos) << serial;
  EXPECT_EQ(obsctl("sweep " + kTable1 + " --param gamma --values 1 -j 0 2>&1").code, 2);
}

TEST(SweepCli, UnknownParameterIsBadInput) {
  const Outcome r = obsctl("sweep " + kTable1 + " --param beta --values 1,2 2>&1");
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("parameters.beta"), std::string::npos) << r.output;
}

TEST(SweepCli, MalformedValuesAreBadInput) {
  EXPECT_EQ(obsctl("sweep " + kTable1 + " --param gamma --values 1,x 2>&1").code, 2);
  EXPECT_EQ(obsctl("sweep " + kTable1 + " --param gamma 2>&1").code, 2);
}

}  // namespace
