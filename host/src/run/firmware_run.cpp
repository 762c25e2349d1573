#include "run/firmware_run.hpp"

#include <algorithm>
#include <memory>
#include <tuple>

#include "protocol/obsctl_protocol.h"
#include "link/sample_rows.hpp"
#include "run/vcd_writer.hpp"
#include "simavr/simulator.hpp"
#include "spec/input_error.hpp"
#include "spec/limits.hpp"

namespace obsctl::run {

namespace {

constexpr double pingTimeout = 0.5;  // simulated seconds: boot plus one reply, with margin

class Session {
 public:
  Session(const FirmwareRunOptions& options, const std::function<void(const CommandReply&)>& onReply)
      : options_(options), onReply_(onReply) {}

  FirmwareRun run() {
    loadFirmwareFile();
    sim::SimOptions simOptions;
    simOptions.keepFrames = false;  // a long run keeps only what it decodes
    simOptions.keepTxBytes = false;
    try {
      sim_ = std::make_unique<sim::Simulator>(options_.elf, simOptions);
    } catch (const sim::SimError& e) {
      throw InputError(options_.elf, "", e.what());
    }
    end_ = sim_->cyclesFor(options_.seconds);
    sim_->onFrame([this](const link::Frame& f) { onFrame(f); });
    if (options_.tracePins || options_.vcd) setUpPins();

    const auto ping = exchange(link::parseCommand("ping"), pingTimeout);
    if (!ping)
      throw RunFailure(options_.elf + ": no PING reply within " + std::to_string(pingTimeout) +
                       " s of simulated time: not an obsctl firmware, or it crashed");
    if (options_.afterPing) options_.afterPing(*sim_);
    for (const link::Command& c : options_.commands) {
      if (!alive() || sim_->cycle() >= end_ || stopped()) break;
      exchange(c, options_.replyTimeout);
    }
    while (alive() && sim_->cycle() < end_ && !stopped()) {
      sim_->runCycles(std::min(end_ - sim_->cycle(), sim_->cyclesFor(options_.chunkSeconds)));
      foldPins();
    }
    return finish();
  }

 private:
  bool alive() const { return sim_->running(); }
  bool stopped() {
    if (!result_.stopped && options_.stopRequested && options_.stopRequested()) result_.stopped = true;
    return result_.stopped;
  }

  void loadFirmwareFile() {
    std::optional<std::string> path = options_.firmwarePath;
    if (!path) path = io::firmwareFileBesideElf(options_.elf);
    if (!path)
      throw InputError(options_.elf, "firmware",
                       "no firmware.json beside the ELF (gen/firmware.json) to read the samples' formats from: "
                       "pass --firmware FILE");
    result_.firmware = io::readFirmwareFile(*path);  // checks rate_hz's range
    formats_ = link::sampleFormats(*result_.firmware);
    if (options_.rateHz) {
      rate_ = *options_.rateHz;
      if (!(rate_ >= 1 && rate_ <= limits::kMaxRateHz))
        throw InputError("--rate", "", "must be in 1.." + std::to_string(static_cast<long>(limits::kMaxRateHz)) + " Hz");
    } else {
      rate_ = result_.firmware->rateHz;
    }
  }

  void setUpPins() {
    std::vector<std::string> vcdNames;
    std::vector<bool> levels;
    for (const std::string& pin : options_.pins) {
      PinSeries series;
      series.pin = pin;
      series.label = pin;
      if (result_.firmware)
        for (const PwmChannel& c : result_.firmware->pwm)
          if (c.pin == pin) {
            series.channel = c;
            series.label = c.signal;
          }
      sim::PinTrace* trace = nullptr;
      try {
        trace = &sim_->tracePin(pin);
      } catch (const std::exception& e) {
        throw InputError("--pins", pin, e.what());
      }
      traces_.push_back(trace);
      filters_.emplace_back(options_.rc, static_cast<double>(sim_->frequency()), options_.outputInterval,
                            trace->level(), sim_->cycle());
      vcdNames.push_back(series.channel ? pin + "_" + series.label : pin);
      levels.push_back(trace->level());
      result_.pins.push_back(std::move(series));
    }
    if (options_.vcd) vcd_ = std::make_unique<VcdWriter>(vcdNames, levels, static_cast<double>(sim_->frequency()));
  }

  // The edges since the last fold go into the filters and the VCD, then are dropped.
  void foldPins() {
    if (traces_.empty()) return;
    const std::uint64_t now = sim_->cycle();
    std::vector<const std::vector<sim::Edge>*> edges;
    for (std::size_t i = 0; i < traces_.size(); ++i) {
      if (options_.tracePins) filters_[i].advance(traces_[i]->edges(), now);
      edges.push_back(&traces_[i]->edges());
    }
    if (vcd_) vcd_->add(edges);
    for (sim::PinTrace* t : traces_) t->clear(now);
  }

  void onFrame(const link::Frame& f) {
    if (f.type == OBSCTL_PROTO_MSG_SAMPLE) {
      if (rows_)
        rows_->add(f);
      else
        early_.push_back(f);  // an AUTOSTART firmware streams before the PING reply
    } else if (link::isReply(f.type)) {
      replies_.push_back(f);
    }
  }

  // Sends one command and runs until its reply or the timeout; reports it either way.
  std::optional<link::Frame> exchange(const link::Command& c, double timeout) {
    const std::uint16_t seq = sim_->sendCommand(c.type, c.payload);
    std::optional<link::Frame> reply;
    const auto answered = [&] { return link::takeReplyTo(replies_, seq, reply); };
    const std::uint64_t budget = std::min(end_ > sim_->cycle() ? end_ - sim_->cycle() : 0, sim_->cyclesFor(timeout));
    if (budget > 0) sim_->runUntil(answered, budget);
    answered();
    foldPins();
    if (c.type == OBSCTL_PROTO_MSG_PING && reply && !rows_) startRows(*reply);
    CommandReply r{c.text, sim_->seconds(), reply ? std::optional<std::string>(link::describeReply(*reply)) : std::nullopt};
    if (reply && reply->type == OBSCTL_PROTO_MSG_NAK) {
      r.refused = true;
      const obsctl_proto_frame_t view = reply->view();
      obsctl_proto_nak_t nak{};
      if (obsctl_proto_decode_nak(&view, &nak) == OBSCTL_PROTO_OK) r.nakReason = nak.reason;
    }
    if (onReply_) onReply_(r);
    result_.replies.push_back(std::move(r));
    return reply;
  }

  void startRows(const link::Frame& pingReply) {
    link::requireProtocolVersion(pingReply, options_.elf);
    link::requireSameBuild(*formats_, pingReply, options_.elf);
    const auto dims = link::dimsFromPingReply(pingReply);
    if (!dims) throw RunFailure(options_.elf + ": malformed PING reply");
    if (result_.firmware) {
      const io::FirmwareFile& f = *result_.firmware;
      const std::tuple<const char*, int, int> checks[] = {
          {"dimensions.n", f.n, dims->n}, {"dimensions.m", f.m, dims->m}, {"dimensions.p", f.p, dims->p}};
      for (const auto& [name, described, fw] : checks)
        if (described != fw)
          throw InputError(f.path, name,
                           std::to_string(described) + " but the firmware's PING reply says " + std::to_string(fw) +
                               ": this firmware.json is not this ELF's");
    }
    rows_.emplace(*dims, rate_, *formats_);
    sim_->decoder().setSampleDims(*dims);
    for (const link::Frame& f : early_)
      if (sim_->decoder().recheckLength(f)) rows_->add(f);
    early_.clear();
  }

  FirmwareRun finish() {
    foldPins();
    if (rows_) result_.trajectory = rows_->trajectory();
    result_.summary = summarize(sim_->frameStats(), result_.trajectory);
    result_.summary.simulatedSeconds = sim_->seconds();
    result_.summary.wallSeconds = sim_->totalWallSeconds();
    result_.summary.simulatedMHz = sim_->simulatedMHz();
    result_.summary.crashed = !sim_->running();
    if (sim_->crashed()) result_.summary.stopReason = "crashed";
    else if (sim_->done()) result_.summary.stopReason = "done (SLEEP with interrupts off)";
    for (std::size_t i = 0; i < filters_.size(); ++i) result_.pins[i].points = filters_[i].points();
    if (vcd_) result_.vcd = vcd_->finish(sim_->cycle());
    return std::move(result_);
  }

  const FirmwareRunOptions& options_;
  const std::function<void(const CommandReply&)>& onReply_;
  std::unique_ptr<sim::Simulator> sim_;
  std::uint64_t end_ = 0;
  double rate_ = 0.0;
  std::optional<link::SampleFormats> formats_;
  std::optional<link::SampleRows> rows_;
  std::vector<link::Frame> early_;
  std::vector<link::Frame> replies_;
  std::vector<sim::PinTrace*> traces_;
  std::vector<RcFilter> filters_;
  std::unique_ptr<VcdWriter> vcd_;
  FirmwareRun result_;
};

}  // namespace

FirmwareRun runFirmware(const FirmwareRunOptions& options, const std::function<void(const CommandReply&)>& onReply) {
  Session session(options, onReply);
  return session.run();
}

}  // namespace obsctl::run
