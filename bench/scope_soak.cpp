// The scope under an hour of rows, compressed: a ScopeFeed and its server on loopback, fed
// the rows of `seconds` of a `rate` Hz stream (default an hour at 1 kHz) as fast as the
// logger's thread can write them, paced to `pace` rows per wall second so a page can keep
// up (0: unpaced). Prints `scope: URL` first, so a browser can watch (bench/scope_soak.py),
// then the logger's cost per row and this process's resident memory as it goes.
//   scope_soak [seconds=3600] [rate=1000] [pace=20000]
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <string>
#include <thread>

#include "scope/scope_feed.hpp"
#include "scope/scope_server.hpp"

namespace {

long residentKb() {
  std::ifstream status("/proc/self/status");
  std::string line;
  while (std::getline(status, line))
    if (line.rfind("VmRSS:", 0) == 0) return std::atol(line.c_str() + 6);
  return -1;
}

}  // namespace

int main(int argc, char** argv) {
  using Clock = std::chrono::steady_clock;
  const double seconds = argc > 1 ? std::atof(argv[1]) : 3600.0;
  const double rate = argc > 2 ? std::atof(argv[2]) : 1000.0;
  const double pace = argc > 3 ? std::atof(argv[3]) : 20000.0;
  const auto rows = static_cast<std::uint64_t>(seconds * rate);

  obsctl::scope::ScopeFeed feed;
  obsctl::scope::ServerOptions options;
  options.bind.port = 0;
  obsctl::scope::ScopeServer server(feed, options);
  feed.onLayout(4, 1, 2, rate);
  std::cout << "scope: " << server.url() << std::endl;
  std::cout << "rss_kb_start " << residentKb() << std::endl;
  // Wait for a page (or not: stdin closed at once runs it without one).
  std::string go;
  std::getline(std::cin, go);

  obsctl::trajectory::Sample s;
  s.x.assign(4, 0.0);
  s.xhat.assign(4, 0.0);
  s.u.assign(1, 0.0);
  s.y.assign(2, 0.0);
  const auto begin = Clock::now();
  double inFeed = 0.0;  // seconds spent inside onSample, the logger's cost
  for (std::uint64_t k = 0; k < rows; ++k) {
    s.seq = static_cast<std::uint32_t>(k);
    s.step = static_cast<std::uint32_t>(k);
    s.t = static_cast<double>(k) / rate;
    for (std::size_t i = 0; i < 4; ++i) {
      s.x[i] = std::sin(s.t * (i + 1));
      s.xhat[i] = s.x[i] * 0.99;
    }
    s.u[0] = -s.x[0];
    s.y = {s.x[0], s.x[2]};
    const auto a = Clock::now();
    feed.onSample(s);
    inFeed += std::chrono::duration<double>(Clock::now() - a).count();
    if (k % 1000 == 0) {
      obsctl::link::LinkCounters c;
      c.frames = c.samples = k + 1;
      feed.onCounters(c, s.t);
    }
    if (pace > 0) {
      const auto due = begin + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>((k + 1) / pace));
      if ((k + 1) % 1000 == 0) std::this_thread::sleep_until(due);
    }
    if ((k + 1) % (rows / 4 == 0 ? 1 : rows / 4) == 0)
      std::cout << "rows " << (k + 1) << " rss_kb " << residentKb() << " logger_ns_per_row "
                << 1e9 * inFeed / static_cast<double>(k + 1) << std::endl;
  }
  // The page drains what the ring still holds; a line on stdin (or its end) ends the stream.
  std::cout << "pushed" << std::endl;
  std::getline(std::cin, go);
  feed.close();
  std::cout << "done" << std::endl;
  return 0;
}
