// A Link to a firmware ELF running in simavr in this process, unpaced: the host answers
// in zero simulated time, so a run measures the chip and the UART alone, and every
// figure (cycles, round trip, missed ticks) is deterministic.
#pragma once

#include <deque>
#include <memory>
#include <string>

#include "hil/link.hpp"
#include "simavr/simulator.hpp"

namespace obsctl::hil {

class SimavrLink : public Link {
 public:
  // Throws InputError for an ELF simavr cannot load.
  explicit SimavrLink(const std::string& elf);
  void send(const std::vector<std::uint8_t>& bytes) override;
  std::optional<link::Frame> receive(double timeout) override;
  double seconds() override { return sim_->seconds(); }
  void setDims(const obsctl_proto_dims_t& dims) override { sim_->decoder().setSampleDims(dims); }
  std::uint64_t corruptFrames() const override { return sim_->frameStats().corrupt(); }
  double cpuHz() const { return sim_->frequency(); }

 private:
  std::unique_ptr<sim::Simulator> sim_;
  std::deque<link::Frame> frames_;
};

}  // namespace obsctl::hil
