#include "campaign/firmware_engine.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <stdexcept>

#include "campaign/tally.hpp"
#include "codegen/firmware_build.hpp"
#include "io/firmware_file.hpp"
#include "io/gains_file.hpp"
#include "reference/c_compiler.hpp"
#include "run/commands.hpp"
#include "run/firmware_run.hpp"
#include "simavr/simulator.hpp"
#include "spec/input_error.hpp"
#include "synth/cost_weight.hpp"
#include "util/atomic_file.hpp"
#include "util/sha256.hpp"

#ifndef OBSCTL_SOURCE_DIR
#error "OBSCTL_SOURCE_DIR must name the source tree (host/src/campaign/CMakeLists.txt sets it)"
#endif

namespace obsctl::campaign {
namespace {

namespace fs = std::filesystem;

// The board the campaign's firmware is built for and simavr emulates.
constexpr const char* kBoard = "duemilanove";
// Simulated seconds from power-up to START (the boot, PING and four commands take ~4 ms).
constexpr double kStartupSeconds = 0.05;

// An exclusive lock on a build folder for as long as it lives: shards of one campaign on
// one results folder may want the same firmware at once.
class FolderLock {
 public:
  explicit FolderLock(const fs::path& dir) : fd_(::open((dir / ".lock").c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644)) {
    if (fd_ < 0 || ::flock(fd_, LOCK_EX) != 0)
      throw std::runtime_error("campaign: cannot lock " + (dir / ".lock").string() + ": " + std::strerror(errno));
  }
  ~FolderLock() {
    if (fd_ >= 0) ::close(fd_);
  }
  FolderLock(const FolderLock&) = delete;
  FolderLock& operator=(const FolderLock&) = delete;

 private:
  int fd_;
};

std::string sourceDir() {
  const char* env = std::getenv("OBSCTL_SOURCE_DIR");
  const std::string dir = env != nullptr && *env != '\0' ? env : OBSCTL_SOURCE_DIR;
  if (!fs::exists(fs::path(dir) / "Makefile.avr"))
    throw InputError(env != nullptr && *env != '\0' ? "environment" : "obsctl", "OBSCTL_SOURCE_DIR",
                     "no Makefile.avr in " + dir + ": the simavr backend builds the firmware from its source tree");
  return fs::absolute(dir).string();
}

// The plant's model in the form [plant.true] gives it: A, parameters, and f read again
// with those parameters.
TruePlant truePlantOf(const Spec& spec, const Spec& plant) {
  TruePlant tp;
  tp.A = plant.A;
  tp.parameters = plant.parameters;
  symbolic::SymbolTable symbols{{}, plant.parameters};
  for (int i = 1; i <= spec.n(); ++i) symbols.variables.push_back("x" + std::to_string(i));
  for (int i = 1; i <= spec.m(); ++i) symbols.variables.push_back("u" + std::to_string(i));
  for (const std::string& text : spec.fText) tp.f.push_back(symbolic::Expression::parse(text, symbols));
  return tp;
}

void append(std::vector<std::uint8_t>& out, std::uint32_t v, int bytes) {
  for (int i = 0; i < bytes; ++i) out.push_back(static_cast<std::uint8_t>(v >> (8 * i)));
}

std::uint32_t floatBits(double v) {
  const float f = static_cast<float>(v);
  std::uint32_t bits = 0;
  std::memcpy(&bits, &f, sizeof bits);
  return bits;
}

// value * 2^frac rounded into int32, saturating: as the host fixed step enters a start.
std::uint32_t rawFixed(double v, int frac) {
  const double r = std::nearbyint(std::ldexp(v, frac));
  if (!(r < 2147483647.0)) return 0x7FFFFFFFu;
  if (!(r > -2147483648.0)) return 0x80000000u;
  return static_cast<std::uint32_t>(static_cast<std::int32_t>(r));
}

void writeSymbol(sim::Simulator& sim, const std::string& elf, const std::string& name, const std::vector<std::uint8_t>& bytes) {
  const auto at = sim.dataSymbol(name);
  if (!at) throw std::runtime_error("campaign: " + elf + " has no " + name + ": not a campaign build (Makefile.avr CAMPAIGN=1)");
  sim.writeData(*at, bytes);
}

}  // namespace

FirmwareEngine::FirmwareEngine(const Campaign& campaign, const std::string& compiler, const std::string& builds)
    : campaign_(campaign), spec_(loadSpec(campaign.specPath)), buildsDir_(builds), source_(sourceDir()) {
  const io::Gains gains = io::readGains(campaign.gainsPath, spec_.n(), spec_.m(), spec_.p());
  K_ = gains.K;
  L_ = gains.L;
  M_ = synth::makeCostWeight(spec_.design).Mplus;
  // The design firmware's formats, whatever plant a build emulates.
  if (spec_.firmware.arithmetic == "fixed")
    peaks_ = codegen::fixedPointPeaks(spec_, K_, L_, compiler);
}

std::pair<std::string, std::string> FirmwareEngine::firmwareFor(const Spec& plant) const {
  Spec s = spec_;
  s.truePlant = truePlantOf(spec_, plant);
  const codegen::FirmwareBuild build = codegen::renderFirmwareBuild(s, K_, L_, peaks_.size() > 0 ? &peaks_ : nullptr);
  const std::string& header = build.header;
  const std::string key = sha256Hex(header).substr(0, 16);
  if (const auto it = built_.find(key); it != built_.end()) return it->second;
  // Absolute: make runs in it, and BUILD_DIR and the target are read from there.
  const fs::path dir = fs::absolute(fs::path(buildsDir_) / key);
  fs::create_directories(dir / "gen");
  const FolderLock lock(dir);
  const fs::path headerPath = dir / "gen" / "obsctl_gains.h";
  const fs::path firmwarePath = dir / "gen" / "firmware.json";
  const fs::path elf = dir / "obsctl_fw.elf";
  // Rewritten only when they differ, so make rebuilds only for what changed.
  if (!fs::exists(headerPath) || readFile(headerPath.string()) != header) writeFileAtomically(headerPath.string(), header);
  const std::string firmware = io::firmwareJson(build.firmware);
  if (!fs::exists(firmwarePath) || readFile(firmwarePath.string()) != firmware)
    writeFileAtomically(firmwarePath.string(), firmware);
  const bool had = fs::exists(elf);
  try {
    reference::runCompiler({"make"},
                           {"--no-print-directory", "-s", "-f", (fs::path(source_) / "Makefile.avr").string(), "CAMPAIGN=1",
                            "BUILD_DIR=" + dir.string(), std::string("BOARD=") + kBoard, elf.string()},
                           dir);
  } catch (const reference::CompileError& e) {
    throw reference::CompileError("campaign: the firmware build in " + dir.string() + " failed (" + (dir / "compile.log").string() +
                                  "): " + e.what());
  }
  ++(had ? reused_ : builtCount_);
  return built_[key] = {elf.string(), firmwarePath.string()};
}

Record FirmwareEngine::run(const RunInputs& in, trajectory::Trajectory* trajectory) const {
  const auto [elf, firmwarePath] = firmwareFor(runPlant(spec_, campaign_, in));
  const int n = spec_.n(), m = spec_.m();
  const bool fixed = spec_.firmware.arithmetic == "fixed";

  // The run's start and amplitude in the loop's own representation.
  std::vector<std::uint8_t> x0, xhat0, amplitude;
  std::vector<int> frac;
  if (fixed) {
    // x's formats as the build streams them (firmware.json's x1..xn), the start's too.
    const io::FirmwareFile f = io::readFirmwareFile(firmwarePath);
    for (int i = 1; i <= n; ++i) {
      const io::NumberFormat& format = f.signal("x" + std::to_string(i)).format;
      if (!format.fixed) throw std::runtime_error("campaign: " + firmwarePath + ": x" + std::to_string(i) + " is not fixed-point");
      frac.push_back(format.frac);
    }
  }
  for (int i = 0; i < n; ++i) {
    append(x0, fixed ? rawFixed(in.x0(i), frac[static_cast<std::size_t>(i)]) : floatBits(in.x0(i)), 4);
    append(xhat0, fixed ? rawFixed(in.xhat0(i), frac[static_cast<std::size_t>(i)]) : floatBits(in.xhat0(i)), 4);
  }
  if (fixed)
    append(amplitude, static_cast<std::uint32_t>(static_cast<std::int16_t>(std::lrint(std::ldexp(in.amplitude, 15)))), 2);
  else
    append(amplitude, floatBits(in.amplitude), 4);

  run::FirmwareRunOptions o;
  o.elf = elf;
  o.firmwarePath = firmwarePath;
  o.seconds = kStartupSeconds + campaign_.seconds;
  const auto stride = static_cast<std::uint32_t>(campaign_.decimation);
  o.commands = {run::parseCommand("scenario=" + in.scenario), run::parseCommand("reset"),
                run::parseCommand("decimation=" + std::to_string(stride)), run::parseCommand("start")};
  o.afterPing = [&](sim::Simulator& sim) {
    writeSymbol(sim, elf, "obsctl_start_x0", x0);
    writeSymbol(sim, elf, "obsctl_start_xhat0", xhat0);
    writeSymbol(sim, elf, "obsctl_start_amplitude", amplitude);
    writeSymbol(sim, elf, "obsctl_start_set", {1});
  };
  const run::FirmwareRun fw = run::runFirmware(o);
  const std::string replay = " (run " + std::to_string(in.index) + ", " + elf + ")";
  for (const run::CommandReply& r : fw.replies)
    if (!r.reply || r.refused) throw std::runtime_error("campaign: the firmware did not take " + r.command + replay);
  if (fw.summary.crashed || fw.summary.corrupt != 0 || fw.summary.seqGaps != 0 || fw.summary.dropped != 0)
    throw std::runtime_error("campaign: the firmware run was not clean: " + run::formatSummary(fw.summary) + replay +
                             (fw.summary.dropped != 0 ? "; a larger decimation streams fewer samples" : ""));

  const auto steps = static_cast<std::uint32_t>(std::llround(campaign_.seconds * spec_.firmware.rateHz));
  const double dt = 1.0 / spec_.firmware.rateHz;
  Tally tally(M_, n, m, dt, campaign_.band * in.x0.norm(), stride);
  if (trajectory != nullptr) {
    *trajectory = fw.trajectory;
    trajectory->samples.clear();
  }
  for (const trajectory::Sample& s : fw.trajectory.samples) {
    if (s.step >= steps) break;
    if (s.step != tally.steps() * stride)
      throw std::runtime_error("campaign: the firmware's samples skip from step " + std::to_string(tally.steps() * stride) +
                               " to " + std::to_string(s.step) + replay);
    tally.step(s.step, s.x.data(), s.xhat.data(), s.u.data());
    if (trajectory != nullptr) trajectory->samples.push_back(s);
  }
  if (tally.steps() != (steps + stride - 1) / stride)
    throw std::runtime_error("campaign: the firmware sent " + std::to_string(tally.steps()) + " samples of " +
                             std::to_string(steps) + " steps at decimation " + std::to_string(stride) + replay);
  Record r;
  r.in = in;
  tally.finish(r);
  r.overruns = fw.summary.overruns;
  return r;
}

}  // namespace obsctl::campaign
