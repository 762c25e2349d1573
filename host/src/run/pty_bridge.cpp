#include "run/pty_bridge.hpp"

#include <chrono>
#include <cstdio>
#include <string>
#include <thread>
#include <utility>

#include "serial/pseudo_terminal.hpp"
#include "simavr/simulator.hpp"
#include "spec/input_error.hpp"
#include "spec/limits.hpp"

namespace obsctl::run {

namespace {
using Clock = std::chrono::steady_clock;
}

PtyBridge::PtyBridge(const PtyBridgeOptions& options) : options_(options) {
  validate();
  sim::SimOptions simOptions;
  simOptions.keepFrames = false;
  simOptions.keepTxBytes = false;
  try {
    sim_ = std::make_unique<sim::Simulator>(options_.elf, simOptions);
  } catch (const sim::SimError& e) {
    throw InputError(options_.elf, "", e.what());
  }
  attach();
}

PtyBridge::PtyBridge(std::unique_ptr<sim::Simulator> chip, const PtyBridgeOptions& options)
    : options_(options), sim_(std::move(chip)) {
  validate();
  attach();
}

// The pty runs in real time: --seconds as long as any simulated run may be, and slices
// short enough that the client is looked at every simulated second at least.
void PtyBridge::validate() const {
  if (options_.seconds && !(*options_.seconds > 0 && *options_.seconds <= limits::kMaxSimulatedSeconds))
    throw InputError("command line", "--seconds",
                     "must be a number of seconds in (0, " + std::to_string(static_cast<int>(limits::kMaxSimulatedSeconds)) + "]");
  if (!(options_.sliceSeconds >= 1e-6 && options_.sliceSeconds <= 1.0))
    throw InputError("command line", "--pty-slice", "must be in 1e-06 .. 1 simulated seconds");
}

void PtyBridge::attach() {
  sim_->onByte([this](const sim::UartByte& b) { toHost(b.value); });
  pty_ = std::make_unique<serial::PseudoTerminal>(!options_.resetOnOpen);
  clientOpen_ = pty_->clientOpen();
}

void PtyBridge::event(const std::string& what) const {
  if (options_.onEvent) options_.onEvent(what);
}

void PtyBridge::dropBacklog() {
  summary_.droppedToHost += out_.size() - outStart_;
  out_.clear();
  outStart_ = 0;
}

// Opens, closes and rate changes of the client, once a slice.
void PtyBridge::watchClient() {
  if (options_.resetOnOpen) {
    const bool open = pty_->clientOpen();
    if (open && !clientOpen_) {
      sim_->externalReset();
      ++summary_.resets;
      dropBacklog();
      char buf[96];
      std::snprintf(buf, sizeof buf, "t=%.3f s  port opened: reset", sim_->seconds());
      event(buf);
    }
    // Closed: what waits for it would reach the next client as stale bytes.
    if (!open && clientOpen_) dropBacklog();
    clientOpen_ = open;
  }
  if (options_.baudTolerance > 0 && clientOpen_) {
    const double uart = sim_->uartBaud();
    const std::uint32_t client = pty_->baud();
    const double off = (static_cast<double>(client) - uart) / uart;
    const bool matches = client > 0 && (off < 0 ? -off : off) <= options_.baudTolerance;
    if (matches != rateMatches_ || (!matches && (client != clientBaud_ || uart != uartBaud_))) {
      char buf[160];
      std::snprintf(buf, sizeof buf, "t=%.3f s  port at %u baud, UART0 at %.0f (%+.1f %%): %s", sim_->seconds(),
                    client, uart, 100 * off, matches ? "bytes pass" : "bytes dropped");
      event(buf);
    }
    rateMatches_ = matches;
    clientBaud_ = client;
    uartBaud_ = uart;
  }
}

PtyBridge::~PtyBridge() = default;

const std::string& PtyBridge::path() const { return pty_->slavePath(); }

void PtyBridge::toHost(std::uint8_t byte) {
  ++summary_.bytesToHost;
  if (!clientOpen_) {
    ++summary_.droppedToHost;  // nothing holds the port: the bytes go nowhere
  } else if (!rateMatches_) {
    ++summary_.garbledToHost;
  } else if (out_.size() - outStart_ < options_.maxBacklog) {
    out_.push_back(static_cast<char>(byte));
  } else {
    ++summary_.droppedToHost;
  }
}

void PtyBridge::flushToHost() {
  // Held back for a reader that was not there; the new one asked for fresh bytes.
  if (pty_->takeClientFlush()) dropBacklog();
  const auto* data = reinterpret_cast<const std::uint8_t*>(out_.data());
  outStart_ += pty_->writeSome(data + outStart_, out_.size() - outStart_);
  // Compact once the sent part dominates: amortised O(1) per byte.
  if (outStart_ == out_.size()) {
    out_.clear();
    outStart_ = 0;
  } else if (outStart_ > out_.size() / 2) {
    out_.erase(0, outStart_);
    outStart_ = 0;
  }
}

PtyBridgeSummary PtyBridge::run(const std::function<bool()>& stopRequested) {
  using namespace std::chrono;
  const std::uint64_t slice = std::max<std::uint64_t>(1, sim_->cyclesFor(options_.sliceSeconds));
  const std::uint64_t end = options_.seconds ? sim_->cyclesFor(*options_.seconds) : UINT64_MAX;
  const double hz = static_cast<double>(sim_->frequency());
  const std::uint64_t start = sim_->cycle();
  const auto wall0 = Clock::now();
  std::uint8_t in[256];
  summary_.stopReason = "seconds";
  const auto fromHost = [this](const std::uint8_t* data, std::size_t n) {
    // A UART with its receiver off (a chip in reset, a bootloader not yet listening) hears
    // nothing, whatever the rate.
    if (options_.baudTolerance > 0 && !sim_->uartReceiving()) summary_.deafFromHost += n;
    else if (rateMatches_) sim_->send(data, n);
    else summary_.garbledFromHost += n;
  };

  while (sim_->cycle() < end) {
    if (stopRequested && stopRequested()) {
      summary_.stopReason = "stopped";
      break;
    }
    if (!sim_->running()) break;
    const double simulated = static_cast<double>(sim_->cycle() - start) / hz;
    const double wall = duration<double>(Clock::now() - wall0).count();
    const double ahead = simulated - wall;
    const bool wantInput = sim_->pendingInput() < options_.maxPendingInput;
    if (ahead > 0) {
      // Ahead of the wall clock: wait, but wake for the host's bytes (when there is room).
      const auto wait = duration_cast<microseconds>(duration<double>(ahead));
      if (!wantInput) {
        std::this_thread::sleep_for(wait);
      } else if (const std::size_t n = pty_->read(in, sizeof in, wait); n > 0) {
        fromHost(in, n);
      }
      continue;
    }
    if (-ahead > summary_.maxLagSeconds) summary_.maxLagSeconds = -ahead;
    if (wantInput)
      if (const std::size_t n = pty_->read(in, sizeof in, microseconds(0)); n > 0) fromHost(in, n);
    watchClient();
    sim_->runCycles(std::min(slice, end - sim_->cycle()));
    flushToHost();
  }
  flushToHost();
  summary_.simulatedSeconds = static_cast<double>(sim_->cycle() - start) / hz;
  summary_.wallSeconds = duration<double>(Clock::now() - wall0).count();
  summary_.bytesFromHost = sim_->injectedBytes();
  summary_.frames = sim_->frameStats().frames;
  summary_.corrupt = sim_->frameStats().corrupt();
  summary_.crashed = !sim_->running();
  if (sim_->crashed()) summary_.stopReason = "crashed";
  else if (sim_->done()) summary_.stopReason = "done (SLEEP with interrupts off)";
  return summary_;
}

std::string formatSummary(const PtyBridgeSummary& s, const std::string& label) {
  char buf[320];
  std::snprintf(buf, sizeof buf,
                "%s: %.3f s simulated in %.3f s wall (max lag %.1f ms), %llu frames (%llu corrupt), "
                "%llu bytes to the host (%llu dropped), %llu from the host",
                label.c_str(), s.simulatedSeconds, s.wallSeconds, s.maxLagSeconds * 1e3, static_cast<unsigned long long>(s.frames),
                static_cast<unsigned long long>(s.corrupt), static_cast<unsigned long long>(s.bytesToHost),
                static_cast<unsigned long long>(s.droppedToHost), static_cast<unsigned long long>(s.bytesFromHost));
  std::string line = buf;
  if (s.resets > 0 || s.garbledToHost > 0 || s.garbledFromHost > 0 || s.deafFromHost > 0) {
    std::snprintf(buf, sizeof buf,
                  ", %llu resets, %llu bytes dropped for a mismatched rate (%llu to the host, %llu from it), %llu from the "
                  "host with UART0's receiver off",
                  static_cast<unsigned long long>(s.resets),
                  static_cast<unsigned long long>(s.garbledToHost + s.garbledFromHost),
                  static_cast<unsigned long long>(s.garbledToHost), static_cast<unsigned long long>(s.garbledFromHost),
                  static_cast<unsigned long long>(s.deafFromHost));
    line += buf;
  }
  return line;
}

}  // namespace obsctl::run
