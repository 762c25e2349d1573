// obsctl log --scope, obsctl hil --scope and obsctl plot on their error paths, as a user
// meets them: bad input is exit 2 with one line naming the option, before any port is opened.
#include <gtest/gtest.h>

#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>

#include "../fake_firmware_file.hpp"
#include "../run_command.hpp"

namespace {

namespace fs = std::filesystem;
using obsctl::test::obsctl;

bool contains(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

// `obsctl log` requires --firmware (the samples' formats, the scope's PWM map), read before
// the scope's options are checked and the port is opened.
std::string firmware() { return obsctl::test::fakeFirmwareFile("obsctl_scope_cli_test"); }

TEST(ScopeCli, NonLoopbackNeedsTheFlagAndAToken) {
  auto r = obsctl("log --firmware " + firmware() + " --port /dev/null --scope --scope-listen 0.0.0.0:0");
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_TRUE(contains(r.output, "0.0.0.0 is not a loopback address")) << r.output;
  r = obsctl("log --firmware " + firmware() + " --port /dev/null --scope --scope-listen 192.168.1.2:8150 --scope-allow-remote");
  EXPECT_EQ(r.code, 2) << r.output;
  r = obsctl("log --firmware " + firmware() + " --port /dev/null --scope --scope-listen 0.0.0.0:0 --scope-allow-remote --scope-token short");
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_TRUE(contains(r.output, "--scope-token: must be at least 16 characters")) << r.output;
}

TEST(ScopeCli, ScopeOptionsWithoutScopeOrOutOfRangeAreBadInput) {
  auto r = obsctl("log --firmware " + firmware() + " --port /dev/null --scope-token 0123456789abcdef");
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_TRUE(contains(r.output, "--scope-token: needs --scope")) << r.output;
  r = obsctl("log --firmware " + firmware() + " --port /dev/null --scope --scope-listen 127.0.0.1:70000");
  EXPECT_EQ(r.code, 2) << r.output;
  r = obsctl("log --firmware " + firmware() + " --port /dev/null --scope --scope-history 0");
  EXPECT_EQ(r.code, 2) << r.output;
  r = obsctl("hil specs/none.toml --gains none.json --port /dev/null --scope-allow-remote");
  EXPECT_EQ(r.code, 2) << r.output;
}

TEST(ScopeCli, AnAddressInUseIsAnEnvironmentFailure) {
  const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
  ASSERT_GE(fd, 0);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  ASSERT_EQ(::bind(fd, reinterpret_cast<sockaddr*>(&a), sizeof a), 0);
  ASSERT_EQ(::listen(fd, 1), 0);
  socklen_t len = sizeof a;
  ASSERT_EQ(::getsockname(fd, reinterpret_cast<sockaddr*>(&a), &len), 0);
  const auto r = obsctl("log --firmware " + firmware() + " --port /dev/null --scope --scope-listen 127.0.0.1:" + std::to_string(ntohs(a.sin_port)));
  ::close(fd);
  EXPECT_EQ(r.code, 1) << r.output;
  EXPECT_TRUE(contains(r.output, "cannot listen on 127.0.0.1:")) << r.output;
}

TEST(ScopeCli, PlotWritesOnePageOrNothing) {
  const fs::path dir = fs::temp_directory_path() / "obsctl_scope_cli_test";
  fs::remove_all(dir);
  fs::create_directories(dir);
  const std::string csv = (dir / "run.csv").string();
  std::ofstream(csv) << "seq,step,t,x1,xhat1,u1,y1,cycles,overruns,dropped\n"
                        "0,0,0,0.5,-0.5,0.25,0.5,100,0,0\n"
                        "1,10,0.01,0.25,-0.25,0.125,0.25,100,0,0\n";
  auto r = obsctl("plot " + csv + " -o " + (dir / "run.html").string());
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_TRUE(contains(r.output, "(2 rows)")) << r.output;
  EXPECT_TRUE(fs::file_size(dir / "run.html") > 100000);  // Chart.js inlined
  r = obsctl("plot " + (dir / "missing.csv").string() + " -o " + (dir / "x.html").string());
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_FALSE(fs::exists(dir / "x.html"));
  std::ofstream(dir / "bad.csv") << "seq,step,t\n1,2\n";
  r = obsctl("plot " + (dir / "bad.csv").string() + " -o " + (dir / "x.html").string());
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_FALSE(fs::exists(dir / "x.html"));
  r = obsctl("plot " + csv + " -o " + (dir / "no" / "such" / "dir.html").string());
  EXPECT_EQ(r.code, 1) << r.output;
  fs::remove_all(dir);
}

}  // namespace
