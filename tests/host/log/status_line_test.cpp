#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <string>

#include "link/link_counters.hpp"
#include "log/status_line.hpp"

namespace {

using obsctl::link::LinkCounters;
using obsctl::link::LinkCountersTracker;
using obsctl::log::StatusLine;

std::string captured(std::FILE* f) {
  std::fflush(f);
  std::rewind(f);
  std::string s;
  for (int c; (c = std::fgetc(f)) != EOF;) s.push_back(static_cast<char>(c));
  return s;
}

TEST(StatusLine, Format) {
  LinkCounters c;
  c.samples = 1230;
  c.drops = 2;
  c.corrupt = 3;
  c.overruns = 4;
  c.seqGaps = 5;
  EXPECT_EQ(StatusLine::format(12.34, 100.04, c),
            "log 12.3 s: 100.0 frames/s, 1230 samples, 2 drops, 3 CRC errors, 4 overruns, 5 seq gaps");
}

TEST(StatusLine, TerminalRewritesOneLineInPlace) {
  std::FILE* f = std::tmpfile();
  StatusLine s(f, true);
  LinkCounters c;
  for (int i = 0; i <= 10; ++i) {  // 0.1 s apart: every 0.25 s prints
    c.frames = static_cast<std::uint64_t>(i) * 10;
    s.update(0.1 * i, c);
  }
  s.finish();
  const std::string out = captured(f);
  std::fclose(f);
  EXPECT_EQ(std::count(out.begin(), out.end(), '\r'), 4);  // t = 0, 0.3, 0.6, 0.9
  EXPECT_EQ(std::count(out.begin(), out.end(), '\n'), 1);  // only finish()'s
  EXPECT_NE(out.find("log 0.9 s: 100.0 frames/s"), std::string::npos) << out;
}

TEST(StatusLine, PlainOutputPrintsALineEveryInterval) {
  std::FILE* f = std::tmpfile();
  StatusLine s(f, false, 5.0);
  LinkCounters c;
  for (int i = 0; i <= 120; ++i) s.update(0.1 * i, c);  // 12 s
  s.finish();
  const std::string out = captured(f);
  std::fclose(f);
  EXPECT_EQ(std::count(out.begin(), out.end(), '\n'), 2) << out;  // at 5 s and 10 s
  EXPECT_EQ(out.find('\r'), std::string::npos);
}

TEST(LinkCounters, ErrorsBeforeTheFirstGoodFrameAreTheAttachTail) {
  obsctl::link::FrameStats stats;
  LinkCountersTracker t;
  stats.crcErrors = 1;  // a partial frame at open
  EXPECT_EQ(t.current(stats).corrupt, 0u);
  EXPECT_EQ(t.current(stats).corruptAtAttach, 1u);
  stats.frames = 1;
  t.onFrame(stats, true);
  stats.malformed = 2;  // later damage counts
  const LinkCounters c = t.current(stats);
  EXPECT_EQ(c.corrupt, 2u);
  EXPECT_EQ(c.corruptAtAttach, 1u);
  EXPECT_EQ(c.samples, 1u);
}

}  // namespace
