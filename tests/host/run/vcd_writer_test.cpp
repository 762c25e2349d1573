#include <gtest/gtest.h>

#include <regex>
#include <sstream>

#include "run/vcd_writer.hpp"

namespace obsctl::run {
namespace {

TEST(VcdWriter, HeaderTimescaleAndMergedValueChanges) {
  VcdWriter w({"D6_x1", "D5_xhat1"}, {false, true}, 16e6);
  const std::vector<sim::Edge> a{{10, true}, {30, false}};
  const std::vector<sim::Edge> b{{20, false}, {30, true}};  // the 'true' at 30 repeats nothing: b was low
  w.add({&a, &b});
  const std::vector<sim::Edge> a2{{40, false}};  // a repeat of the current level: no change
  const std::vector<sim::Edge> b2{};
  w.add({&a2, &b2});
  const std::string vcd = w.finish(100);

  EXPECT_NE(vcd.find("$timescale 1ps $end"), std::string::npos);
  EXPECT_NE(vcd.find("$var wire 1 ! D6_x1 $end"), std::string::npos);
  EXPECT_NE(vcd.find("$var wire 1 \" D5_xhat1 $end"), std::string::npos);
  EXPECT_NE(vcd.find("$enddefinitions $end"), std::string::npos);
  // 62.5 ns a cycle = 62500 ps.
  const std::string body = vcd.substr(vcd.find("$enddefinitions $end"));
  EXPECT_NE(body.find("#0\n$dumpvars\n0!\n1\"\n$end\n#625000\n1!\n#1250000\n0\"\n#1875000\n0!\n1\"\n#6250000\n"),
            std::string::npos)
      << body;
}

TEST(VcdWriter, EveryLineIsWellFormed) {
  VcdWriter w({"a", "b", "c"}, {false, false, false}, 16e6);
  std::vector<sim::Edge> e[3];
  for (std::uint64_t c = 1; c < 1000; ++c) e[c % 3].push_back({c, (c / 3) % 2 == 0});
  w.add({&e[0], &e[1], &e[2]});
  std::istringstream in(w.finish(2000));
  const std::regex valid(R"((\$\w+.*\$end)|(\$dumpvars)|(\$end)|(#\d+)|([01][!-~]+))");
  std::string line;
  std::uint64_t lastTime = 0;
  bool first = true;
  while (std::getline(in, line)) {
    ASSERT_TRUE(std::regex_match(line, valid)) << line;
    if (line[0] == '#') {
      const std::uint64_t t = std::stoull(line.substr(1));
      if (!first) {
        ASSERT_GT(t, lastTime) << "time must increase";
      }
      lastTime = t;
      first = false;
    }
  }
}

}  // namespace
}  // namespace obsctl::run
