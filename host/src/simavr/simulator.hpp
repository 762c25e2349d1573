// A firmware ELF running in simavr, as a library: load, wire UART0 and pins, run for a
// number of simulated cycles, and look at what came out. Everything observable is stamped
// with the simulated cycle, which simavr makes deterministic; wall-clock time is only
// reported (for the simulated-MHz figure), never used to decide anything.
//
// The simulation is unpaced: a SLEEP in the firmware skips ahead to the next timer event
// instead of waiting for wall-clock time (simavr's default). One Simulator is one thread's
// object; callbacks run inside run*() on that thread.
#pragma once

#include <cstddef>
#include <cstdint>
#include <deque>
#include <exception>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "link/frame_decoder.hpp"
#include "simavr/pin_trace.hpp"

// simavr's types stay out of this header (its headers are not warning-clean C++).
struct avr_t;
struct avr_irq_t;
struct avr_uart_t;

namespace obsctl::sim {

class SimError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// simavr log levels (LOG_* in sim_avr.h).
enum class LogLevel : int { None = 0, Output = 1, Error = 2, Warning = 3, Trace = 4, Debug = 5 };

struct SimOptions {
  // Used only when the ELF has no .mmcu section (AVR_MCU(...) from avr_mcu_section.h).
  std::string mcu;
  std::uint32_t frequencyHz = 0;
  // Keep every TX byte / frame in memory. Off for long runs that only use callbacks.
  bool keepTxBytes = true;
  bool keepFrames = true;
  // Low-level INT0/INT1 interrupts re-trigger while the pin stays low (the datasheet's
  // behaviour) instead of once per falling edge. Costs a timer event per cycle while
  // PD2/PD3 are low, used as interrupts or not, so off unless a firmware needs it.
  // (A reset inside the simulation, e.g. by the watchdog, turns simavr's default back on.)
  bool strictLevelInterrupts = false;
  // simavr messages up to this level are kept in log(); echoLog also prints them.
  LogLevel logLevel = LogLevel::Error;
  bool echoLog = false;
};

struct UartByte {
  std::uint64_t cycle = 0;  // when the firmware wrote UDR0
  std::uint8_t value = 0;
};

enum class StopReason {
  CycleLimit,  // ran the cycles asked for
  Condition,   // runUntil's predicate became true
  Stopped,     // requestStop() from a callback
  Crashed,     // simavr: cpu_Crashed (access outside RAM, PC outside flash, ...)
  Done,        // simavr: cpu_Done (SLEEP with interrupts off); the core stays inspectable
};

const char* toString(StopReason r);

struct RunResult {
  std::uint64_t cycles = 0;  // simulated cycles this call advanced
  double wallSeconds = 0.0;
  StopReason reason = StopReason::CycleLimit;
  double simulatedMHz() const { return wallSeconds > 0 ? static_cast<double>(cycles) / wallSeconds / 1e6 : 0.0; }
};

// A whole flash image to start from instead of an ELF: a board with its bootloader, say.
struct FlashImage {
  std::string mcu;                 // simavr's name, "atmega328p"
  std::uint32_t frequencyHz = 0;
  std::vector<std::uint8_t> bytes; // the whole flash (0xFF where erased), as large as the MCU's
  std::uint32_t resetAddress = 0;  // byte address the core starts and resets at (BOOTRST)
};

// A pin as (port letter, bit), from "PD6", or an Arduino Uno/Duemilanove name "D6".
struct PinRef {
  char port = 'D';
  int bit = 0;
};
PinRef parsePin(const std::string& name);

class Simulator {
 public:
  using FrameCallback = std::function<void(const link::Frame&)>;
  using ByteCallback = std::function<void(const UartByte&)>;

  explicit Simulator(const std::string& elfPath, const SimOptions& options = {});
  // Throws SimError when the MCU is unknown or the image is not its flash size.
  explicit Simulator(const FlashImage& image, const SimOptions& options = {});
  ~Simulator();
  // simavr holds `this` in its IRQ hooks: the object must not move.
  Simulator(const Simulator&) = delete;
  Simulator& operator=(const Simulator&) = delete;
  Simulator(Simulator&&) = delete;
  Simulator& operator=(Simulator&&) = delete;

  const std::string& mcu() const { return mcu_; }
  std::uint32_t frequency() const { return frequency_; }

  // ---- time and running ----
  std::uint64_t cycle() const;
  double seconds() const;  // simulated
  std::uint64_t cyclesFor(double seconds) const;

  // Stops within an instruction of the target while the core runs; a sleeping core may
  // pass it by up to its next timer event (at most 1000 cycles).
  RunResult runCycles(std::uint64_t cycles);
  RunResult runSeconds(double seconds);
  // Runs until `until` is true or maxCycles have passed. It is checked after every UART
  // byte and pin edge, and at least every 1000 cycles otherwise.
  RunResult runUntil(const std::function<bool()>& until, std::uint64_t maxCycles);
  // From a callback: the current run*() returns after the instruction in progress.
  void requestStop();

  // A reset through the RESET pin, as a board's auto-reset pulses it: the core and its I/O
  // restart at the reset address with EXTRF set in MCUSR (simavr's reset clears it), flash
  // kept. Bytes queued for UART0 are lost, as a real chip loses what arrives while reset.
  void externalReset();

  bool running() const;  // neither crashed nor done
  bool crashed() const;
  bool done() const;
  // Over all run*() calls so far.
  std::uint64_t totalCycles() const { return totalCycles_; }
  double totalWallSeconds() const { return totalWall_; }
  double simulatedMHz() const;

  // ---- UART0, firmware -> host ----
  // Callbacks run inside run*(); one that throws stops the run, which rethrows it.
  void onByte(ByteCallback cb) { onByte_ = std::move(cb); }
  void onFrame(FrameCallback cb) { onFrame_ = std::move(cb); }
  const std::vector<UartByte>& txBytes() const { return tx_; }
  const std::vector<link::Frame>& frames() const { return frames_; }
  std::vector<link::Frame> takeFrames();
  void clearTxBytes() { tx_.clear(); }
  const link::FrameStats& frameStats() const { return decoder_.stats(); }
  link::FrameDecoder& decoder() { return decoder_; }
  std::uint64_t txByteCount() const { return txCount_; }

  // ---- UART0, host -> firmware ----
  // Queued, and handed to simavr only while its RX FIFO signals XON, so none is dropped.
  void send(const std::uint8_t* data, std::size_t len);
  void send(const std::vector<std::uint8_t>& data) { send(data.data(), data.size()); }
  // Encodes one command frame with the host's own sequence counter; returns its seq.
  std::uint16_t sendCommand(std::uint8_t type, const std::vector<std::uint8_t>& payload = {});
  std::uint16_t nextSeq() const { return hostSeq_; }
  std::size_t pendingInput() const { return input_.size(); }
  std::uint64_t injectedBytes() const { return injected_; }

  // The rate UART0 is set to (UBRR0, U2X0), in bits per second.
  double uartBaud() const;
  // Whether UART0's receiver is on (RXEN0). simavr takes input either way.
  bool uartReceiving() const;
  // Bytes on the RX line back to back, one every UART frame time (simavr's, 11 bits at
  // the firmware's baud), whether or not the firmware keeps up, as a serial line delivers
  // them to the chip: the ATmega328P's receiver holds two bytes in UDR0's buffer and one
  // in its shift register, and a byte that starts arriving with all three full is lost
  // and sets DOR0 (datasheet, "Data OverRun"). simavr's own 63-byte FIFO would hold them
  // instead, which no chip does. Queued after anything still on the line; send() and
  // this may be mixed, the line's bytes then count against the same three.
  void sendAtLineRate(const std::uint8_t* data, std::size_t len);
  void sendAtLineRate(const std::vector<std::uint8_t>& data) { sendAtLineRate(data.data(), data.size()); }
  std::size_t lineRatePending() const { return line_.size(); }
  std::uint64_t uartCyclesPerByte() const;  // simavr's byte time at UART0's current setting
  std::uint64_t lineRateDelivered() const { return lineDelivered_; }  // into the receiver
  std::uint64_t lineRateLost() const { return lineLost_; }            // overrun: never seen by the firmware

  // ---- pins ----
  // Starts recording edges on a pin; the name is free text, used to look it up again.
  PinTrace& tracePin(const std::string& name, char port, int bit);
  PinTrace& tracePin(const std::string& name) {
    const PinRef p = parsePin(name);
    return tracePin(name, p.port, p.bit);
  }
  const PinTrace& pin(const std::string& name) const;
  // Current output level from the port registers (PORTx & DDRx), not the trace.
  bool pinLevel(char port, int bit) const;

  // ---- diagnostics ----
  const std::vector<std::string>& log() const { return log_; }
  std::size_t logErrors() const { return logErrors_; }

  // ---- data memory, as a debugger sees it ----
  // The data-space address of an ELF symbol (a static variable: its ELF value less the
  // 0x800000 data offset), nullopt when the ELF has none of that name.
  std::optional<std::uint32_t> dataSymbol(const std::string& name) const;
  // Writes bytes into SRAM at a data-space address, between instructions. Throws SimError
  // for a range outside SRAM.
  void writeData(std::uint32_t address, const std::vector<std::uint8_t>& bytes);

  // The flash as it is now (the firmware may have rewritten it through SPM).
  const std::uint8_t* flash() const;
  std::size_t flashSize() const;

  // Escape hatch for what this class does not wrap.
  avr_t* raw() { return avr_.get(); }

  // Internal: called by the simavr logger trampoline.
  void appendLog(int level, std::string line);

 private:
  struct AvrDeleter {
    void operator()(avr_t* avr) const;
  };
  struct PinHook {
    Simulator* sim;
    PinTrace trace;
  };

  static void uartOutHook(avr_irq_t* irq, std::uint32_t value, void* param);
  static void uartXonHook(avr_irq_t* irq, std::uint32_t value, void* param);
  static void uartXoffHook(avr_irq_t* irq, std::uint32_t value, void* param);
  static void pinHook(avr_irq_t* irq, std::uint32_t value, void* param);
  static std::uint64_t lineTick(avr_t* avr, std::uint64_t when, void* param);

  template <typename Load>
  void construct(const Load& load);
  void load(const std::string& elfPath);
  void loadImage(const FlashImage& image);
  void makeCore();
  void finishCore();
  void relaxLevelInterrupts();
  void unregisterLog();
  RunResult run(std::uint64_t maxCycles, const std::function<bool()>* until);
  void pumpInput();
  void endBatch();
  void wireUart();

  std::unique_ptr<avr_t, AvrDeleter> avr_;
  std::string mcu_;
  std::uint32_t frequency_ = 0;
  SimOptions options_;
  std::string firmware_;  // what a crash of the emulator names (emulator_fault.hpp)

  avr_irq_t* uartIn_ = nullptr;
  bool xon_ = false;
  bool inPump_ = false;
  std::deque<std::uint8_t> input_;
  std::uint64_t injected_ = 0;
  std::uint16_t hostSeq_ = 0;

  // simavr's UART0 (its FIFO, DOR0 bit and byte time), for the line-rate input.
  ::avr_uart_t* uart_ = nullptr;
  std::deque<std::uint8_t> line_;
  bool lineTimer_ = false;
  std::uint64_t lineDelivered_ = 0;
  std::uint64_t lineLost_ = 0;

  link::FrameDecoder decoder_;
  std::vector<UartByte> tx_;
  std::vector<link::Frame> frames_;
  std::uint64_t txCount_ = 0;
  ByteCallback onByte_;
  FrameCallback onFrame_;

  // Heap-held so the address simavr keeps for each hook survives later insertions.
  std::map<std::string, std::unique_ptr<PinHook>> pins_;

  bool stopRequested_ = false;
  bool inRun_ = false;
  std::exception_ptr callbackError_;
  std::uint64_t totalCycles_ = 0;
  double totalWall_ = 0.0;

  std::vector<std::string> log_;
  std::size_t logErrors_ = 0;
  std::map<std::string, std::uint32_t> dataSymbols_;  // of the ELF, data space only
};

}  // namespace obsctl::sim
