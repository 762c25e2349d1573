// Where `obsctl synth` spends its time on a spec (default: the robot), phase by phase:
// runs its stages (synth_run::synthesize) N times (their text discarded, the files written
// to a temporary directory) and prints each phase's median wall and CPU time (CPU including the solver's
// child processes) and its LMI solves. Figures in docs/benchmarks.md, "Synthesis by phase".
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "synth_run/synth_run.hpp"

namespace {

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.empty() ? 0.0 : v[v.size() / 2];
}

}  // namespace

int main(int argc, char** argv) {
  const std::string spec = argc > 1 ? argv[1] : OBSCTL_SOURCE_DIR "/specs/flexible_joint.toml";
  const int runs = argc > 2 ? std::max(1, std::atoi(argv[2])) : 5;
  char dir[] = "/tmp/obsctl-synth-phases-XXXXXX";
  if (::mkdtemp(dir) == nullptr) {
    std::perror("mkdtemp");
    return 1;
  }
  std::vector<std::string> order;
  std::map<std::string, std::vector<double>> wall, cpu;
  std::map<std::string, int> solves;
  std::vector<double> totalWall, totalCpu;
  for (int r = 0; r < runs; ++r) {
    std::ostringstream discard;
    const obsctl::synth_run::SynthResult summary = obsctl::synth_run::synthesize({spec, dir, {}, false}, discard);
    if (summary.status != obsctl::synth_run::SynthStatus::written) {
      std::cerr << "synth_phases: obsctl synth " << spec << ": " << summary.refusal << "\n";
      return 1;
    }
    double w = 0.0, c = 0.0;
    for (const obsctl::util::PhaseTime& p : summary.phases) {
      if (!wall.count(p.name)) order.push_back(p.name);
      wall[p.name].push_back(1e3 * p.wallSeconds);
      cpu[p.name].push_back(1e3 * p.cpuSeconds);
      solves[p.name] = p.solves;
      w += p.wallSeconds;
      c += p.cpuSeconds;
    }
    totalWall.push_back(1e3 * w);
    totalCpu.push_back(1e3 * c);
  }
  std::printf("obsctl synth %s, median of %d runs\n", spec.c_str(), runs);
  std::printf("| phase | wall ms | CPU ms incl. solver | LMI solves |\n| --- | --- | --- | --- |\n");
  int allSolves = 0;
  for (const std::string& name : order) {
    std::printf("| %s | %.1f | %.1f | %d |\n", name.c_str(), median(wall[name]), median(cpu[name]), solves[name]);
    allSolves += solves[name];
  }
  std::printf("| total | %.1f | %.1f | %d |\n", median(totalWall), median(totalCpu), allSolves);
  std::remove((std::string(dir) + "/gains.json").c_str());
  std::remove((std::string(dir) + "/obsctl_gains.h").c_str());
  std::remove((std::string(dir) + "/firmware.json").c_str());
  ::rmdir(dir);
  return 0;
}
