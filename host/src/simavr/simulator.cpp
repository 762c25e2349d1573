#include "simavr/simulator.hpp"

#include <algorithm>
#include <chrono>
#include <cstdarg>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <mutex>
#include <unordered_map>
#include <utility>

#include "simavr/elf_check.hpp"
#include "simavr/emulator_fault.hpp"
#include "simavr/simavr_c.hpp"

namespace obsctl::sim {
namespace {

// ---- logging ----
// simavr has one global logger. While any Simulator exists it is replaced by one that
// routes each message to the Simulator that owns the core, so messages end up next to the
// run they belong to instead of on the console of whoever links the library.
std::mutex gLogMutex;
std::unordered_map<const avr_t*, Simulator*> gLogTargets;
// simavr logs without a core (avr == NULL) while loading; those belong to the Simulator
// being constructed on this thread.
thread_local Simulator* tLoading = nullptr;
avr_logger_p gPreviousLogger = nullptr;
int gLogUsers = 0;

void routeLog(avr_t* avr, const int level, const char* format, va_list ap) {
  const HostCodeScope host;
  va_list copy;
  va_copy(copy, ap);
  const int n = std::vsnprintf(nullptr, 0, format, copy);
  va_end(copy);
  std::string line(n > 0 ? static_cast<std::size_t>(n) : 0u, '\0');
  if (n > 0) std::vsnprintf(line.data(), line.size() + 1, format, ap);

  Simulator* target = avr ? nullptr : tLoading;
  if (avr) {
    std::lock_guard<std::mutex> lock(gLogMutex);
    const auto it = gLogTargets.find(avr);
    if (it != gLogTargets.end()) target = it->second;
  }
  if (target) {
    target->appendLog(level, std::move(line));
  } else if (level <= LOG_ERROR) {
    std::fputs(line.c_str(), stderr);
  }
}

void acquireLogger() {
  std::lock_guard<std::mutex> lock(gLogMutex);
  if (gLogUsers++ == 0) {
    gPreviousLogger = avr_global_logger_get();
    avr_global_logger_set(routeLog);
  }
}

void releaseLogger() {
  std::lock_guard<std::mutex> lock(gLogMutex);
  if (--gLogUsers == 0) avr_global_logger_set(gPreviousLogger);
}

// ---- ELF ----
struct FirmwareImage {
  elf_firmware_t fw{};
  FirmwareImage() = default;
  FirmwareImage(const FirmwareImage&) = delete;
  FirmwareImage& operator=(const FirmwareImage&) = delete;
  // elf_read_firmware mallocs these and simavr has no function to free them.
  ~FirmwareImage() {
    std::free(fw.flash);
    std::free(fw.eeprom);
    std::free(fw.fuse);
    std::free(fw.lockbits);
    for (std::uint32_t i = 0; i < fw.symbolcount; ++i) std::free(fw.symbol[i]);
    std::free(fw.symbol);
  }
};

// simavr flags a firmware load or store beyond RAMEND as a crash but performs it anyway,
// on its ramend+1 byte heap block: a buggy firmware would corrupt the harness's heap.
// Give the core the whole 16-bit data space instead, so such accesses stay inside memory
// the core owns. malloc, because avr_terminate frees it with free().
void guardDataSpace(avr_t* avr) {
  constexpr std::size_t kDataSpace = 0x10000;  // data addresses are 16-bit
  auto* data = static_cast<std::uint8_t*>(std::calloc(kDataSpace, 1));
  if (!data) throw SimError("out of memory");
  std::memcpy(data, avr->data, static_cast<std::size_t>(avr->ramend) + 1);
  std::free(avr->data);
  avr->data = data;
}

// The same for the flash. simavr's LPM reads flash[Z] for any 16-bit Z, and its ELPM
// flash[RAMPZ:Z], 24 bits, where a chip without RAMPZ (the ATmega328P) gets r0 as the top
// byte: an ELPM in a damaged program read up to 16 MiB past a 32 KiB block and crashed
// obsctl. SPM erases or writes a page from the same address. So the core gets every
// address those can form, 16 MiB and one page; only the chip's own flash is ever loaded,
// run or shown (flashend), the rest reads as zero. calloc leaves the untouched pages
// unmapped, so the size costs address space, not memory.
void guardFlashSpace(avr_t* avr) {
  constexpr std::size_t kFlashSpace = (std::size_t{1} << 24) + 256;  // RAMPZ:Z, and the largest SPM page
  auto* flash = static_cast<std::uint8_t*>(std::calloc(kFlashSpace, 1));
  if (!flash) throw SimError("out of memory");
  // avr_init's block: the erased flash and the overflow opcode simavr puts after it.
  std::memcpy(flash, avr->flash, static_cast<std::size_t>(avr->flashend) + 4);
  std::free(avr->flash);
  avr->flash = flash;
}

// A SLEEP asks the host to wait out the cycles until the next timer event in wall-clock
// time; the harness wants the opposite, so the cycles are simply skipped (run_raw adds
// them to avr->cycle after this returns).
void sleepUnpaced(avr_t*, avr_cycle_count_t) {}

}  // namespace

const char* toString(StopReason r) {
  switch (r) {
    case StopReason::CycleLimit: return "cycle limit";
    case StopReason::Condition: return "condition";
    case StopReason::Stopped: return "stopped";
    case StopReason::Crashed: return "crashed";
    case StopReason::Done: return "done";
  }
  return "?";
}

PinRef parsePin(const std::string& name) {
  if (name.size() == 3 && (name[0] == 'P' || name[0] == 'p') && name[2] >= '0' && name[2] <= '7') {
    const char port = static_cast<char>(name[1] & ~0x20);
    if (port >= 'A' && port <= 'L') return {port, name[2] - '0'};
  }
  if (name.size() >= 2 && (name[0] == 'D' || name[0] == 'd')) {
    char* end = nullptr;
    const long d = std::strtol(name.c_str() + 1, &end, 10);
    if (end && *end == '\0') {
      // Arduino Uno / Duemilanove (ATmega328P): D0-D7 = PD0-PD7, D8-D13 = PB0-PB5.
      if (d >= 0 && d <= 7) return {'D', static_cast<int>(d)};
      if (d >= 8 && d <= 13) return {'B', static_cast<int>(d - 8)};
    }
  }
  throw SimError("unknown pin '" + name + "' (use PD6 or D6)");
}

void Simulator::AvrDeleter::operator()(avr_t* avr) const {
  // simavr 1.6 leaves a core that reached cpu_Done allocated; other versions terminate
  // it themselves (flash is then NULL), and terminating twice is not safe everywhere.
  if (avr->flash) avr_terminate(avr);
  std::free(avr);  // avr_core_allocate mallocs the core
}

Simulator::Simulator(const std::string& elfPath, const SimOptions& options)
    : options_(options), firmware_("firmware ELF " + elfPath) {
  checkAvrElf(elfPath);
  construct([&] { load(elfPath); });
}

Simulator::Simulator(const FlashImage& image, const SimOptions& options)
    : options_(options), firmware_("flash image for the " + image.mcu) {
  construct([&] { loadImage(image); });
}

template <typename Load>
void Simulator::construct(const Load& loadCore) {
  // Held for the object's lifetime (released in ~Simulator), and from here on so that
  // loading messages are routed too. The destructor does not run for a throwing
  // constructor, hence the catch.
  acquireLogger();
  tLoading = this;
  try {
    loadCore();
    tLoading = nullptr;
  } catch (const SimError& e) {
    tLoading = nullptr;
    unregisterLog();
    avr_.reset();
    releaseLogger();
    // simavr's own explanation, when it gave one, is worth more than ours alone (on the
    // same line: a message is one line).
    std::string why = e.what();
    for (const std::string& line : log_)
      if (!line.empty()) why += "; simavr: " + line;
    throw SimError(why);
  } catch (...) {
    tLoading = nullptr;
    unregisterLog();
    avr_.reset();
    releaseLogger();
    throw;
  }
}

// The core for mcu_, initialised and registered for logging; no program yet.
void Simulator::makeCore() {
  avr_t* raw = avr_make_mcu_by_name(mcu_.c_str());
  if (!raw) throw SimError("simavr does not know MCU '" + mcu_ + "'");
  avr_.reset(raw);
  {
    std::lock_guard<std::mutex> lock(gLogMutex);
    gLogTargets[raw] = this;
  }
  avr_init(raw);
  guardDataSpace(raw);
  guardFlashSpace(raw);
  raw->log = static_cast<unsigned>(options_.logLevel) & 0x0Fu;  // for simavr's own checks
}

void Simulator::load(const std::string& elfPath) {
  FirmwareImage image;
  if (elf_read_firmware(elfPath.c_str(), &image.fw) != 0) throw SimError("simavr cannot read " + elfPath);
  if (image.fw.flashsize == 0) throw SimError(elfPath + " has no .text");

  mcu_ = image.fw.mmcu[0] ? std::string(image.fw.mmcu) : options_.mcu;
  frequency_ = image.fw.frequency ? image.fw.frequency : options_.frequencyHz;
  if (mcu_.empty()) throw SimError(elfPath + " has no .mmcu section naming the MCU, and no MCU was given");
  if (frequency_ == 0) throw SimError(elfPath + " has no .mmcu section giving F_CPU, and no frequency was given");

  makeCore();
  const avr_t* raw = avr_.get();
  // avr_loadcode aborts on an image larger than the flash, and .fuse is copied into a
  // fixed array: both checked against this MCU before simavr sees them.
  const std::uint64_t flashEnd = static_cast<std::uint64_t>(image.fw.flashbase) + image.fw.flashsize;
  if (flashEnd > static_cast<std::uint64_t>(raw->flashend) + 1)
    throw SimError(elfPath + ": the image ends at flash byte " + std::to_string(flashEnd) + ", past the " +
                   std::to_string(raw->flashend + 1) + " bytes of the " + mcu_);
  if (image.fw.fusesize > sizeof raw->fuse)
    throw SimError(elfPath + ": .fuse holds " + std::to_string(image.fw.fusesize) + " bytes, the " + mcu_ + " has " +
                   std::to_string(sizeof raw->fuse));
  if (image.fw.eesize > static_cast<std::uint32_t>(raw->e2end) + 1)
    throw SimError(elfPath + ": .eeprom holds " + std::to_string(image.fw.eesize) + " bytes, more than the " + mcu_ + "'s");
  // simavr keeps a symbol's ELF value: data space is 0x800000 up in an AVR ELF.
  for (std::uint32_t i = 0; i < image.fw.symbolcount; ++i) {
    const avr_symbol_t* sym = image.fw.symbol[i];
    if (sym != nullptr && sym->addr >= 0x800000u && sym->addr < 0x810000u) dataSymbols_[sym->symbol] = sym->addr - 0x800000u;
  }
  image.fw.frequency = frequency_;  // avr_load_firmware copies it into the core
  avr_load_firmware(avr_.get(), &image.fw);
  finishCore();
}

void Simulator::loadImage(const FlashImage& image) {
  mcu_ = image.mcu;
  frequency_ = image.frequencyHz;
  if (frequency_ == 0) throw SimError("no clock frequency given for the flash image");
  makeCore();
  avr_t* raw = avr_.get();
  const std::size_t size = static_cast<std::size_t>(raw->flashend) + 1;
  if (image.bytes.size() != size)
    throw SimError("flash image of " + std::to_string(image.bytes.size()) + " bytes for " + mcu_ + "'s " +
                   std::to_string(size));
  if (image.resetAddress >= size || image.resetAddress % 2 != 0)
    throw SimError("reset address " + std::to_string(image.resetAddress) + " is not a word in the flash");
  std::memcpy(raw->flash, image.bytes.data(), size);
  raw->frequency = frequency_;
  // The whole flash is code: what runs is whatever the bootloader wrote there.
  raw->codeend = raw->flashend;
  raw->reset_pc = image.resetAddress;
  raw->pc = image.resetAddress;
  finishCore();
}

void Simulator::finishCore() {
  avr_->sleep = sleepUnpaced;
  if (!options_.strictLevelInterrupts) relaxLevelInterrupts();
  wireUart();
}

void Simulator::relaxLevelInterrupts() {
  // While INT0/INT1 (PD2/PD3) are low in low-level mode, which is the reset default,
  // simavr polls them with a cycle timer every cycle, even with the interrupt masked.
  // PD3 is also OC2B, a PWM output: a low PWM phase would cut every SLEEP to one cycle
  // and run the whole core at a fraction of its speed.
  for (std::uint8_t i = 0; i < 2; ++i) avr_extint_set_strict_lvl_trig(avr_.get(), i, 0);
}

void Simulator::externalReset() {
  avr_t* avr = avr_.get();
  avr_reset(avr);
  avr_regbit_set(avr, avr->reset_flags.extrf);
  // simavr's reset turns its per-cycle level polling back on.
  if (!options_.strictLevelInterrupts) relaxLevelInterrupts();
  input_.clear();
  xon_ = false;
  // The reset cancelled every cycle timer, the line's among them.
  line_.clear();
  lineTimer_ = false;
}

// simavr keeps the rate to itself (cycles per byte only): from UART0's own register bits.
double Simulator::uartBaud() const {
  avr_t* avr = avr_.get();
  const unsigned ubrr = avr_regbit_get(avr, uart_->ubrrl) | (avr_regbit_get(avr, uart_->ubrrh) << 8);
  const unsigned divisor = avr_regbit_get(avr, uart_->u2x) ? 8u : 16u;
  return static_cast<double>(frequency_) / (divisor * (ubrr + 1.0));
}

bool Simulator::uartReceiving() const { return avr_regbit_get(avr_.get(), uart_->rxen) != 0; }

const std::uint8_t* Simulator::flash() const { return avr_->flash; }

std::optional<std::uint32_t> Simulator::dataSymbol(const std::string& name) const {
  const auto it = dataSymbols_.find(name);
  if (it == dataSymbols_.end()) return std::nullopt;
  return it->second;
}

void Simulator::writeData(std::uint32_t address, const std::vector<std::uint8_t>& bytes) {
  // SRAM only: below it are the registers and I/O, whose writes have side effects that a
  // plain store into data[] would skip.
  const std::uint32_t sram = static_cast<std::uint32_t>(avr_->ioend) + 1u;  // 0x100 on the ATmega328P
  if (address < sram || static_cast<std::uint64_t>(address) + bytes.size() > static_cast<std::uint64_t>(avr_->ramend) + 1)
    throw SimError("writeData: bytes " + std::to_string(address) + ".." + std::to_string(address + bytes.size()) +
                   " are not within the SRAM of the " + mcu_);
  std::copy(bytes.begin(), bytes.end(), avr_->data + address);
}
std::size_t Simulator::flashSize() const { return static_cast<std::size_t>(avr_->flashend) + 1; }

void Simulator::unregisterLog() {
  std::lock_guard<std::mutex> lock(gLogMutex);
  gLogTargets.erase(avr_.get());
}

Simulator::~Simulator() {
  unregisterLog();
  // Before the members go: simavr's hooks point at them.
  avr_.reset();
  releaseLogger();
}

void Simulator::appendLog(int level, std::string line) {
  // simavr's default logger filters by avr->log; a replacement logger gets everything.
  if (level > static_cast<int>(options_.logLevel)) return;
  while (!line.empty() && (line.back() == '\n' || line.back() == '\r')) line.pop_back();
  if (level <= LOG_ERROR) ++logErrors_;
  if (options_.echoLog) std::fprintf(stderr, "simavr: %s\n", line.c_str());
  log_.push_back(std::move(line));
}

void Simulator::wireUart() {
  avr_t* avr = avr_.get();
  // Default flags make every poll of UCSR0A usleep and echo TX bytes to the console.
  std::uint32_t flags = 0;
  if (avr_ioctl(avr, AVR_IOCTL_UART_GET_FLAGS('0'), &flags) != 0) throw SimError(mcu_ + " has no UART0");
  flags &= ~static_cast<std::uint32_t>(AVR_UART_FLAG_POLL_SLEEP | AVR_UART_FLAG_STDIO);
  avr_ioctl(avr, AVR_IOCTL_UART_SET_FLAGS('0'), &flags);

  const auto irq = [&](int which) {
    avr_irq_t* i = avr_io_getirq(avr, AVR_IOCTL_UART_GETIRQ('0'), which);
    if (!i) throw SimError("simavr gives no UART0 IRQ " + std::to_string(which));
    return i;
  };
  uartIn_ = irq(UART_IRQ_INPUT);
  // The UART's own state, for the line-rate input: simavr has no ioctl for its FIFO's fill
  // or DOR0, but avr_uart_t is public and each io module starts with its avr_io_t.
  for (avr_io_t* io = avr->io_port; io; io = io->next)
    if (io->kind && std::strcmp(io->kind, "uart") == 0 && reinterpret_cast<avr_uart_t*>(io)->name == '0')
      uart_ = reinterpret_cast<avr_uart_t*>(io);
  if (!uart_) throw SimError(mcu_ + ": simavr's UART0 not found");
  avr_irq_register_notify(irq(UART_IRQ_OUTPUT), uartOutHook, this);
  avr_irq_register_notify(irq(UART_IRQ_OUT_XON), uartXonHook, this);
  avr_irq_register_notify(irq(UART_IRQ_OUT_XOFF), uartXoffHook, this);
}

// ---- UART hooks (run inside avr_run) ----

// Ends simavr's instruction batch after the current instruction, so that host code
// reacting to an event (a predicate, requestStop, a send from a callback) acts at the
// instruction where it happened rather than wherever the batch would have ended.
// The limit too: a timer registered later in the same instruction (the UART's TX clock,
// on the very UDR0 write that raised the event) re-derives the batch from it.
void Simulator::endBatch() {
  avr_->run_cycle_count = 1;
  avr_->run_cycle_limit = 1;
}

void Simulator::uartOutHook(avr_irq_t*, std::uint32_t value, void* param) {
  const HostCodeScope host;
  auto* self = static_cast<Simulator*>(param);
  self->endBatch();
  const UartByte b{self->avr_->cycle, static_cast<std::uint8_t>(value)};
  ++self->txCount_;
  if (self->options_.keepTxBytes) self->tx_.push_back(b);
  auto frame = self->decoder_.feed(b.value, b.cycle);
  // An exception must not unwind through simavr's C frames: park it, stop, and rethrow
  // from run() once avr_run has returned.
  try {
    if (self->onByte_) self->onByte_(b);
    if (frame && self->onFrame_) self->onFrame_(*frame);
  } catch (...) {
    if (!self->callbackError_) self->callbackError_ = std::current_exception();
    self->stopRequested_ = true;
  }
  if (frame && self->options_.keepFrames) self->frames_.push_back(std::move(*frame));
}

// simavr raises XON (repeatedly) whenever the firmware reads UDR0 or UCSR0A with the RX
// FIFO empty, and XOFF once it is full; bytes raised in between are queued, bytes raised
// while full are dropped. So: push while XON, stop at XOFF.
void Simulator::uartXonHook(avr_irq_t*, std::uint32_t, void* param) {
  const HostCodeScope host;
  auto* self = static_cast<Simulator*>(param);
  self->xon_ = true;
  self->pumpInput();
}

void Simulator::uartXoffHook(avr_irq_t*, std::uint32_t value, void* param) {
  const HostCodeScope host;
  auto* self = static_cast<Simulator*>(param);
  if (value) self->xon_ = false;
}

void Simulator::pumpInput() {
  // Raising INPUT can raise XOFF (and nothing else re-enters here), but guard anyway: a
  // nested pump would push bytes out of order.
  if (inPump_) return;
  inPump_ = true;
  while (xon_ && !input_.empty()) {
    const std::uint8_t b = input_.front();
    input_.pop_front();
    ++injected_;
    avr_raise_irq(uartIn_, b);
  }
  inPump_ = false;
}

void Simulator::send(const std::uint8_t* data, std::size_t len) {
  input_.insert(input_.end(), data, data + len);
  // From a callback (inside avr_run) the bytes wait for the end of the instruction in
  // progress, which the callback's event has made the end of the batch.
  if (!inRun_ && running()) pumpInput();
}

// The chip's receiver: two bytes in UDR0's buffer and one in the shift register. simavr's
// FIFO counts a byte from the moment it is raised, one byte time before its RXC: the byte
// raised at the previous tick, complete now, is the shift register's.
constexpr std::size_t kChipRxHeld = 3;

void Simulator::sendAtLineRate(const std::uint8_t* data, std::size_t len) {
  line_.insert(line_.end(), data, data + len);
  if (!lineTimer_ && !line_.empty() && avr_->flash) {
    lineTimer_ = true;
    avr_cycle_timer_register(avr_.get(), 1, lineTick, this);
  }
}

std::uint64_t Simulator::uartCyclesPerByte() const { return uart_->cycles_per_byte; }

std::uint64_t Simulator::lineTick(avr_t* avr, std::uint64_t when, void* param) {
  const HostCodeScope host;
  auto* self = static_cast<Simulator*>(param);
  avr_uart_t* u = self->uart_;
  if (self->line_.empty()) {
    self->lineTimer_ = false;
    return 0;
  }
  const std::uint8_t b = self->line_.front();
  self->line_.pop_front();
  // uart_fifo_get_read_size, which simavr's header only defines with DEFINE_FIFO.
  const std::size_t held = (u->input.write + uart_fifo_fifo_size - u->input.read) & (uart_fifo_fifo_size - 1);
  if (avr_regbit_get(avr, u->rxen) && held < kChipRxHeld) {
    ++self->lineDelivered_;
    avr_raise_irq(self->uartIn_, b);
  } else {
    // Overrun (or the receiver off): the byte never reaches UDR0. simavr clears DOR0
    // again at the next UDR0 read that leaves its FIFO not full, i.e. the next read.
    ++self->lineLost_;
    if (avr_regbit_get(avr, u->rxen)) avr_regbit_setto(avr, u->dor, 1);
  }
  if (self->line_.empty()) {
    self->lineTimer_ = false;
    return 0;
  }
  return when + u->cycles_per_byte;
}

std::uint16_t Simulator::sendCommand(std::uint8_t type, const std::vector<std::uint8_t>& payload) {
  std::vector<std::uint8_t> wire;
  try {
    wire = link::encodeFrame(type, hostSeq_, payload);
  } catch (const std::length_error& e) {
    throw SimError(std::string("command: ") + e.what());
  }
  send(wire);
  return hostSeq_++;
}

void Simulator::requestStop() {
  stopRequested_ = true;
  if (!done()) endBatch();
}

std::vector<link::Frame> Simulator::takeFrames() {
  std::vector<link::Frame> out;
  out.swap(frames_);
  return out;
}

// ---- pins ----

PinTrace& Simulator::tracePin(const std::string& name, char port, int bit) {
  if (!avr_->flash) throw SimError("the core has terminated");
  if (bit < 0 || bit > 7) throw SimError("pin bit out of range: " + std::to_string(bit));
  if (pins_.count(name)) throw SimError("pin '" + name + "' is already traced");
  avr_irq_t* irq = avr_io_getirq(avr_.get(), AVR_IOCTL_IOPORT_GETIRQ(port), bit);
  if (!irq) throw SimError(mcu_ + " has no port " + std::string(1, port));
  auto hook = std::make_unique<PinHook>(PinHook{this, PinTrace(name, port, bit, pinLevel(port, bit), cycle())});
  avr_irq_register_notify(irq, pinHook, hook.get());
  return pins_.emplace(name, std::move(hook)).first->second->trace;
}

void Simulator::pinHook(avr_irq_t*, std::uint32_t value, void* param) {
  const HostCodeScope host;
  auto* hook = static_cast<PinHook*>(param);
  hook->sim->endBatch();
  // Stamped when simavr delivers the edge: timer-driven edges are processed after the
  // instruction in progress, so they can lag the exact compare match by up to an
  // instruction (1-4 cycles). Deterministic, and averaged out over periods.
  hook->trace.record(hook->sim->avr_->cycle, value != 0);
}

const PinTrace& Simulator::pin(const std::string& name) const {
  const auto it = pins_.find(name);
  if (it == pins_.end()) throw SimError("pin '" + name + "' is not traced");
  return it->second->trace;
}

bool Simulator::pinLevel(char port, int bit) const {
  if (!avr_->flash) return false;
  avr_ioport_state_t st{};
  if (avr_ioctl(avr_.get(), AVR_IOCTL_IOPORT_GETSTATE(port), &st) != 0) throw SimError(mcu_ + " has no port " + std::string(1, port));
  return ((st.port & st.ddr) >> bit) & 1u;
}

// ---- running ----

std::uint64_t Simulator::cycle() const { return avr_->cycle; }
double Simulator::seconds() const { return static_cast<double>(avr_->cycle) / frequency_; }
std::uint64_t Simulator::cyclesFor(double s) const {
  if (!(s > 0)) return 0;
  const double cycles = s * frequency_ + 0.5;
  // Past 2^64 (or infinite) the conversion is undefined: as many cycles as there are.
  return cycles < 18446744073709551616.0 ? static_cast<std::uint64_t>(cycles) : UINT64_MAX;
}

bool Simulator::crashed() const { return avr_->state == cpu_Crashed; }
bool Simulator::done() const { return avr_->state == cpu_Done; }
bool Simulator::running() const { return !crashed() && !done(); }

double Simulator::simulatedMHz() const { return totalWall_ > 0 ? static_cast<double>(totalCycles_) / totalWall_ / 1e6 : 0.0; }

RunResult Simulator::runCycles(std::uint64_t cycles) { return run(cycles, nullptr); }
RunResult Simulator::runSeconds(double s) { return run(cyclesFor(s), nullptr); }
RunResult Simulator::runUntil(const std::function<bool()>& until, std::uint64_t maxCycles) {
  return run(maxCycles, &until);
}

RunResult Simulator::run(std::uint64_t maxCycles, const std::function<bool()>* until) {
  RunResult r;
  avr_t* avr = avr_.get();
  const std::uint64_t start = avr->cycle;
  const std::uint64_t target = maxCycles > UINT64_MAX - start ? UINT64_MAX : start + maxCycles;
  stopRequested_ = false;
  const auto wall0 = std::chrono::steady_clock::now();
  r.reason = StopReason::CycleLimit;
  if (until && (*until)()) {
    r.reason = StopReason::Condition;
  } else {
    while (avr->cycle < target) {
      // simavr 1.6 runs instructions in batches of up to run_cycle_limit cycles per
      // avr_run, each batch ending early at the next timer event or pending interrupt, so
      // batching changes no timing; avr_init's limit of 1 only makes every instruction a
      // separate call. Batches may run to the target, not past it (run_cycle_count is
      // the batch in hand, set by the previous call). A sleeping core still jumps to its
      // next timer event, or 1000 cycles without one, so it can overrun the target.
      const std::uint64_t left = target - avr->cycle;
      avr->run_cycle_limit = left;
      if (avr->run_cycle_count > left) avr->run_cycle_count = left;
      inRun_ = true;
      int state = 0;
      {
        const EmulatorFaultScope emulator(avr, firmware_.c_str());
        state = avr_run(avr);
      }
      inRun_ = false;
      if (state == cpu_Done) { r.reason = StopReason::Done; break; }
      if (state == cpu_Crashed) { r.reason = StopReason::Crashed; break; }
      // Bytes sent by a callback (or while XON was already up and nothing read UDR0).
      if (xon_ && !input_.empty()) pumpInput();
      if (stopRequested_) { r.reason = StopReason::Stopped; break; }
      if (until && (*until)()) { r.reason = StopReason::Condition; break; }
    }
  }
  if (r.reason == StopReason::CycleLimit && crashed()) r.reason = StopReason::Crashed;
  if (r.reason == StopReason::CycleLimit && done()) r.reason = StopReason::Done;
  r.wallSeconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  r.cycles = avr->cycle - start;
  totalCycles_ += r.cycles;
  totalWall_ += r.wallSeconds;
  stopRequested_ = false;
  if (callbackError_) std::rethrow_exception(std::exchange(callbackError_, nullptr));
  return r;
}

}  // namespace obsctl::sim
