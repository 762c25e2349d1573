// obsctl campaign: a shard of a campaign's runs (skipping those with a record), one run
// replayed alone, or the merge of every record into the summary (docs/campaigns.md).
#include <cstdlib>
#include <filesystem>
#include <map>
#include <iostream>
#include <memory>
#include <optional>

#include "campaign/campaign_file.hpp"
#include "campaign/engine.hpp"
#include "campaign/firmware_engine.hpp"
#include "campaign/merge.hpp"
#include "campaign/record.hpp"
#include "campaign/shard.hpp"
#include "campaign/threads.hpp"
#include "cli/commands.hpp"
#include "cli/exit_codes.hpp"
#include "demo/gnuplot.hpp"
#include "reference/c_compiler.hpp"
#include "spec/input_error.hpp"
#include "spec/noise_scenarios.hpp"
#include "trajectory/trajectory.hpp"
#include "util/atomic_file.hpp"

namespace obsctl::cli {
namespace {

namespace fs = std::filesystem;

// A folder of this process's, removed with everything in it when it goes.
struct TempFolder {
  std::string path;
  TempFolder() {
    std::string pattern = (fs::temp_directory_path() / "obsctl-campaign-XXXXXX").string();
    if (::mkdtemp(pattern.data()) == nullptr) throw std::runtime_error("cannot make a temporary folder in " + fs::temp_directory_path().string());
    path = pattern;
  }
  ~TempFolder() {
    std::error_code ignored;
    fs::remove_all(path, ignored);
  }
  TempFolder(const TempFolder&) = delete;
  TempFolder& operator=(const TempFolder&) = delete;
};

std::string replayCommand(const std::string& campaignPath, long index) {
  return "obsctl campaign " + campaignPath + " --run " + std::to_string(index) + " --csv run-" + std::to_string(index) + ".csv";
}

int runShard(const campaign::Campaign& c, const std::string& campaignPath, const CampaignOptions& o) {
  const campaign::Shard shard = campaign::resolveShard(o.index, o.count, c.runs);
  // The gains are read (and the loop compiled) before the results folder is made: bad
  // gains leave nothing behind.
  const std::string builds = o.buildsDir.empty() ? (fs::path(o.outDir) / "firmware").string() : o.buildsDir;
  const std::unique_ptr<campaign::Backend> engine = campaign::makeBackend(c, o.compiler, builds);
  fs::create_directories(fs::path(o.outDir) / "runs");
  const int n = engine->spec().n();
  long ran = 0, skipped = 0, failed = 0;
  std::cout << "campaign: " << c.path << ", shard " << shard.index << " of " << shard.count << " (index from " << shard.source
            << "): runs " << shard.begin << " .. " << shard.end - 1 << " of " << c.runs << ", backend " << c.backend << "\n";
  for (long i = shard.begin; i < shard.end; ++i) {
    const std::string path = campaign::recordPath(o.outDir, i);
    if (campaign::readRecord(c, n, path)) {
      ++skipped;
      continue;
    }
    const campaign::Record r = engine->run(engine->draw(i));
    writeFileAtomically(path, campaign::formatRecord(c, r));
    ++ran;
    if (!r.converged) {
      ++failed;
      std::cout << "  run " << i << " (" << r.in.scenario << "): not converged, final |x| " << r.finalX
                << "; replay: " << replayCommand(campaignPath, i) << "\n";
    }
  }
  std::cout << "campaign: shard " << shard.index << " of " << shard.count << ": " << ran << " run, " << skipped
            << " skipped (record present), " << failed << " of those run not converged -> " << (fs::path(o.outDir) / "runs").string()
            << "\n";
  if (const auto* fw = dynamic_cast<const campaign::FirmwareEngine*>(engine.get()))
    std::cout << "campaign: firmware: " << fw->builds() << " built, " << fw->reused() << " found built in "
              << builds << "\n";
  return exit_code::ok;
}

int replay(const campaign::Campaign& c, const CampaignOptions& o) {
  if (*o.run < 0 || *o.run >= c.runs)
    throw InputError("command line", "--run", std::to_string(*o.run) + " is not a run of " + c.path + " (0.." + std::to_string(c.runs - 1) + ")");
  // The simavr backend's firmware builds: --builds, else the results folder's when one is
  // given, else a temporary folder's.
  std::optional<TempFolder> scratch;
  if (o.buildsDir.empty() && o.outDir.empty() && c.backend == "simavr") scratch.emplace();
  const std::string builds =
      !o.buildsDir.empty() ? o.buildsDir : scratch ? scratch->path : (fs::path(o.outDir) / "firmware").string();
  const std::unique_ptr<campaign::Backend> engine = campaign::makeBackend(c, o.compiler, builds);
  trajectory::Trajectory t;
  const campaign::Record r = engine->run(engine->draw(*o.run), o.csvPath.empty() ? nullptr : &t);
  std::cout << campaign::formatRecord(c, r);
  if (!o.csvPath.empty()) {
    trajectory::writeCsv(o.csvPath, t);
    std::cout << "wrote " << o.csvPath << " (" << t.samples.size() << " steps)\n";
  }
  return exit_code::ok;
}

int merge(const campaign::Campaign& c, const std::string& campaignPath, const CampaignOptions& o) {
  const Spec spec = loadSpec(c.specPath);
  std::vector<campaign::Record> records;
  long missing = 0, first = -1;
  for (long i = 0; i < c.runs; ++i) {
    auto r = campaign::readRecord(c, spec.n(), campaign::recordPath(o.outDir, i));
    if (!r) {
      if (first < 0) first = i;
      ++missing;
      continue;
    }
    if (r->in.index != i) throw InputError(campaign::recordPath(o.outDir, i), "index", "holds run " + std::to_string(r->in.index));
    records.push_back(std::move(*r));
  }
  if (missing > 0)
    throw InputError((fs::path(o.outDir) / "runs").string(), "",
                     std::to_string(missing) + " of " + std::to_string(c.runs) + " runs have no record (the first is run " +
                         std::to_string(first) + "): run the campaign's shards again to finish them");
  const std::optional<demo::Gnuplot> gnuplot = demo::findGnuplot();
  if (!gnuplot) throw demo::PlotError("gnuplot not found on PATH (Debian: apt-get install gnuplot-nox; see scripts/install-deps.sh)");
  std::map<std::string, bool> onF;
  for (const NoiseScenario& s : noiseScenarios()) onF[s.name] = s.onF;
  const campaign::MergeOutput m =
      campaign::mergeRecords(c, records, campaignPath, gnuplot->terminal, campaign::readCertificate(c.gainsPath, spec), onF);
  for (const auto& [name, text] : m.plotFiles) writeFileAtomically((fs::path(o.outDir) / name).string(), text);
  for (const std::string& p : m.plots) demo::runGnuplot(*gnuplot, o.outDir, p + ".gp", p + ".png");
  writeFileAtomically((fs::path(o.outDir) / "results.csv").string(), m.csv);
  writeFileAtomically((fs::path(o.outDir) / "summary.md").string(), m.markdown);
  std::cout << "campaign: merged " << m.runs << " runs, " << m.converged << " converged -> "
            << (fs::path(o.outDir) / "summary.md").string() << ", results.csv and " << m.plots.size() << " plots\n";
  return exit_code::ok;
}

}  // namespace

int runCampaign(const std::string& campaignPath, const CampaignOptions& options, const CommonOptions& common) {
  (void)common;
  campaign::useOneBlasThread();
  const int modes = (options.merge ? 1 : 0) + (options.run ? 1 : 0);
  if (modes > 1) throw InputError("command line", "--merge", "and --run exclude each other");
  if (options.run && (options.index || options.count))
    throw InputError("command line", "--run", "replays one run: no --index or --count");
  if (options.merge && (options.index || options.count))
    throw InputError("command line", "--merge", "reads every shard's records: no --index or --count");
  if (!options.run && options.outDir.empty()) throw InputError("command line", "-o", "the results folder is required");
  if (!options.run && !options.csvPath.empty()) throw InputError("command line", "--csv", "needs --run");
  const campaign::Campaign c = campaign::loadCampaign(campaignPath, options.gainsPath);
  // What a replay command names: the campaign as given, and the gains when not its own.
  const std::string replayed = campaignPath + (options.gainsPath.empty() ? "" : " --gains " + options.gainsPath);
  try {
    if (options.merge) return merge(c, replayed, options);
    if (options.run) return replay(c, options);
    return runShard(c, replayed, options);
  } catch (const reference::CompileError& e) {
    std::cerr << "obsctl: campaign: " << e.what() << "\n";
    return exit_code::internal;
  } catch (const demo::PlotError& e) {
    std::cerr << "obsctl: campaign: " << e.what() << "\n";
    return exit_code::internal;
  }
}

}  // namespace obsctl::cli
