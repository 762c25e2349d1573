#include <iostream>

#include "cli/commands.hpp"
#include "cli/exit_codes.hpp"
#include "spec/run_length.hpp"
#include "pipeline/design_text.hpp"
#include "demo/firmware_stage.hpp"
#include "demo/gnuplot.hpp"
#include "demo/summary_table.hpp"
#include "reference/c_compiler.hpp"
#include "run/firmware_run.hpp"

namespace obsctl::cli {

namespace {

void printDesign(int synth, const synth_run::SynthResult& designed, const VerifySummary& audited, const std::string& outDir) {
  if (synth == exit_code::ok) {
    std::cout << "  synthesis: certified at all " << designed.vertices << " vertices (smallest proven relative margin "
              << designed.minRelativeMargin << "), written to " << outDir << "\n"
              << "    K = " << pipeline::formatMatrix(designed.K, 4) << "\n"
              << "    L = " << pipeline::formatMatrix(designed.L, 4) << "\n"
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
}

}  // namespace

// The README's first command. It says only what it did. The paper gains' audit failing is
// its content, not a failure: the exit code is synthesis's, then the firmware runs'.
int runDemo(const std::string& specPath, const std::string& auditGainsPath, const std::string& outDir,
            const DemoOptions& options, const CommonOptions& common) {
  if (!options.elf.empty()) checkSeconds(options.seconds);
  std::cout << "== 1. synthesis and exact verification of new gains\n";
  synth_run::SynthResult designed;
  const int synth = runSynth(specPath, outDir, common, &designed);
  std::cout << "\n== 2. audit of the published gains (" << auditGainsPath << ")\n";
  VerifySummary audited;
  runVerify(specPath, auditGainsPath, common, &audited);

  demo::FirmwareStage stage;
  if (!options.elf.empty()) {
    std::cout << "\n== 3. the firmware under simavr against the host reference, " << options.seconds
              << " simulated s per scenario, and plots\n";
    demo::FirmwareStageOptions fo;
    fo.specPath = specPath;
    fo.elf = options.elf;
    fo.outDir = outDir;
    fo.synthHeader = synth == exit_code::ok ? outDir + "/obsctl_gains.h" : "";
    fo.seconds = options.seconds;
    try {
      stage = demo::runFirmwareStage(fo, std::cout);
    } catch (const demo::PlotError& e) {
      std::cerr << "obsctl demo: " << e.what() << "\n";
      return exit_code::internal;
    } catch (const run::RunFailure& e) {
      std::cerr << "obsctl demo: simavr: " << e.what() << "\n";
      return exit_code::internal;
    } catch (const reference::CompileError& e) {
      std::cerr << "obsctl demo: host reference: " << e.what() << "\n";
      return exit_code::internal;
    }
  }

  std::cout << "\n== summary\n";
  printDesign(synth, designed, audited, outDir);
  if (options.elf.empty()) {
    std::cout << "  not run: the firmware under simavr, the comparison with the host reference and the plots "
                 "(give --elf FIRMWARE.elf)\n";
    return synth;
  }
  std::cout << "  firmware (" << options.elf << "), gains "
            << (stage.sameGainsAsSynth ? "identical to the synthesis above" : "from the firmware build, NOT the synthesis above")
            << ":\n"
            << demo::formatSummaryTable(stage.scenarios)
            << "  (firmware vs float: every sampled value over the common steps; vs double: max |error| / peak of the "
               "signal with the largest)\n"
            << "  everything is in " << outDir << "\n";
  if (synth != exit_code::ok) return synth;
  if (!stage.clean()) {
    std::cout << "  FAILED: a simavr run crashed, lost frames or overran\n";
    return exit_code::internal;
  }
  return exit_code::ok;
}

}  // namespace obsctl::cli
