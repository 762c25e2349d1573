#include <iostream>

#include "cli/commands.hpp"
#include "cli/exit_codes.hpp"
#include "cli/report.hpp"

namespace obsctl::cli {

// The README's first command. It says only what it did: the firmware, simavr and
// plotting stages join it as they are built.
int runDemo(const std::string& specPath, const std::string& auditGainsPath, const std::string& outDir,
            const CommonOptions& common) {
  std::cout << "== 1. synthesis and exact verification of new gains\n";
  SynthSummary designed;
  const int synth = runSynth(specPath, outDir, common, &designed);
  std::cout << "\n== 2. audit of the published gains (" << auditGainsPath << ")\n";
  VerifySummary audited;
  runVerify(specPath, auditGainsPath, common, &audited);
  std::cout << "\n== summary\n";
  if (synth == exit_code::ok) {
    std::cout << "  synthesis: certified at all " << designed.vertices << " vertices (smallest proven relative margin "
              << designed.minRelativeMargin << "), written to " << outDir << "\n"
              << "    K = " << formatMatrix(designed.K, 4) << "\n"
              << "    L = " << formatMatrix(designed.L, 4) << "\n"
              << "    cost bound J <= " << designed.costBound << "\n";
  } else {
    std::cout << "  synthesis: FAILED (exit " << synth << "), nothing written\n";
  }
  std::cout << "  paper gains: controller " << (audited.controller ? "certified" : "NOT certified") << ", observer "
            << (audited.observer ? "certified" : "NOT certified");
  if (!audited.worstObserverVertex.empty())
    std::cout << " (at " << audited.worstObserverVertex << " A - L G has an eigenvalue with real part "
              << audited.worstObserverAbscissa << ")";
  std::cout << "\n";
  std::cout << "  not yet part of this run: simavr runs of the firmware, comparison with the host reference, plots\n";
  return synth;
}

}  // namespace obsctl::cli
