#include <gtest/gtest.h>

#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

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

// Threads in the parent that forks are how a child hangs (solver/isolation.hpp): the runs
// are parallel children of one single-threaded parent, and each result keeps its index.
TEST(IsolationMany, RunsInParallelFromOneThreadAndKeepsTheOrder) {
  const std::filesystem::path meet = std::filesystem::path(OBSCTL_BINARY_DIR) / "isolation_many_meet";
  std::filesystem::remove_all(meet);
  std::filesystem::create_directories(meet);
  std::vector<std::size_t> started;
  const std::vector<IsolatedRun> runs = runIsolatedMany(
      5, 2,
      [&meet](std::size_t i, int fd) {
        std::size_t threads = 0;
        for ([[maybe_unused]] const auto& task :
             std::filesystem::directory_iterator("/proc/" + std::to_string(::getppid()) + "/task"))
          ++threads;
        if (i == 1) std::ofstream(meet / "one") << "here";
        bool metOne = false;
        // Child 0 waits (at most 20 s) for child 1, which can only start beside it if two
        // children run at once.
        for (int k = 0; i == 0 && k < 2000 && !(metOne = std::filesystem::exists(meet / "one")); ++k)
          ::usleep(10000);
        if (i == 3) std::exit(7);
        if (i == 4) std::raise(SIGKILL);
        std::printf("child %zu\n", i);
        send(fd, std::to_string(i) + " threads " + std::to_string(threads) + (metOne ? " met" : ""));
      },
      [&started](std::size_t i, std::size_t finished) {
        EXPECT_LE(finished, i);
        started.push_back(i);
      },
      false);
  ASSERT_EQ(runs.size(), 5u);
  EXPECT_EQ(started, (std::vector<std::size_t>{0, 1, 2, 3, 4}));
  expectExited(runs[0], 0, "child 0\n", "0 threads 1 met", "");
  expectExited(runs[1], 0, "child 1\n", "1 threads 1", "");
  expectExited(runs[2], 0, "child 2\n", "2 threads 1", "");
  expectExited(runs[3], 7, "", "", "");
  EXPECT_FALSE(runs[4].exited);
  EXPECT_EQ(runs[4].signal, SIGKILL);
  std::filesystem::remove_all(meet);
}

TEST(IsolationMany, LargeOutputsOfSeveralChildrenDoNotDeadlock) {
  const std::vector<IsolatedRun> runs = runIsolatedMany(
      3, 3,
      [](std::size_t i, int fd) {
        const std::string line(1000, static_cast<char>('a' + i));
        for (int k = 0; k < 500; ++k) std::printf("%s\n", line.c_str());
        send(fd, std::string(100000 + i, 'r'));
      },
      {}, false);
  for (std::size_t i = 0; i < runs.size(); ++i) {
    ASSERT_TRUE(runs[i].exited && runs[i].exitCode == 0) << describeEnd(runs[i]);
    EXPECT_EQ(runs[i].output.size(), 500u * 1001u);
    EXPECT_EQ(runs[i].output.front(), static_cast<char>('a' + i));
    EXPECT_EQ(runs[i].result.size(), 100000u + i);
  }
}

}  // namespace
}  // namespace obsctl::solver::detail
