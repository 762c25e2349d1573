#include <iostream>

#include "cli/commands.hpp"
#include "cli/exit_codes.hpp"

namespace obsctl::cli {

// The README's first command. It says only what it did: the firmware, simavr and
// plotting stages join it as they are built.
int runDemo(const std::string& specPath, const std::string& auditGainsPath, const std::string& outDir,
            const CommonOptions& common) {
  std::cout << "== 1. synthesis and exact verification of new gains\n";
  const int synth = runSynth(specPath, outDir, common);
  std::cout << "\n== 2. audit of the published gains (" << auditGainsPath << ")\n";
  const int audit = runVerify(specPath, auditGainsPath, common);
  std::cout << "\n== summary\n";
  std::cout << "  synthesis:  " << (synth == exit_code::ok ? "certified gains written to " + outDir : "FAILED (exit " + std::to_string(synth) + ")") << "\n";
  std::cout << "  paper gains: " << (audit == exit_code::ok ? "certified" : "not certified (see section 2)") << "\n";
  std::cout << "  not yet part of this run: firmware build, simavr runs, plots\n";
  return synth;
}

}  // namespace obsctl::cli
