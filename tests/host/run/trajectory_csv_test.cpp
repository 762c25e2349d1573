#include <gtest/gtest.h>
#include <unistd.h>

#include <array>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>

#include "spec/input_error.hpp"
#include "trajectory/trajectory.hpp"

namespace obsctl::trajectory {
namespace {

namespace fs = std::filesystem;

std::string tempPath(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("obsctl_run_test_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  return (dir / name).string();
}

void writeText(const std::string& path, const std::string& text) {
  std::ofstream(path) << text;
}

Trajectory shaped(int n, int m, int p) {
  Trajectory t;
  t.n = n;
  t.m = m;
  t.p = p;
  return t;
}

std::array<int, 3> dims(const Trajectory& t) { return {t.n, t.m, t.p}; }

Trajectory sample() {
  Trajectory t = shaped(2, 1, 1);
  for (std::uint32_t k = 0; k < 5; ++k) {
    Sample s;
    s.seq = k + 7;
    s.step = 10 * k;
    s.t = 0.01 * k;
    s.x = {0.1 * k, -1.0 / 3.0};
    s.xhat = {static_cast<double>(0.45693585f), std::nextafter(1.0, 2.0)};
    s.u = {-std::numeric_limits<double>::denorm_min()};
    s.y = {1e300 * k};
    s.cycles = 10000 + k;
    s.overruns = k;
    s.dropped = 4000000000u;
    t.samples.push_back(s);
  }
  return t;
}

TEST(TrajectoryCsv, ColumnsFollowTheLayout) {
  const Trajectory t = shaped(2, 1, 2);
  const std::vector<std::string> expected{"seq", "step", "t",  "x1", "x2",     "xhat1",    "xhat2",
                                          "u1",  "y1",   "y2", "cycles", "overruns", "dropped"};
  EXPECT_EQ(t.columns(), expected);
}

TEST(TrajectoryCsv, RoundTripIsExact) {
  const Trajectory t = sample();
  const std::string path = tempPath("roundtrip.csv");
  writeCsv(path, t);
  const Trajectory r = readCsv(path);
  ASSERT_EQ(dims(r), dims(t));
  ASSERT_EQ(r.samples.size(), t.samples.size());
  for (std::size_t i = 0; i < t.samples.size(); ++i) {
    const Sample& a = t.samples[i];
    const Sample& b = r.samples[i];
    EXPECT_EQ(a.seq, b.seq);
    EXPECT_EQ(a.step, b.step);
    EXPECT_EQ(a.t, b.t);  // bit-exact, not near
    EXPECT_EQ(a.x, b.x);
    EXPECT_EQ(a.xhat, b.xhat);
    EXPECT_EQ(a.u, b.u);
    EXPECT_EQ(a.y, b.y);
    EXPECT_EQ(a.cycles, b.cycles);
    EXPECT_EQ(a.overruns, b.overruns);
    EXPECT_EQ(a.dropped, b.dropped);
  }
}

TEST(TrajectoryCsv, EmptyTrajectoryRoundTrips) {
  const Trajectory t = shaped(4, 1, 2);
  const std::string path = tempPath("empty.csv");
  writeCsv(path, t);
  const Trajectory r = readCsv(path);
  EXPECT_EQ(dims(r), (std::array<int, 3>{4, 1, 2}));
  EXPECT_TRUE(r.samples.empty());
}

TEST(TrajectoryCsv, WrongVectorSizeIsRefusedAndNothingWritten) {
  Trajectory t = sample();
  t.samples[2].x.pop_back();
  const std::string path = tempPath("refused.csv");
  fs::remove(path);
  EXPECT_THROW(writeCsv(path, t), std::runtime_error);
  EXPECT_FALSE(fs::exists(path));
}

// Each malformed file: the error names the file, the line and (for a field) the column.
struct Malformed {
  const char* text;
  const char* where;
};

// Printed into the test's name by gtest: without this it prints the struct's bytes,
// pointers included, and the name changes from build to build.
void PrintTo(const Malformed& m, std::ostream* out) { *out << m.where; }

class TrajectoryCsvMalformed : public testing::TestWithParam<Malformed> {};

TEST_P(TrajectoryCsvMalformed, IsAnInputErrorWithLineAndColumn) {
  const std::string path = tempPath("malformed.csv");
  writeText(path, GetParam().text);
  try {
    readCsv(path);
    FAIL() << "accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), path);
    EXPECT_NE(std::string(e.what()).find(GetParam().where), std::string::npos) << e.what();
  }
}

INSTANTIATE_TEST_SUITE_P(
    Files, TrajectoryCsvMalformed,
    testing::Values(Malformed{"", "line 1"},
                    Malformed{"seq,step,t,x1,xhat2,u1,y1,cycles,overruns,dropped\n", "line 1 column 5"},
                    Malformed{"seq,step,t,x1,xhat1,u1,y1,cycles,overruns\n", "line 1 column 10"},
                    Malformed{"seq,step,t,x1,xhat1,u1,y1,cycles,overruns,dropped,extra\n", "line 1 column 11"},
                    Malformed{"seq,step,t,x1,xhat1,u1,y1,cycles,overruns,dropped\n0,0,0,1,2,3,4,5,6\n", "line 2"},
                    Malformed{"seq,step,t,x1,xhat1,u1,y1,cycles,overruns,dropped\n0,0,0,1,2,abc,4,5,6,7\n",
                              "line 2 column 6 (u1)"},
                    Malformed{"seq,step,t,x1,xhat1,u1,y1,cycles,overruns,dropped\n0,0,0,1,2,3,4,5,6,7\n1,-1,0,1,2,3,4,5,6,7\n",
                              "line 3 column 2 (step)"},
                    Malformed{"seq,step,t,x1,xhat1,u1,y1,cycles,overruns,dropped\n0,0,0,1,2,3,4,99999999999,6,7\n",
                              "line 2 column 8 (cycles)"},
                    Malformed{"seq,step,t,x1,xhat1,u1,y1,cycles,overruns,dropped\n0,0,0,1,2,3,,5,6,7\n",
                              "line 2 column 7 (y1)"},
                    Malformed{"seq,step,t,x1,xhat1,u1,y1,cycles,overruns,dropped\n0,0,0,1,2,3,4,5,6,7\n\n0,0,0,1,2,3,4,5,6,7\n",
                              "blank line"}));

TEST(TrajectoryCsv, MissingFileIsAnInputError) {
  EXPECT_THROW(readCsv(tempPath("does_not_exist.csv")), InputError);
}

TEST(TrajectoryCsv, CrlfAndTrailingNewlineAreAccepted) {
  const std::string path = tempPath("crlf.csv");
  writeText(path, std::string("seq,step,t,x1,xhat1,u1,y1,cycles,overruns,dropped\r\n") + "0,0,0,1,2,3,4,5,6,7\r\n");
  const Trajectory r = readCsv(path);
  ASSERT_EQ(r.samples.size(), 1u);
  EXPECT_EQ(r.samples[0].dropped, 7u);
}

}  // namespace
}  // namespace obsctl::trajectory
