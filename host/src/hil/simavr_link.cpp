#include "hil/simavr_link.hpp"

#include "run/firmware_run.hpp"
#include "spec/input_error.hpp"

namespace obsctl::hil {

SimavrLink::SimavrLink(const std::string& elf) {
  sim::SimOptions o;
  o.keepFrames = false;
  o.keepTxBytes = false;
  try {
    sim_ = std::make_unique<sim::Simulator>(elf, o);
  } catch (const sim::SimError& e) {
    throw InputError(elf, "", e.what());
  }
  sim_->onFrame([this](const link::Frame& f) { frames_.push_back(f); });
}

void SimavrLink::send(const std::vector<std::uint8_t>& bytes) { sim_->send(bytes); }

std::optional<link::Frame> SimavrLink::receive(double timeout) {
  if (frames_.empty() && sim_->running())
    sim_->runUntil([this] { return !frames_.empty(); }, sim_->cyclesFor(timeout));
  if (!sim_->running()) throw run::RunFailure("HIL: the firmware crashed in simavr");
  if (frames_.empty()) return std::nullopt;
  link::Frame f = std::move(frames_.front());
  frames_.pop_front();
  return f;
}

}  // namespace obsctl::hil
