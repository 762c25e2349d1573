#include <gtest/gtest.h>

#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>

#include <unistd.h>

#include "solver/isolation.hpp"
#include "test_support.hpp"

namespace obsctl::solver::detail {
namespace {

void send(int fd, const std::string& text) {
  if (!writeAll(fd, text.data(), text.size())) std::abort();
}

// The child exited with `code`, having printed `output` (captured, none of it on the
// parent's stdout: `printed`) and sent `result`.
void expectExited(const IsolatedRun& run, int code, const std::string& output, const std::string& result,
                  const std::string& printed) {
  EXPECT_TRUE(run.exited);
  EXPECT_EQ(run.exitCode, code);
  EXPECT_EQ(run.output, output);
  EXPECT_EQ(run.result, result);
  EXPECT_EQ(printed, "");
}

TEST(Isolation, SeparatesStdoutFromResult) {
  test::FdCapture out(STDOUT_FILENO);
  const IsolatedRun run = runIsolated(
      {}, [](int fd) {
        std::printf("chatter\n");
        send(fd, "answer");
      },
      false);
  expectExited(run, 0, "chatter\n", "answer", out.text());
  EXPECT_GE(run.seconds, 0.0);
}

TEST(Isolation, ChildRunsInAFreshPrivateDirectoryThatIsRemoved) {
  const std::filesystem::path before = std::filesystem::current_path();
  const IsolatedRun run = runIsolated(
      {{"param.csdp", "maxiter=7\n"}},
      [](int fd) {
        std::ifstream in("param.csdp");
        std::stringstream content;
        content << in.rdbuf();
        int entries = 0;
        for ([[maybe_unused]] const auto& e : std::filesystem::directory_iterator(".")) ++entries;
        const auto perms = std::filesystem::status(".").permissions();
        const bool privateDir = (perms & (std::filesystem::perms::group_all | std::filesystem::perms::others_all)) ==
                                std::filesystem::perms::none;
        send(fd, std::filesystem::current_path().string() + "\n" + content.str() + std::to_string(entries) +
                     (privateDir ? " private" : " shared"));
      },
      false);
  ASSERT_TRUE(run.exited && run.exitCode == 0) << describeEnd(run);
  const std::string dir = run.result.substr(0, run.result.find('\n'));
  EXPECT_NE(dir.find("obsctl-csdp-"), std::string::npos) << dir;
  EXPECT_EQ(run.result.substr(dir.size() + 1), "maxiter=7\n1 private");
  EXPECT_FALSE(std::filesystem::exists(dir));
  EXPECT_EQ(std::filesystem::current_path(), before);
}

TEST(Isolation, ChildKilledBySignal) {
  const IsolatedRun run = runIsolated(
      {}, [](int fd) {
        send(fd, std::filesystem::current_path().string());
        std::raise(SIGKILL);
      },
      false);
  EXPECT_FALSE(run.exited);
  EXPECT_EQ(run.signal, SIGKILL);
  EXPECT_NE(describeEnd(run).find("killed by signal 9"), std::string::npos) << describeEnd(run);
  EXPECT_FALSE(std::filesystem::exists(run.result));
}

TEST(Isolation, ExitInsideTheChildKeepsItsCode) {
  test::FdCapture out(STDOUT_FILENO);
  const IsolatedRun run = runIsolated(
      {}, [](int) {
        std::printf("Constraint 1 is empty!\n");  // buffered: exit() must still flush it
        std::exit(206);
      },
      false);
  expectExited(run, 206, "Constraint 1 is empty!\n", "", out.text());
  EXPECT_NE(describeEnd(run).find("exited with code 206"), std::string::npos);
}

TEST(Isolation, ExceptionInTheChildIsAnExitCode) {
  const IsolatedRun run = runIsolated({}, [](int) { throw std::runtime_error("boom"); }, false);
  EXPECT_TRUE(run.exited);
  EXPECT_EQ(run.exitCode, kChildBodyThrew);
}

TEST(Isolation, LargeOutputDoesNotDeadlock) {
  const IsolatedRun run = runIsolated(
      {}, [](int fd) {
        const std::string line(1000, 'x');
        for (int i = 0; i < 1000; ++i) std::printf("%s\n", line.c_str());
        send(fd, std::string(200000, 'r'));
      },
      false);
  ASSERT_TRUE(run.exited && run.exitCode == 0) << describeEnd(run);
  EXPECT_EQ(run.output.size(), 1001u * 1000u);
  EXPECT_EQ(run.result.size(), 200000u);
}

TEST(Isolation, ForwardsOutputToStderrWhenAsked) {
  test::FdCapture out(STDOUT_FILENO);
  test::FdCapture err(STDERR_FILENO);
  const IsolatedRun run = runIsolated({}, [](int) { std::printf("progress\n"); }, true);
  const std::string printedOut = out.text();
  const std::string printedErr = err.text();
  EXPECT_EQ(run.output, "progress\n");
  EXPECT_EQ(printedOut, "");
  EXPECT_EQ(printedErr, "progress\n");
}

TEST(Isolation, ParentStdoutBufferIsNotDuplicated) {
  test::FdCapture out(STDOUT_FILENO);
  std::printf("parent line\n");  // still in the parent's stdio buffer at fork time
  const IsolatedRun run = runIsolated({}, [](int) { std::printf("child line\n"); }, false);
  const std::string printed = out.text();
  EXPECT_EQ(run.output, "child line\n");
  EXPECT_EQ(printed, "parent line\n");
}

}  // namespace
}  // namespace obsctl::solver::detail
