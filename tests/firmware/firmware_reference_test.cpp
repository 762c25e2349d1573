// The real firmware in simavr against the host reference built from the same spec and
// gains (build/firmware/gen/gains.json, synthesised and certified by the firmware build):
// 10 simulated seconds in each scenario at the default decimation.
//  - the host build of the same step: for the float step the same C, float arithmetic and
//    table sin as avr-gcc (docs/method.md, Target hardware); for the fixed-point step (firmware.arithmetic
//    = "fixed") the same integer arithmetic; either way every sampled value bit-identical;
//  - host double: within 1e-4 of each signal's peak for the float step (float rounding,
//    amplified by the loop), 1e-3 for the fixed-point step (the fixed step's accuracy bound, common/loop/FIXED_POINT.md);
//  - the PWM outputs through the paper's RC filter (3.9 kOhm, 33 uF): the voltage rebuilt
//    exactly from the pin edges against the voltage predicted from the double reference,
//    within 1% of full scale once 5 tau have passed;
//  - no overrun, no dropped sample, no corrupt frame, no sequence gap;
//  - the worst tick of all 10 s, step plus every interrupt load, within 80 % of the tick at
//    the spec's rate (2,560 of 3,200 cycles at 5 kHz): as simavr counts it, from
//    Timer1's compare match to the RETI of the tick interrupt, and as the firmware counts
//    it (its STATUS, tick to step end); and the highest rate the firmware reports at least
//    the one it runs at;
//  - the fixed-point step's proven ultimate bound (gains.json, fixed_point_bound, printed
//    by obsctl synth): once V(z) of a sample is inside the level where no state saturates
//    it stays there (what the proof says), and over the last second every |x_i| and
//    |x_i - xhat_i| is inside the bound.
// The firmware and its spec are the build's (compile-time paths); OBSCTL_FIRMWARE_ELF and
// OBSCTL_FIRMWARE_SPEC in the environment run the same tests on another build (CTest
// firmware_reference_test_at_5khz).
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cstdlib>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <stdexcept>
#include <string>

#include "build_override.hpp"
#include "obsctl_vocabulary.h"
#include "io/gains_file.hpp"
#include "io/firmware_file.hpp"
#include "run/sample_formats.hpp"
#include "reference/discrete_reference.hpp"
#include "simavr/interrupt_timer.hpp"
#include "simavr/simulator.hpp"
#include "spec/spec.hpp"

namespace obsctl {
namespace {

namespace fs = std::filesystem;

constexpr double kSeconds = 10.0;
// ATmega328P vector numbers (the datasheet's, as simavr numbers them).
constexpr std::uint8_t kTimer1CompAVector = 11;
constexpr std::uint8_t kUsartRxVector = 18;

std::string firmwareElf() { return test::pathFromEnvironment("OBSCTL_FIRMWARE_ELF", OBSCTL_FIRMWARE_ELF); }
std::string firmwareSpec() { return test::pathFromEnvironment("OBSCTL_FIRMWARE_SPEC", OBSCTL_FIRMWARE_SPEC); }
constexpr double kRcTau = 3.9e3 * 33e-6;  // 0.1287 s
constexpr double kVcc = 5.0;

struct FwSample {
  std::uint32_t step = 0;
  std::uint64_t cycle = 0;
  std::vector<float> values;  // x, xhat, u, y
  std::uint16_t overruns = 0, drops = 0;
};

struct FwRun {
  std::vector<FwSample> samples;
  sim::FrameStats stats;
  std::uint64_t startCycle = 0;  // cycle of step 0's tick (estimated from the frames)
  std::uint64_t cyclesPerStep = 0;
  std::uint32_t hz = 0;  // the MCU's clock
  std::map<std::string, std::vector<double>> rc;  // pin -> RC voltage at each sample's tick
  sim::InterruptTiming tick;                      // the tick interrupt over the streaming run
  obsctl_proto_status_reply_t status{};           // after STOP
  bool haveStatus = false;
};

const char* kScenarioNames[] = OBSCTL_SCENARIO_NAMES;

// The voltage across the capacitor of an RC low-pass driven by the pin (0 or Vcc), from
// v = 0 at cycle 0, at each of the (increasing) cycles asked for: between edges the input
// is constant, so v moves exactly as Vin + (v - Vin) exp(-dt / tau).
std::vector<double> rcVoltage(const sim::PinTrace& trace, const std::vector<std::uint64_t>& at, double hz) {
  std::vector<double> out;
  double v = 0.0;
  std::uint64_t now = 0;
  bool level = trace.levelAt(0);
  std::size_t e = 0;
  const auto& edges = trace.edges();
  const auto advance = [&](std::uint64_t to) {
    const double vin = level ? kVcc : 0.0;
    v = vin + (v - vin) * std::exp(-static_cast<double>(to - now) / hz / kRcTau);
    now = to;
  };
  for (std::uint64_t c : at) {
    for (; e < edges.size() && edges[e].cycle <= c; ++e) {
      advance(edges[e].cycle);
      level = edges[e].level;
    }
    advance(c);
    out.push_back(v);
  }
  return out;
}

class FirmwareReferenceTest : public testing::TestWithParam<int> {
 protected:
  static void SetUpTestSuite() {
    if (!fs::exists(firmwareElf()) || !fs::exists(gainsPath())) return;
    spec_ = std::make_unique<Spec>(loadSpec(firmwareSpec()));
    const io::Gains g = io::readGains(gainsPath(), spec_->n(), spec_->m(), spec_->p());
    gains_ = std::make_unique<io::Gains>(g);
    formats_ = std::make_unique<run::SampleFormats>(run::sampleFormats(
        io::readFirmwareFile((fs::path(firmwareElf()).parent_path() / "gen" / "firmware.json").string())));
    refFloat_ = std::make_unique<reference::DiscreteReference>(
        *spec_, g.K, g.L, fixedStep() ? reference::Precision::Fixed : reference::Precision::Float);
    refDouble_ = std::make_unique<reference::DiscreteReference>(*spec_, g.K, g.L, reference::Precision::Double);
  }
  static void TearDownTestSuite() {
    refFloat_.reset();
    refDouble_.reset();
    runs_.clear();
  }
  static bool fixedStep() { return spec_->firmware.arithmetic == "fixed"; }
  static std::string gainsPath() { return (fs::path(firmwareElf()).parent_path() / "gen" / "gains.json").string(); }

  void SetUp() override {
    ASSERT_TRUE(fs::exists(firmwareElf())) << firmwareElf() << " is not built (target obsctl_firmware)";
    ASSERT_TRUE(spec_) << gainsPath() << " is missing: the firmware build writes it";
  }

  std::uint32_t steps() const { return static_cast<std::uint32_t>(std::lround(kSeconds * spec_->firmware.rateHz)); }
  std::uint32_t decimation() const { return static_cast<std::uint32_t>(spec_->firmware.decimation); }

  // The firmware's run of a scenario, once per scenario for all the tests.
  const FwRun& firmwareRun(int scenario) {
    auto it = runs_.find(scenario);
    if (it != runs_.end()) return it->second;
    FwRun run;
    sim::Simulator sim(firmwareElf());
    if (sim.mcu() != "atmega328p") throw std::runtime_error("the tick's vector numbers are the ATmega328P's, not " + sim.mcu());
    sim::InterruptTimer tick(sim, kTimer1CompAVector, kUsartRxVector);
    for (const auto& pwm : spec_->firmware.pwm) sim.tracePin(pwm.pin);
    sim.runSeconds(0.02);  // boot
    const auto command = [&](std::uint8_t type, const std::vector<std::uint8_t>& payload) {
      const std::size_t mark = sim.frames().size();
      sim.sendCommand(type, payload);
      sim.runUntil([&] {
        for (std::size_t i = mark; i < sim.frames().size(); ++i)
          if (sim.frames()[i].type == OBSCTL_PROTO_MSG_ACK) return true;
        return false;
      }, sim.cyclesFor(0.05));
    };
    // As the reference starts: scenario s at phase 0 and the loop at x0, xhat0, step 0.
    command(OBSCTL_PROTO_MSG_SET_SCENARIO, {static_cast<std::uint8_t>(scenario)});
    command(OBSCTL_PROTO_MSG_RESET, {});
    const std::size_t mark = sim.frames().size();
    command(OBSCTL_PROTO_MSG_START, {});
    tick.reset();  // the streaming run from here to STOP: no command comes in meanwhile
    const std::uint32_t last = (steps() - 1) / decimation() * decimation();
    obsctl_proto_dims_t dims{static_cast<std::uint8_t>(spec_->n()), static_cast<std::uint8_t>(spec_->m()),
                             static_cast<std::uint8_t>(spec_->p())};
    const std::size_t count = static_cast<std::size_t>(2 * dims.n + dims.m + dims.p);
    std::size_t scanned = mark;
    bool done = false;
    sim.runUntil([&] {
      for (; scanned < sim.frames().size(); ++scanned) {
        const sim::Frame& f = sim.frames()[scanned];
        if (f.type != OBSCTL_PROTO_MSG_SAMPLE) continue;
        FwSample s;
        s.cycle = f.cycle;
        std::vector<std::uint32_t> words(count);
        obsctl_proto_sample_t raw{};
        raw.x = words.data();
        raw.xhat = words.data() + dims.n;
        raw.u = words.data() + 2 * dims.n;
        raw.y = words.data() + 2 * dims.n + dims.m;
        const obsctl_proto_frame_t v = f.view();
        if (obsctl_proto_decode_sample(&v, &dims, &raw) != OBSCTL_PROTO_OK) continue;  // counted below
        // The host's conversion, with the formats of the build beside the ELF.
        s.values.resize(count);
        for (std::size_t j = 0; j < count; ++j) s.values[j] = obsctl_proto_sample_value(words[j], formats_->word.at(j));
        s.step = raw.step;
        s.overruns = raw.overruns;
        s.drops = raw.drops;
        if (s.step < steps()) run.samples.push_back(s);
        if (s.step >= last) done = true;
      }
      return done;
    }, sim.cyclesFor(kSeconds + 1.0));
    run.tick = tick.timing();
    {
      const auto reply = [&](std::uint8_t type, std::uint8_t replyType) {
        const std::size_t from = sim.frames().size();
        sim.sendCommand(type, {});
        sim.runUntil([&] {
          for (std::size_t i = from; i < sim.frames().size(); ++i)
            if (sim.frames()[i].type == replyType) return true;
          return false;
        }, sim.cyclesFor(0.05));
        for (std::size_t i = from; i < sim.frames().size(); ++i)
          if (sim.frames()[i].type == replyType) return sim.frames()[i];
        return sim::Frame{};
      };
      (void)reply(OBSCTL_PROTO_MSG_STOP, OBSCTL_PROTO_MSG_ACK);
      const sim::Frame st = reply(OBSCTL_PROTO_MSG_STATUS, OBSCTL_PROTO_MSG_STATUS_REPLY);
      const obsctl_proto_frame_t v = st.view();
      run.haveStatus = st.type == OBSCTL_PROTO_MSG_STATUS_REPLY &&
                       obsctl_proto_decode_status_reply(&v, &run.status) == OBSCTL_PROTO_OK;
    }
    run.stats = sim.frameStats();
    run.hz = sim.frequency();
    run.cyclesPerStep = sim.frequency() / static_cast<std::uint64_t>(spec_->firmware.rateHz);
    // A sample leaves some time after its tick: the earliest one bounds the tick of step 0.
    run.startCycle = UINT64_MAX;
    for (const FwSample& s : run.samples)
      run.startCycle = std::min(run.startCycle, s.cycle - std::uint64_t{s.step} * run.cyclesPerStep);
    std::vector<std::uint64_t> ticks;
    for (const FwSample& s : run.samples) ticks.push_back(run.startCycle + std::uint64_t{s.step} * run.cyclesPerStep);
    for (const auto& pwm : spec_->firmware.pwm) run.rc[pwm.pin] = rcVoltage(sim.pin(pwm.pin), ticks, sim.frequency());
    std::printf("[ fw  ] %s: %zu samples, %.1f simulated MHz\n", kScenarioNames[scenario], run.samples.size(),
                sim.simulatedMHz());
    return runs_.emplace(scenario, std::move(run)).first->second;
  }

  static std::unique_ptr<Spec> spec_;
  static std::unique_ptr<io::Gains> gains_;
  static std::unique_ptr<run::SampleFormats> formats_;
  static std::unique_ptr<reference::DiscreteReference> refFloat_, refDouble_;
  static std::map<int, FwRun> runs_;
};

std::unique_ptr<Spec> FirmwareReferenceTest::spec_;
std::unique_ptr<io::Gains> FirmwareReferenceTest::gains_;
std::unique_ptr<run::SampleFormats> FirmwareReferenceTest::formats_;
std::unique_ptr<reference::DiscreteReference> FirmwareReferenceTest::refFloat_;
std::unique_ptr<reference::DiscreteReference> FirmwareReferenceTest::refDouble_;
std::map<int, FwRun> FirmwareReferenceTest::runs_;

std::vector<double> flat(const trajectory::Sample& s) {
  std::vector<double> v = s.x;
  v.insert(v.end(), s.xhat.begin(), s.xhat.end());
  v.insert(v.end(), s.u.begin(), s.u.end());
  v.insert(v.end(), s.y.begin(), s.y.end());
  return v;
}

std::vector<std::string> names(const Spec& spec) {
  std::vector<std::string> v;
  for (int i = 1; i <= spec.n(); ++i) v.push_back("x" + std::to_string(i));
  for (int i = 1; i <= spec.n(); ++i) v.push_back("xhat" + std::to_string(i));
  for (int i = 1; i <= spec.m(); ++i) v.push_back("u" + std::to_string(i));
  for (int i = 1; i <= spec.p(); ++i) v.push_back("y" + std::to_string(i));
  return v;
}

TEST_P(FirmwareReferenceTest, StreamIsCompleteWithNoOverrunOrCorruptFrame) {
  const FwRun& run = firmwareRun(GetParam());
  EXPECT_EQ(run.samples.size(), steps() / decimation());
  for (std::size_t i = 0; i < run.samples.size(); ++i) ASSERT_EQ(run.samples[i].step, i * decimation()) << i;
  ASSERT_FALSE(run.samples.empty());
  EXPECT_EQ(run.samples.back().overruns, 0u);
  EXPECT_EQ(run.samples.back().drops, 0u);
  EXPECT_EQ(run.stats.corrupt(), 0u);
  EXPECT_EQ(run.stats.seqGaps, 0u);
}

TEST_P(FirmwareReferenceTest, WorstTickWithInterruptsIsWithin80PercentOfTheTick) {
  const FwRun& run = firmwareRun(GetParam());
  ASSERT_TRUE(run.haveStatus) << "no STATUS_REPLY after the run";
  const std::uint64_t budget = run.cyclesPerStep * 8 / 10;
  ASSERT_FALSE(run.samples.empty());
  EXPECT_GT(run.status.step, run.samples.back().step) << "the whole run is in the figures";
  EXPECT_EQ(run.status.overruns, 0u);
  EXPECT_EQ(run.status.drops, 0u);
  EXPECT_LE(run.status.max_cycles, budget) << "worst step (firmware's count) over 80 % of the " << run.cyclesPerStep
                                           << "-cycle tick";
  EXPECT_GE(run.status.max_rate_hz, static_cast<std::uint32_t>(spec_->firmware.rateHz));
  // The highest rate the firmware reports is the one its worst whole tick, as simavr
  // counts it, allows: never more, and not more than 5 % less.
  ASSERT_GT(run.tick.worst, 0u);
  const double allInRate = 0.8 * static_cast<double>(run.hz) / run.tick.worst;
  EXPECT_LE(run.status.max_rate_hz, allInRate);
  EXPECT_GE(run.status.max_rate_hz, 0.95 * allInRate);
  // Every tick up to the last sample's timed, none with a command's RX in it (none was sent).
  EXPECT_GE(run.tick.count, std::uint64_t{run.samples.back().step});
  EXPECT_EQ(run.tick.nestedCount, 0u);
  EXPECT_LE(run.tick.worst, budget) << "worst tick interrupt (compare match to RETI) over 80 % of the "
                                    << run.cyclesPerStep << "-cycle tick";
  std::printf("[ fw  ] %s: worst tick, compare match to RETI (simavr) %u of %llu cycles (%.1f %% of the tick) over "
              "%llu ticks; tick to step end (firmware) %u; highest rate %u Hz\n",
              kScenarioNames[GetParam()], run.tick.worst, static_cast<unsigned long long>(run.cyclesPerStep),
              100.0 * run.tick.worst / static_cast<double>(run.cyclesPerStep),
              static_cast<unsigned long long>(run.tick.count), run.status.max_cycles, run.status.max_rate_hz);
}

TEST_P(FirmwareReferenceTest, HostBuildOfTheSameStepIsBitIdentical) {
  const FwRun& run = firmwareRun(GetParam());
  const trajectory::Trajectory ref = refFloat_->run(GetParam(), steps(), decimation());
  ASSERT_EQ(ref.samples.size(), run.samples.size());
  const auto label = names(*spec_);
  std::size_t mismatches = 0;
  double worstRel = 0.0;
  for (std::size_t k = 0; k < run.samples.size(); ++k) {
    ASSERT_EQ(ref.samples[k].step, run.samples[k].step);
    const std::vector<double> r = flat(ref.samples[k]);
    for (std::size_t j = 0; j < r.size(); ++j) {
      const float host = static_cast<float>(r[j]);  // exact: the host float value widened
      const float chip = run.samples[k].values[j];
      if (std::memcmp(&host, &chip, sizeof host) != 0) {
        if (mismatches++ < 5)
          ADD_FAILURE() << label[j] << " at step " << run.samples[k].step << ": chip " << chip << ", host " << host;
        worstRel = std::max(worstRel, std::fabs(double(chip) - double(host)) / std::max(1e-30, std::fabs(double(host))));
      }
    }
  }
  EXPECT_EQ(mismatches, 0u) << "worst relative difference " << worstRel;
}

TEST_P(FirmwareReferenceTest, HostDoubleIsWithinToleranceOfEachPeak) {
  const double tolerance = fixedStep() ? 1e-3 : 1e-4;
  const FwRun& run = firmwareRun(GetParam());
  const trajectory::Trajectory ref = refDouble_->run(GetParam(), steps(), decimation());
  ASSERT_EQ(ref.samples.size(), run.samples.size());
  const auto label = names(*spec_);
  const std::size_t count = label.size();
  std::vector<double> peak(count, 0.0), worst(count, 0.0);
  for (std::size_t k = 0; k < ref.samples.size(); ++k) {
    const std::vector<double> r = flat(ref.samples[k]);
    for (std::size_t j = 0; j < count; ++j) {
      peak[j] = std::max(peak[j], std::fabs(r[j]));
      worst[j] = std::max(worst[j], std::fabs(double(run.samples[k].values[j]) - r[j]));
    }
  }
  std::string line;
  for (std::size_t j = 0; j < count; ++j) {
    char buf[64];
    std::snprintf(buf, sizeof buf, " %s %.2e", label[j].c_str(), peak[j] > 0 ? worst[j] / peak[j] : worst[j]);
    line += buf;
    EXPECT_LE(worst[j], tolerance * peak[j]) << label[j] << ": max |chip - double| " << worst[j] << ", peak " << peak[j];
  }
  std::printf("[ fw  ] %s: max |chip - double| / peak:%s\n", kScenarioNames[GetParam()], line.c_str());
}

// The prediction: the double reference's signal at every step, mapped to the duty the
// firmware would set (obsctl_duty's rounding) and to the fraction of time a fast-PWM pin
// with that OCR is high ((OCR + 1) / 256, or 0 when the output is disconnected at OCR 0),
// held over the step, through the same exact RC formula.
TEST_P(FirmwareReferenceTest, RcVoltageMatchesThePredictionWithin1PercentAfter5Tau) {
  const FwRun& run = firmwareRun(GetParam());
  const trajectory::Trajectory ref = refDouble_->run(GetParam(), steps(), 1);
  const auto label = names(*spec_);
  const double dt = 1.0 / spec_->firmware.rateHz;
  const double decay = std::exp(-dt / kRcTau);
  const double boot = static_cast<double>(run.startCycle) / 16e6;
  for (const auto& pwm : spec_->firmware.pwm) {
    const std::size_t j = static_cast<std::size_t>(std::find(label.begin(), label.end(), pwm.signal) - label.begin());
    ASSERT_LT(j, label.size()) << pwm.signal;
    const auto high = [&](double value) {
      const double t = (value - pwm.min) * (255.0 / (pwm.max - pwm.min));
      const int ocr = !(t > 0.0) ? 0 : t >= 254.5 ? 255 : static_cast<int>(t + 0.5);
      return ocr == 0 ? 0.0 : (ocr + 1) / 256.0;
    };
    // Stopped from power-up to step 0 at the initial state's duty.
    const double h0 = high(flat(ref.samples[0])[j]);
    double v = kVcc * h0 * (1.0 - std::exp(-boot / kRcTau));
    std::vector<double> predicted(ref.samples.size());
    for (std::size_t k = 0; k < ref.samples.size(); ++k) {
      predicted[k] = v;
      const double vin = kVcc * high(flat(ref.samples[k])[j]);
      v = vin + (v - vin) * decay;
    }
    const std::vector<double>& rebuilt = run.rc.at(pwm.pin);
    double worst = 0.0;
    std::uint32_t worstStep = 0;
    for (std::size_t i = 0; i < run.samples.size(); ++i) {
      const std::uint32_t k = run.samples[i].step;
      if (k * dt < 5 * kRcTau) continue;
      const double d = std::fabs(rebuilt[i] - predicted[k]);
      if (d > worst) {
        worst = d;
        worstStep = k;
      }
    }
    std::printf("[ fw  ] %s: %s (%s) RC: max |rebuilt - predicted| = %.4f V = %.3f%% of full scale (step %u)\n",
                kScenarioNames[GetParam()], pwm.pin.c_str(), pwm.signal.c_str(), worst, 100 * worst / kVcc, worstStep);
    EXPECT_LE(worst, 0.01 * kVcc) << pwm.pin << " (" << pwm.signal << ") at step " << worstStep;
  }
}


TEST_P(FirmwareReferenceTest, LastSecondIsInsideTheFixedPointUltimateBound) {
  if (!fixedStep()) GTEST_SKIP() << "the float step has no rounding bound";
  const FwRun& run = firmwareRun(GetParam());
  std::ifstream in(gainsPath());
  const nlohmann::json doc = nlohmann::json::parse(in);
  ASSERT_TRUE(doc.contains("fixed_point_bound")) << gainsPath() << " has no fixed_point_bound";
  if (spec_->truePlant) {  // the chip's plant is not the model the certificate is for
    EXPECT_FALSE(doc["fixed_point_bound"]["scenarios"][0]["proven"].get<bool>());
    GTEST_SKIP() << "[plant.true]: obsctl claims no bound, and says so";
  }
  const nlohmann::json& b = doc["fixed_point_bound"]["scenarios"][static_cast<std::size_t>(GetParam())];
  ASSERT_EQ(b["scenario"].get<std::string>(), kScenarioNames[GetParam()]);
  ASSERT_TRUE(b["proven"].get<bool>()) << b["failure"].get<std::string>();
  const int n = spec_->n();
  Eigen::MatrixXd P(2 * n, 2 * n);
  for (int r = 0; r < 2 * n; ++r)
    for (int c = 0; c < 2 * n; ++c) P(r, c) = b["P"][static_cast<std::size_t>(r)][static_cast<std::size_t>(c)].get<double>();
  const double cValid = b["c_valid"].get<double>();
  std::vector<double> bound;
  for (int i = 1; i <= n; ++i) bound.push_back(b["bound"]["x" + std::to_string(i)].get<double>());
  for (int i = 1; i <= n; ++i) bound.push_back(b["bound"]["e" + std::to_string(i)].get<double>());

  // A sample carries float(raw 2^-frac): one rounding, 2^-24 relative, bounded below.
  const double ulp = std::ldexp(1.0, -24);
  const std::uint32_t tailFrom = steps() - static_cast<std::uint32_t>(std::llround(spec_->firmware.rateHz));
  std::vector<double> worst(static_cast<std::size_t>(2 * n), 0.0);
  long entered = -1;
  for (std::size_t k = 0; k < run.samples.size(); ++k) {
    const std::vector<float>& v = run.samples[k].values;
    Eigen::VectorXd z(2 * n);
    for (int i = 0; i < n; ++i) {
      z(i) = v[static_cast<std::size_t>(i)];
      z(n + i) = double(v[static_cast<std::size_t>(i)]) - double(v[static_cast<std::size_t>(n + i)]);
    }
    const double V = z.dot(P * z);
    if (entered < 0 && V <= cValid) entered = static_cast<long>(k);
    if (entered >= 0) {
      ASSERT_LE(V, cValid * (1.0 + 1e-6)) << "V left the level it had entered, at step " << run.samples[k].step;
    }
    if (run.samples[k].step < tailFrom) continue;
    for (int i = 0; i < n; ++i) {
      const double x = std::fabs(v[static_cast<std::size_t>(i)]), xh = std::fabs(v[static_cast<std::size_t>(n + i)]);
      worst[static_cast<std::size_t>(i)] = std::max(worst[static_cast<std::size_t>(i)], x * (1.0 - ulp));
      worst[static_cast<std::size_t>(n + i)] =
          std::max(worst[static_cast<std::size_t>(n + i)], std::fabs(z(n + i)) - ulp * (x + xh));
    }
  }
  ASSERT_GE(entered, 0) << "no sample reached V <= " << cValid << ", where the bound's proof starts";
  ASSERT_LT(run.samples[static_cast<std::size_t>(entered)].step, tailFrom) << "entered the proven level only in the last second";
  std::string line;
  for (int i = 0; i < 2 * n; ++i) {
    const std::string name = (i < n ? "x" : "e") + std::to_string(i % n + 1);
    EXPECT_LE(worst[static_cast<std::size_t>(i)], bound[static_cast<std::size_t>(i)]) << name;
    char buf[96];
    std::snprintf(buf, sizeof buf, " %s %.2e/%.2e", name.c_str(), worst[static_cast<std::size_t>(i)], bound[static_cast<std::size_t>(i)]);
    line += buf;
  }
  std::printf("[ bound ] %s: V <= c_valid from t = %.3f s; last second max |.| / bound:%s\n", kScenarioNames[GetParam()],
              run.samples[static_cast<std::size_t>(entered)].step / spec_->firmware.rateHz, line.c_str());
}

INSTANTIATE_TEST_SUITE_P(Scenarios, FirmwareReferenceTest, testing::Values(0, 1, 2, 3),
                         [](const testing::TestParamInfo<int>& i) { return std::string(kScenarioNames[i.param]); });

}  // namespace
}  // namespace obsctl
