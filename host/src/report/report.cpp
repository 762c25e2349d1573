#include "report/report.hpp"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <ostream>

#include "codegen/firmware_build.hpp"
#include "reference/discrete_reference.hpp"
#include "reference/temp_dir.hpp"
#include "solver/linear_algebra_libraries.hpp"
#include "report/corrections.hpp"
#include "report/design_claims.hpp"
#include "report/markdown.hpp"
#include "report/noise_claims.hpp"
#include "report/paper_claims.hpp"
#include "report/scenario_claims.hpp"
#include "report/table_claims.hpp"
#include "spec/input_error.hpp"
#include "util/atomic_file.hpp"
#include "util/sha256.hpp"

namespace obsctl::report {
namespace {

namespace fs = std::filesystem;

const char* const markdownName = "paper-reproduction.md";
const char* const figureFolder = "paper-reproduction";

// The shortest decimal that reads back as the same double: what a user would type.
std::string exactText(double v) {
  if (v == std::floor(v) && std::fabs(v) < 1e15) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.0f", v);
    return buf;
  }
  for (int digits = 1; digits < 17; ++digits) {
    const std::string s = formatNumber(v, digits);
    if (std::strtod(s.c_str(), nullptr) == v) return s;
  }
  return formatNumber(v, 17);
}

std::string valuesText(const std::vector<double>& values) {
  std::string s;
  for (double v : values) s += (s.empty() ? "" : ",") + exactText(v);
  return s;
}

// The firmware as flashed (the HEX beside the ELF): the ELF's debug sections may name the
// folder it was built in, which says nothing about what runs.
std::string firmwareImage(const std::string& elf) {
  const fs::path hex = fs::path(elf).replace_extension(".hex");
  return fs::exists(hex) ? hex.string() : elf;
}

std::vector<double> defaultValues(const PaperClaims& paper) {
  std::vector<double> v{paper.gamma};
  for (double g : paper.table1Gamma)
    if (g != paper.gamma) v.push_back(g);
  return v;
}

// Every input's bytes, each behind its name and length so that no two sets of inputs hash
// alike, and the options that change the output.
std::string inputsHash(const std::vector<std::pair<std::string, std::string>>& files, const std::string& options) {
  std::string all;
  for (const auto& [name, path] : files) {
    const std::string bytes = readFile(path);
    all += name + "\n" + std::to_string(bytes.size()) + "\n" + bytes;
  }
  return sha256Hex(all + "options\n" + options);
}

}  // namespace

std::string commandLine(const ReportOptions& o) {
  std::string s = "obsctl report -o " + o.outDir + " --claims " + o.claimsPath + " --spec " + o.designSpec +
                  " --table-spec " + o.tableSpec + " --elf " + o.elf + " --seconds " + exactText(o.seconds);
  if (!o.values.empty()) s += " --values " + valuesText(o.values);
  return s;
}

ReportFiles generateReport(const ReportOptions& given, std::ostream& log) {
  ReportOptions o = given;
  if (!(std::isfinite(o.seconds) && o.seconds > 0.0))
    throw InputError("command line", "--seconds", "must be a positive finite number of seconds");
  for (double v : o.values)
    if (!std::isfinite(v)) throw InputError("command line", "--values", "values must be finite");
  // Before the long stages: the firmware stage needs the ELF at the end.
  if (!fs::exists(o.elf)) throw InputError(o.elf, "--elf", "no such firmware ELF (build the target obsctl_firmware)");
  const PaperClaims paper = loadPaperClaims(o.claimsPath);
  if (o.values.empty()) o.values = defaultValues(paper);

  const auto solver = solver::makeCsdpSolver();
  const solver::LinearAlgebraLibraries blasLapack = solver::linkedLinearAlgebra();
  solver::SdpOptions sdp;
  sdp.verbose = o.verbose;

  // Each section is checked as soon as it is built, so a claim without its value stops the
  // run before the longer stages.
  std::vector<Section> sections;
  const auto add = [&sections](Section s) {
    s.claims.requireComplete();
    sections.push_back(std::move(s));
  };
  log << "report: the example " << o.designSpec << ": cost weight, audit of " << paper.gainsPath << ", synthesis\n";
  const DesignFacts design = measureDesign(o.designSpec, paper, *solver, sdp, o.seconds);
  for (Section& s : designSections(design, paper)) add(std::move(s));
  log << "report: the noise scenarios as polytope coordinates for the shipped design\n";
  add(noiseSection(design, *solver, sdp));
  log << "report: Table I, " << o.tableSpec << " over gamma = " << valuesText(o.values) << "\n";
  const sweep::SweepResult table = measureTable(o.tableSpec, o.values, *solver, sdp, log);
  add(tableSection(table, paper));
  log << "report: the firmware " << o.elf << " under simavr, " << o.seconds << " simulated s per scenario\n";
  const reference::TempDir work("obsctl-report");
  std::string designHeader;
  if (design.run.certified()) {
    work.write("design/obsctl_gains.h", codegen::firmwareBuild(design.spec, design.run.design.K, design.run.design.L).header);
    designHeader = (work.path() / "design" / "obsctl_gains.h").string();
  }
  const ScenarioFacts scenarios =
      measureScenarios(o.designSpec, o.elf, o.seconds, paper, designHeader, work.path().string(), log);
  std::vector<std::string> figureNames;
  for (const FigureFacts& f : scenarios.figures) figureNames.push_back(figureFileName(f));
  add(scenarioSection(scenarios, figureFolder, figureNames));
  add(correctionsSection(design, table, paper));

  ReportHeader header;
  header.title = "The paper, reproduced: observer-based guaranteed-cost control of the flexible-joint robot";
  header.command = commandLine(o);
  header.source = paper.source;
  header.claimsPath = o.claimsPath;
  const std::vector<std::pair<std::string, std::string>> inputs{
      {"quotations", o.claimsPath},       {"published gains", paper.gainsPath},
      {"robot spec", o.designSpec},       {"Table I spec", o.tableSpec},
      {"firmware image", firmwareImage(o.elf)},            {"firmware gains", scenarios.gainsSource},
      {"firmware header", scenarios.headerPath},
      // CSDP's last digits, and so the margins printed here, depend on these two files.
      {"BLAS", blasLapack.blas},          {"LAPACK", blasLapack.lapack}};
  for (const auto& [name, path] : inputs) header.inputs.push_back(name + ": `" + path + "`");
  header.inputs.push_back("options: `--seconds " + exactText(o.seconds) + " --values " + valuesText(o.values) + "`");
  header.inputsSha256 = inputsHash(inputs, header.inputs.back());
  const std::string markdown = renderMarkdown(header, sections);  // refuses a claim without its value

  // Everything is measured and rendered: only now is anything written.
  ReportFiles files;
  const fs::path figureDir = fs::path(o.outDir) / figureFolder;
  fs::create_directories(figureDir);
  for (std::size_t k = 0; k < scenarios.figures.size(); ++k) {
    const std::string target = (figureDir / figureNames[k]).string();
    writeFileAtomically(target, readFile(scenarios.figures[k].png));
    files.figures.push_back(target);
  }
  files.markdown = (fs::path(o.outDir) / markdownName).string();
  writeFileAtomically(files.markdown, markdown + "\n");
  return files;
}

}  // namespace obsctl::report
