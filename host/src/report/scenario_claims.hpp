// The paper's three noise scenarios (Figs. 1-3): the firmware ELF under simavr against the
// host reference (demo/firmware_stage.hpp, as `obsctl demo --elf` runs it), and each figure
// redrawn from the firmware's own samples.
#pragma once

#include <iosfwd>
#include <string>
#include <vector>

#include "demo/firmware_stage.hpp"
#include "report/paper_claims.hpp"
#include "report/section.hpp"

namespace obsctl::report {

// The estimation error of one state in a firmware run.
struct EstimateFacts {
  double initial = 0.0;      // |x_i(0) - xhat_i(0)|
  double finalMax = 0.0;     // max |x_i - xhat_i| over the last tenth of the run
  double settleSeconds = 0.0;  // the last time |x_i - xhat_i| exceeds 5 % of initial
  double seconds = 0.0;      // the run's last sample time
};

struct FigureFacts {
  const PaperFigure* paper = nullptr;
  const demo::ScenarioResult* run = nullptr;
  EstimateFacts estimate;
  std::string applied;  // what the generated header says the loop applies for this scenario
  std::string png;      // the redrawn figure, as written in the work folder
};

struct ScenarioFacts {
  std::string elf, headerPath, gainsSource;
  demo::FirmwareStage stage;
  std::vector<FigureFacts> figures;
};

// Runs the firmware stage in workDir (every scenario); designHeader is the obsctl_gains.h of
// the report's own design, to say whether the firmware carries exactly those gains. Throws
// InputError, demo::PlotError, run::RunFailure, reference::CompileError.
ScenarioFacts measureScenarios(const std::string& specPath, const std::string& elf, double seconds,
                               const PaperClaims& paper, const std::string& designHeader, const std::string& workDir,
                               std::ostream& log);

// figureDir: where the figures will be, relative to the markdown file.
Section scenarioSection(const ScenarioFacts& facts, const std::string& figureDir,
                        const std::vector<std::string>& figureNames);

// The file name each redrawn figure gets in the report's figure folder.
std::string figureFileName(const FigureFacts& f);

}  // namespace obsctl::report
