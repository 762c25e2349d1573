// The harness on fixture firmware (fixtures/harness_fixture.c) whose behaviour is known
// exactly: a boot frame, four fast-PWM outputs, a UART echo that sleeps when idle.
#include <gtest/gtest.h>

#include <csignal>
#include <cstdio>
#include <fstream>
#include <random>
#include <string>

#include "simavr/simavr_c.hpp"
#include "simavr/simulator.hpp"

namespace obsctl::sim {
namespace {

std::string fixture(const std::string& name) { return std::string(OBSCTL_SIM_FIXTURE_DIR) + "/" + name + ".elf"; }

bool haveFixture(const std::string& name) { return std::ifstream(fixture(name)).good(); }

#define REQUIRE_FIXTURE(name) \
  ASSERT_TRUE(haveFixture(name)) << "fixture " << fixture(name) << " not built (the build makes it with avr-gcc)"

constexpr std::uint64_t kCyclesPerByte = 176;  // 1 Mbaud at 16 MHz, simavr's 11-bit frame

// Runs until the boot frame is in (it is the first thing the fixture does).
void boot(Simulator& sim) {
  const RunResult r = sim.runUntil([&] { return !sim.frames().empty(); }, 1'000'000);
  ASSERT_EQ(r.reason, StopReason::Condition);
}

TEST(Harness, LoadsMcuAndFrequencyFromTheElf) {
  REQUIRE_FIXTURE("harness_fixture");
  Simulator sim(fixture("harness_fixture"));
  EXPECT_EQ(sim.mcu(), "atmega328p");
  EXPECT_EQ(sim.frequency(), 16'000'000u);
  EXPECT_EQ(sim.cycle(), 0u);
  EXPECT_TRUE(sim.running());
  EXPECT_EQ(sim.cyclesFor(0.5), 8'000'000u);
}

TEST(Harness, DecodesTheBootFrame) {
  REQUIRE_FIXTURE("harness_fixture");
  Simulator sim(fixture("harness_fixture"));
  boot(sim);
  ASSERT_EQ(sim.frames().size(), 1u);
  const link::Frame& f = sim.frames()[0];
  EXPECT_EQ(f.type, OBSCTL_PROTO_MSG_PING_REPLY);
  EXPECT_EQ(f.seq, 7u);
  obsctl_proto_ping_reply_t r{};
  const obsctl_proto_frame_t v = f.view();
  ASSERT_EQ(obsctl_proto_decode_ping_reply(&v, &r), OBSCTL_PROTO_OK);
  EXPECT_EQ(r.cmd_seq, 0x1234u);
  EXPECT_EQ(r.version, OBSCTL_PROTO_VERSION);
  for (unsigned i = 0; i < OBSCTL_PROTO_SPEC_HASH_BYTES; ++i) EXPECT_EQ(r.spec_hash[i], i);
  EXPECT_EQ(sim.frameStats().corrupt(), 0u);
  // The frame's bytes went out back to back at the line rate, and its cycle is the delimiter's.
  const auto& tx = sim.txBytes();
  ASSERT_EQ(tx.size(), OBSCTL_PROTO_WIRE_BYTES(OBSCTL_PROTO_PING_REPLY_PAYLOAD_BYTES));
  EXPECT_EQ(f.cycle, tx.back().cycle);
  for (std::size_t i = 2; i < tx.size(); ++i) {
    const std::uint64_t gap = tx[i].cycle - tx[i - 1].cycle;
    EXPECT_GE(gap, kCyclesPerByte - 8) << i;
    EXPECT_LE(gap, kCyclesPerByte + 8) << i;
  }
  EXPECT_EQ(sim.logErrors(), 0u);
}

TEST(Harness, EchoesLongBurstsWithoutLosingAByte) {
  REQUIRE_FIXTURE("harness_fixture");
  Simulator sim(fixture("harness_fixture"));
  boot(sim);
  std::size_t echoed = sim.txBytes().size();
  std::mt19937 rng(42);
  // Bursts far larger than simavr's 63-byte RX FIFO, with every byte value. Not one
  // endless burst: the fixture's polled TX needs a few cycles more per byte than RX
  // delivers (simavr restarts the TX clock at each UDR0 write), so its 64-byte ring
  // would overflow after ~1700 bytes, as it would on a chip with this firmware.
  for (int chunk = 0; chunk < 10; ++chunk) {
    std::vector<std::uint8_t> burst(500);
    for (auto& b : burst) b = static_cast<std::uint8_t>(rng());
    const std::uint64_t before = sim.injectedBytes();
    sim.send(burst);
    const RunResult r = sim.runUntil([&] { return sim.txBytes().size() == echoed + burst.size(); },
                                     burst.size() * kCyclesPerByte * 2 + 100'000);
    ASSERT_EQ(r.reason, StopReason::Condition) << sim.txBytes().size() - echoed << " echoed";
    EXPECT_EQ(sim.pendingInput(), 0u);
    EXPECT_EQ(sim.injectedBytes() - before, burst.size());
    for (std::size_t i = 0; i < burst.size(); ++i) ASSERT_EQ(sim.txBytes()[echoed + i].value, burst[i]) << chunk << ":" << i;
    // Injection never outran the line: 500 bytes take at least 499 byte times to echo.
    EXPECT_GE(sim.txBytes().back().cycle - sim.txBytes()[echoed].cycle, (burst.size() - 1) * kCyclesPerByte);
    echoed = sim.txBytes().size();
    if (chunk == 0) std::printf("[ sim ] echo: %.1f simulated MHz\n", r.simulatedMHz());
  }
  for (const std::string& line : sim.log()) EXPECT_EQ(line.find("overrun"), std::string::npos) << line;
  EXPECT_EQ(sim.logErrors(), 0u);
}

// sendAtLineRate: one byte per byte time whatever the firmware does, and what the chip's
// receiver (two buffered bytes and one in the shift register) cannot hold is lost, with
// DOR0, as on the chip. The fixture's RX interrupt is switched off from outside for the
// lossy half (RXCIE0 in the core's data space), so its echo shows exactly what was kept.
TEST(Harness, LineRateInputKeepsWhatTheChipsReceiverHolds) {
  REQUIRE_FIXTURE("harness_fixture");
  Simulator sim(fixture("harness_fixture"));
  boot(sim);
  ASSERT_EQ(sim.uartCyclesPerByte(), kCyclesPerByte);
  std::size_t echoed = sim.txBytes().size();

  // Read as fast as they come: all of them, one byte time apart.
  std::vector<std::uint8_t> burst(300);
  for (std::size_t i = 0; i < burst.size(); ++i) burst[i] = static_cast<std::uint8_t>(i * 7 + 1);
  sim.sendAtLineRate(burst);
  RunResult r = sim.runUntil([&] { return sim.txBytes().size() == echoed + burst.size(); },
                             burst.size() * kCyclesPerByte * 2 + 100'000);
  ASSERT_EQ(r.reason, StopReason::Condition) << sim.txBytes().size() - echoed << " echoed";
  EXPECT_EQ(sim.lineRateDelivered(), burst.size());
  EXPECT_EQ(sim.lineRateLost(), 0u);
  EXPECT_EQ(sim.lineRatePending(), 0u);
  for (std::size_t i = 0; i < burst.size(); ++i) ASSERT_EQ(sim.txBytes()[echoed + i].value, burst[i]) << i;
  EXPECT_GE(sim.txBytes().back().cycle - sim.txBytes()[echoed].cycle, (burst.size() - 2) * kCyclesPerByte);
  echoed = sim.txBytes().size();

  // Not read at all: three kept, the rest lost, DOR0 up until the next read.
  constexpr std::uint16_t kUcsr0a = 0xC0, kUcsr0b = 0xC1;
  constexpr std::uint8_t kDor0 = 1u << 3, kRxcie0 = 1u << 7;
  sim.raw()->data[kUcsr0b] &= static_cast<std::uint8_t>(~kRxcie0);
  const std::vector<std::uint8_t> ten{0x10, 0x11, 0x12, 0x13, 0x14, 0x15, 0x16, 0x17, 0x18, 0x19};
  sim.sendAtLineRate(ten);
  sim.runCycles(ten.size() * kCyclesPerByte * 2);
  EXPECT_EQ(sim.lineRateLost(), ten.size() - 3);
  EXPECT_EQ(sim.lineRateDelivered(), burst.size() + 3);
  EXPECT_TRUE(sim.raw()->data[kUcsr0a] & kDor0);
  EXPECT_EQ(sim.txBytes().size(), echoed);
  sim.raw()->data[kUcsr0b] |= kRxcie0;
  r = sim.runUntil([&] { return sim.txBytes().size() == echoed + 3; }, 100'000);
  ASSERT_EQ(r.reason, StopReason::Condition);
  for (std::size_t i = 0; i < 3; ++i) EXPECT_EQ(sim.txBytes()[echoed + i].value, ten[i]) << i;
  EXPECT_FALSE(sim.raw()->data[kUcsr0a] & kDor0) << "DOR0 is cleared by the next read of UDR0";
}

TEST(Harness, BytesSentFromACallbackArePumpedToo) {
  REQUIRE_FIXTURE("harness_fixture");
  Simulator sim(fixture("harness_fixture"));
  int frames = 0;
  sim.onFrame([&](const link::Frame& f) {
    ++frames;
    // Echo the frame back: the fixture echoes it again, so frames keep coming.
    if (frames < 5) {
      std::uint8_t w[OBSCTL_PROTO_MAX_WIRE_BYTES];
      std::size_t len = 0;
      ASSERT_EQ(obsctl_proto_encode(f.type, static_cast<std::uint16_t>(f.seq + 1), f.payload.data(), f.payload.size(),
                                    w, sizeof w, &len),
                OBSCTL_PROTO_OK);
      sim.send(w, len);
    }
  });
  sim.runCycles(2'000'000);
  EXPECT_EQ(frames, 5);
  ASSERT_EQ(sim.frames().size(), 5u);
  EXPECT_EQ(sim.frames().back().seq, 11u);
  EXPECT_EQ(sim.frameStats().seqGaps, 0u);
}

TEST(Harness, RequestStopFromACallback) {
  REQUIRE_FIXTURE("harness_fixture");
  Simulator sim(fixture("harness_fixture"));
  sim.onFrame([&](const link::Frame&) { sim.requestStop(); });
  const RunResult r = sim.runSeconds(1.0);
  EXPECT_EQ(r.reason, StopReason::Stopped);
  ASSERT_EQ(sim.frames().size(), 1u);
  // The UART IRQ fires inside the instruction that writes UDR0; the run stops once that
  // instruction (at most 4 cycles) has completed.
  EXPECT_GE(sim.cycle(), sim.frames()[0].cycle);
  EXPECT_LE(sim.cycle(), sim.frames()[0].cycle + 4u);
}

TEST(Harness, ACallbackThatThrowsStopsTheRun) {
  REQUIRE_FIXTURE("harness_fixture");
  Simulator sim(fixture("harness_fixture"));
  sim.onFrame([](const link::Frame&) { throw std::runtime_error("seen"); });
  EXPECT_THROW(sim.runSeconds(1.0), std::runtime_error);
  EXPECT_LT(sim.cycle(), 100'000u);
  sim.onFrame(nullptr);
  EXPECT_EQ(sim.runCycles(1000).reason, StopReason::CycleLimit);  // usable afterwards
}

struct PwmCase {
  const char* pin;
  std::uint64_t period;  // cycles
  unsigned ocr;
};

TEST(Harness, MeasuresFastPwmDutyFromPinEdges) {
  REQUIRE_FIXTURE("harness_fixture");
  Simulator sim(fixture("harness_fixture"));
  // Timer0 /8 and Timer2 /1, TOP 0xFF; compare values from the fixture.
  const PwmCase cases[] = {{"D6", 2048, 63}, {"D5", 2048, 191}, {"D11", 256, 127}, {"D3", 256, 31}};
  for (const PwmCase& c : cases) sim.tracePin(c.pin);
  sim.runCycles(200'000);
  for (const PwmCase& c : cases) {
    const PinTrace& t = sim.pin(c.pin);
    const auto periods = t.periods(50'000);  // past the start-up
    ASSERT_GT(periods.size(), 10u) << c.pin;
    // The datasheet's fast PWM is high for OCR+1 of 256 timer ticks; allow the few
    // cycles by which simavr delivers a timer edge late.
    const double want = (c.ocr + 1.0) / 256.0;
    for (const PwmPeriod& p : periods) {
      EXPECT_NEAR(static_cast<double>(p.length), static_cast<double>(c.period), 8.0) << c.pin;
      EXPECT_NEAR(p.duty(), want, 8.0 / static_cast<double>(c.period) + 1.0 / 256.0) << c.pin << " at " << p.start;
    }
    EXPECT_NEAR(t.highFraction(50'000, 200'000), want, 1.0 / 256.0) << c.pin;
  }
}

TEST(Harness, SleepIsNotPacedToWallClock) {
  REQUIRE_FIXTURE("harness_fixture");
  Simulator sim(fixture("harness_fixture"));
  // The fixture sleeps between bytes; paced, 2 simulated seconds would take 2 s. Cycle
  // counts are exact; the rate is printed, not asserted (wall time is not ours to assert).
  const RunResult r = sim.runSeconds(2.0);
  EXPECT_EQ(r.reason, StopReason::CycleLimit);
  EXPECT_GE(r.cycles, 32'000'000u);
  EXPECT_LT(r.cycles, 32'000'000u + 1'000u);
  EXPECT_DOUBLE_EQ(sim.seconds(), static_cast<double>(sim.cycle()) / 16e6);
  std::printf("[ sim ] idle fixture: %.1f simulated MHz (%.3f s wall for 2 s simulated)\n", r.simulatedMHz(),
              r.wallSeconds);
}

TEST(Harness, IsDeterministic) {
  REQUIRE_FIXTURE("harness_fixture");
  const auto trace = [] {
    Simulator sim(fixture("harness_fixture"));
    sim.tracePin("D6");
    sim.runCycles(10'000);
    sim.send({1, 2, 3, 0, 4, 5});
    sim.runCycles(300'000);
    std::vector<std::uint64_t> out;
    for (const UartByte& b : sim.txBytes()) out.push_back(b.cycle * 256 + b.value);
    for (const Edge& e : sim.pin("D6").edges()) out.push_back(e.cycle * 2 + e.level);
    out.push_back(sim.cycle());
    return out;
  };
  EXPECT_EQ(trace(), trace());
}

// A fixture that ends (exits or crashes) soon after its one frame: a second of simulated
// time stops there, for that reason.
void expectEndsAfterOneFrame(Simulator& sim, StopReason why) {
  const RunResult r = sim.runSeconds(1.0);
  EXPECT_EQ(r.reason, why);
  EXPECT_LT(r.cycles, 1'000'000u);
  EXPECT_EQ(sim.frames().size(), 1u);
}

TEST(Harness, ReportsDone) {
  REQUIRE_FIXTURE("fixture_done");
  Simulator sim(fixture("fixture_done"));
  expectEndsAfterOneFrame(sim, StopReason::Done);
  EXPECT_TRUE(sim.done());
  EXPECT_FALSE(sim.running());
  // Further calls are harmless on a finished core, and it can still be inspected.
  const std::uint64_t at = sim.cycle();
  EXPECT_EQ(sim.runCycles(1000).reason, StopReason::Done);
  EXPECT_EQ(sim.cycle(), at);
  sim.send({1, 2, 3});
  EXPECT_EQ(sim.pendingInput(), 3u);
  EXPECT_NE(sim.raw(), nullptr);
  sim.tracePin("D6");
}

TEST(Harness, ReportsACrash) {
  REQUIRE_FIXTURE("fixture_crash");
  Simulator sim(fixture("fixture_crash"));
  expectEndsAfterOneFrame(sim, StopReason::Crashed);
  EXPECT_TRUE(sim.crashed());
  EXPECT_GE(sim.logErrors(), 1u);  // simavr's "invalid write address"
}

TEST(Harness, ElfWithoutMmcuNeedsExplicitValues) {
  REQUIRE_FIXTURE("fixture_no_mmcu");
  EXPECT_THROW(Simulator{fixture("fixture_no_mmcu")}, SimError);
  SimOptions o;
  o.mcu = "atmega328p";
  EXPECT_THROW(Simulator(fixture("fixture_no_mmcu"), o), SimError);  // still no frequency
  o.frequencyHz = 16'000'000;
  Simulator sim(fixture("fixture_no_mmcu"), o);
  EXPECT_EQ(sim.mcu(), "atmega328p");
  boot(sim);
  EXPECT_EQ(sim.frames().size(), 1u);
  // The .mmcu section wins over explicit values.
  REQUIRE_FIXTURE("harness_fixture");
  o.frequencyHz = 8'000'000;
  EXPECT_EQ(Simulator(fixture("harness_fixture"), o).frequency(), 16'000'000u);
}

TEST(Harness, RejectsFilesThatAreNotFirmware) {
  EXPECT_THROW(Simulator("/nonexistent/firmware.elf"), SimError);
  const std::string notElf = testing::TempDir() + "/not_an_elf.elf";
  std::ofstream(notElf) << "hello";
  EXPECT_THROW(Simulator{notElf}, SimError);
  SimOptions o;
  o.mcu = "atmega9999";
  o.frequencyHz = 1;
  REQUIRE_FIXTURE("fixture_no_mmcu");
  try {
    Simulator sim(fixture("fixture_no_mmcu"), o);
    ADD_FAILURE() << "constructed with an unknown MCU";
  } catch (const SimError& e) {
    EXPECT_NE(std::string(e.what()).find("atmega9999"), std::string::npos) << e.what();
  }
}

TEST(Harness, KeepsSimavrMessagesUpToTheChosenLevel) {
  REQUIRE_FIXTURE("fixture_crash");
  SimOptions quiet;
  quiet.logLevel = LogLevel::None;
  Simulator a(fixture("fixture_crash"), quiet);
  a.runSeconds(0.01);
  EXPECT_TRUE(a.crashed());
  EXPECT_TRUE(a.log().empty());
  SimOptions chatty;
  chatty.logLevel = LogLevel::Trace;
  Simulator b(fixture("fixture_crash"), chatty);
  b.runSeconds(0.01);
  bool uart = false;
  for (const std::string& line : b.log()) uart = uart || line.find("UART") != std::string::npos;
  EXPECT_TRUE(uart) << "simavr traces the UART configuration";
}

TEST(Harness, ManySimulatorsAtOnce) {
  REQUIRE_FIXTURE("harness_fixture");
  std::vector<std::unique_ptr<Simulator>> sims;
  for (int i = 0; i < 3; ++i) sims.push_back(std::make_unique<Simulator>(fixture("harness_fixture")));
  for (auto& s : sims) boot(*s);
  for (auto& s : sims) EXPECT_EQ(s->frames().size(), 1u);
  sims.clear();
  Simulator again(fixture("harness_fixture"));
  boot(again);
}

// simavr indexes its flash and data arrays with the guest's registers, unchecked: the
// Simulator gives it every address those can form, so such a program runs on (here, to
// its second frame and then simavr's crash at the store beyond RAM) instead of taking
// obsctl down with it. Without the flash guard the ELPM alone reads 16 MiB past the block.
TEST(Harness, InstructionsThatIndexPastTheFlashStayInsideTheCore) {
  REQUIRE_FIXTURE("fixture_wild_index");
  Simulator sim(fixture("fixture_wild_index"));
  const RunResult r = sim.runSeconds(0.1);
  EXPECT_EQ(r.reason, StopReason::Crashed);
  EXPECT_EQ(sim.frames().size(), 2u);
  bool invalidOpcode = false, invalidWrite = false;
  for (const std::string& line : sim.log()) {
    invalidOpcode = invalidOpcode || line.find("Invalid Opcode") != std::string::npos;
    invalidWrite = invalidWrite || line.find("Invalid write address") != std::string::npos;
  }
  EXPECT_TRUE(invalidOpcode) << "simavr flags the ELPM";
  EXPECT_TRUE(invalidWrite) << "simavr flags the store beyond RAM";
  // Only the chip's own flash is the program's: the page erased at 0xFF80 is outside it.
  ASSERT_EQ(sim.flashSize(), 32768u);
}

// A fault inside libsimavr while it runs the program ends the process with exit 2 and a
// line naming the firmware and the PC, not a signal death. A core whose flash is gone
// makes simavr fault on its next instruction fetch, as a wild index of its own would.
TEST(HarnessDeathTest, AFaultInTheEmulatorIsAnExitTwoNamingThePc) {
  REQUIRE_FIXTURE("harness_fixture");
  EXPECT_EXIT(
      {
        Simulator sim(fixture("harness_fixture"));
        boot(sim);
        sim.raw()->flash = nullptr;
        sim.runCycles(1000);
      },
      testing::ExitedWithCode(2),
      "^obsctl: firmware ELF .*harness_fixture\\.elf crashed the emulator \\(SIGSEGV in libsimavr\\) at PC 0x[0-9a-f]{4}");
}

// A fault in our own code that simavr calls back (a frame callback here) is a bug of ours:
// it goes on to the handler that was there before, the default one for SIGILL (which
// AddressSanitizer leaves alone, so the sanitizer build sees the same death).
TEST(HarnessDeathTest, AFaultInACallbackIsNotTakenForTheEmulators) {
  REQUIRE_FIXTURE("harness_fixture");
  EXPECT_EXIT(
      {
        Simulator sim(fixture("harness_fixture"));
        sim.onFrame([](const link::Frame&) { std::raise(SIGILL); });
        sim.runSeconds(0.01);
      },
      testing::KilledBySignal(SIGILL), "");
}

}  // namespace
}  // namespace obsctl::sim
