// step_bench: the dense float baseline step against the shipped step, both on the AVR under
// simavr (firmware/bench/step_bench.c, built twice by `make -f Makefile.avr step-bench`),
// each against the host double reference of the same spec and gains at the same rate.
// Per step variant: cycles per step (worst and mean over 10 s of every scenario, Timer1,
// no interrupts), the highest rate it sustains at 80 % of the tick (its worst step alone,
// and with the build rule's allowance for the tick interrupt around it), flash and static RAM of the bench program, and the
// worst |chip - double| / peak over every signal and scenario; then the ratio.
//
// usage: step_bench SPEC GAINS_JSON DENSE_ELF SHIPPED_ELF ALLOWANCE_CYCLES
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "budget/step_budget.hpp"
#include "io/gains_file.hpp"
#include "reference/discrete_reference.hpp"
#include "simavr/simulator.hpp"
#include "spec/noise_scenarios.hpp"
#include "spec/spec.hpp"
#include "util/atomic_file.hpp"

namespace {

constexpr double kClock = 16e6;
constexpr double kStepShare = 0.8;

struct Timing {
  unsigned min = 0, max = 0, mean = 0;
};

struct ChipRun {
  std::map<int, Timing> timing;                                          // scenario ->
  std::map<int, std::map<std::uint32_t, std::vector<float>>> samples;    // scenario -> step -> values
};

ChipRun runChip(const std::string& elf) {
  obsctl::sim::SimOptions o;
  o.mcu = "atmega328p";
  o.frequencyHz = static_cast<std::uint32_t>(kClock);
  o.keepTxBytes = false;
  o.keepFrames = false;
  obsctl::sim::Simulator sim(elf, o);
  std::string text;
  bool end = false;
  sim.onByte([&](const obsctl::sim::UartByte& b) {
    text.push_back(static_cast<char>(b.value));
    if (text.size() >= 4 && text.compare(text.size() - 4, 4, "end\n") == 0) end = true;
  });
  sim.runUntil([&] { return end || !sim.running(); }, sim.cyclesFor(3600.0));
  if (!end) throw std::runtime_error(elf + ": did not finish");
  ChipRun run;
  std::istringstream in(text);
  std::string line;
  while (std::getline(in, line)) {
    std::istringstream l(line);
    std::string tag;
    l >> tag;
    if (tag == "T") {
      int s;
      Timing t;
      l >> s >> t.min >> t.max >> t.mean;
      run.timing[s] = t;
    } else if (tag == "S") {
      int s;
      std::uint32_t k;
      l >> s >> k;
      std::vector<float> v;
      std::string hex;
      while (l >> hex) {
        const std::uint32_t bits = static_cast<std::uint32_t>(std::stoul(hex, nullptr, 16));
        float f;
        std::memcpy(&f, &bits, sizeof f);
        v.push_back(f);
      }
      run.samples[s][k] = v;
    }
  }
  return run;
}

// flash = .text + .data, static RAM = .data + .bss, as Makefile.avr's size target.
std::pair<unsigned, unsigned> sizes(const std::string& elf) {
  const std::string cmd = "avr-size -A '" + elf + "'";
  FILE* p = popen(cmd.c_str(), "r");
  if (!p) throw std::runtime_error("avr-size failed");
  char buf[256];
  unsigned text = 0, data = 0, bss = 0;
  while (std::fgets(buf, sizeof buf, p)) {
    char name[64];
    unsigned size;
    if (std::sscanf(buf, "%63s %u", name, &size) == 2) {
      if (!std::strcmp(name, ".text")) text = size;
      if (!std::strcmp(name, ".data")) data = size;
      if (!std::strcmp(name, ".bss")) bss = size;
    }
  }
  pclose(p);
  return {text + data, data + bss};
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 6) {
    std::fprintf(stderr, "usage: %s SPEC GAINS_JSON DENSE_ELF SHIPPED_ELF STEP_CYCLES_RUN\n", argv[0]);
    return 2;
  }
  try {
    const obsctl::Spec spec = obsctl::loadSpec(argv[1]);
    const obsctl::io::Gains g = obsctl::io::readGains(argv[2], spec.n(), spec.m(), spec.p());
    const obsctl::reference::DiscreteReference ref(spec, g.K, g.L, obsctl::reference::Precision::Double);
    const double rate = spec.firmware.rateHz;
    const auto steps = static_cast<std::uint32_t>(std::lround(10.0 * rate));
    // The tick's latency, as step_cycles.elf printed it under simavr (Makefile.avr's budget run).
    const auto allowance = static_cast<unsigned>(obsctl::budget::readStepCycles(obsctl::readFile(argv[5]), argv[5]).latency);
    const std::vector<std::string>& names = obsctl::noiseScenarioNames();
    std::vector<std::string> label;  // wire order: x, xhat, u, y
    for (int i = 1; i <= spec.n(); ++i) label.push_back("x" + std::to_string(i));
    for (int i = 1; i <= spec.n(); ++i) label.push_back("xhat" + std::to_string(i));
    for (int i = 1; i <= spec.m(); ++i) label.push_back("u" + std::to_string(i));
    for (int i = 1; i <= spec.p(); ++i) label.push_back("y" + std::to_string(i));
    struct Row {
      std::string name;
      unsigned worst = 0, mean = 0;
      double err = 0;
      std::string errAt;
      unsigned flash = 0, ram = 0;
    };
    std::vector<Row> rows;
    for (int variant = 0; variant < 2; ++variant) {
      const std::string elf = argv[3 + variant];
      const ChipRun chip = runChip(elf);
      Row row;
      row.name = variant == 0 ? "dense float, avr-libc sin (baseline)" : "shipped step";
      double meanSum = 0;
      for (int s = 0; s < 4; ++s) {
        const auto t = chip.timing.at(s);
        row.worst = std::max(row.worst, t.max);
        meanSum += t.mean;
        const obsctl::trajectory::Trajectory r = ref.run(s, steps, 10);
        std::vector<double> peak, worst;
        for (const auto& smp : r.samples) {
          std::vector<double> v = smp.x;
          v.insert(v.end(), smp.xhat.begin(), smp.xhat.end());
          v.insert(v.end(), smp.u.begin(), smp.u.end());
          v.insert(v.end(), smp.y.begin(), smp.y.end());
          peak.resize(v.size(), 0.0);
          worst.resize(v.size(), 0.0);
          const auto it = chip.samples.at(s).find(smp.step);
          if (it == chip.samples.at(s).end() || it->second.size() != v.size())
            throw std::runtime_error(elf + ": no sample of step " + std::to_string(smp.step));
          for (std::size_t j = 0; j < v.size(); ++j) {
            peak[j] = std::max(peak[j], std::fabs(v[j]));
            worst[j] = std::max(worst[j], std::fabs(double(it->second[j]) - v[j]));
          }
        }
        for (std::size_t j = 0; j < peak.size(); ++j) {
          const double e = peak[j] > 0 ? worst[j] / peak[j] : worst[j];
          if (e > row.err) {
            row.err = e;
            row.errAt = std::string(names[s]) + ", " + label[j];
          }
        }
      }
      row.mean = static_cast<unsigned>(meanSum / 4);
      std::tie(row.flash, row.ram) = sizes(elf);
      rows.push_back(row);
    }
    std::printf("spec %s at %.0f Hz, 10 s of each scenario per step variant (simavr, Timer1, no interrupts)\n\n", argv[1],
                rate);
    std::printf("| step | worst cycles | mean cycles | highest rate (worst at 80 %%) | with the tick allowance (worst + %u) | flash | static RAM | max |chip - double| / peak |\n",
                allowance);
    std::printf("| --- | --- | --- | --- | --- | --- | --- | --- |\n");
    for (const Row& r : rows) {
      const double bare = kClock * kStepShare / r.worst;
      const double top = kClock * kStepShare / (r.worst + allowance);
      std::printf("| %s | %u | %u | %.0f Hz | %.0f Hz | %u B | %u B | %.2e (%s) |\n", r.name.c_str(), r.worst, r.mean, bare,
                  top, r.flash, r.ram, r.err, r.errAt.c_str());
    }
    std::printf("\nratio dense / shipped: worst %.2fx, mean %.2fx\n", double(rows[0].worst) / rows[1].worst,
                double(rows[0].mean) / rows[1].mean);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "step_bench: %s\n", e.what());
    return 1;
  }
  return 0;
}
