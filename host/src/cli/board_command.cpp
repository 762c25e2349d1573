// obsctl board --pty: a virtual Arduino on a pseudo-terminal, its real bootloader first, so
// that avrdude flashes it and obsctl log / hil talk to it as to /dev/ttyUSB0
// (docs/serial.md, "The virtual board").
#include <filesystem>
#include <iostream>
#include <memory>

#include "board/board_profile.hpp"
#include "board/flash_image.hpp"
#include "cli/commands.hpp"
#include "cli/exit_codes.hpp"
#include "run/pty_bridge.hpp"
#include "serial/stop_signals.hpp"
#include "simavr/simulator.hpp"
#include "spec/input_error.hpp"

namespace obsctl::cli {

namespace {

// A USART receiver samples each bit in its middle, so it tolerates the rate error that
// moves the stop bit's sample by half a bit over a frame: for 8 data bits at normal speed
// the ATmega328P datasheet gives 95.36 % to 104.58 % of the rate ("Asynchronous Operational
// Range"). Past it a real UART garbles the bytes; the virtual board drops them.
constexpr double kBaudTolerance = 0.045;

}  // namespace

int runBoard(const BoardOptions& o, const CommonOptions& /*common*/) {
  if (!o.pty) throw InputError("command line", "--pty", "is required: the board's UART0 is a pseudo-terminal");
  // The flash is written there when the board stops: a folder that is not there would lose
  // the whole session's flashing at the very end.
  const std::filesystem::path flashDir = std::filesystem::path(o.flashFile).parent_path();
  if (!o.flashFile.empty() && !flashDir.empty() && !std::filesystem::is_directory(flashDir))
    throw InputError("command line", "--flash-file", "folder " + flashDir.string() + " does not exist (the flash is written there at exit)");
  const board::BoardProfile& profile = board::boardProfile(o.board);
  const std::string bootloader = o.bootloader.empty() ? profile.bootloader : o.bootloader;
  sim::FlashImage image = board::boardFlash(profile, bootloader, o.flashFile);

  run::PtyBridgeOptions b;
  if (o.secondsGiven) b.seconds = o.seconds;
  b.sliceSeconds = o.ptySlice;
  b.resetOnOpen = true;
  b.baudTolerance = kBaudTolerance;
  b.onEvent = [](const std::string& what) { std::cout << what << std::endl; };
  std::unique_ptr<sim::Simulator> chip;
  try {
    chip = std::make_unique<sim::Simulator>(image);
  } catch (const sim::SimError& e) {
    std::cerr << "obsctl board: " << e.what() << "\n";
    return exit_code::internal;
  }
  run::PtyBridge bridge(std::move(chip), b);
  serial::StopSignals stopSignals;
  std::cout << "pty: " << bridge.path() << std::endl;
  const run::PtyBridgeSummary s = bridge.run([] { return serial::StopSignals::requested(); });
  if (!o.flashFile.empty()) board::saveFlash(o.flashFile, bridge.chip());
  std::cout << run::formatSummary(s, "board") << std::endl;
  if (s.crashed) {
    std::cerr << "obsctl board: the chip stopped: " << s.stopReason << "\n";
    return exit_code::internal;
  }
  return exit_code::ok;
}

}  // namespace obsctl::cli
