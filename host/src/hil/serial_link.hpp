// A Link over a serial port (a board, or the pty of `obsctl simavr --pty`), through the
// logger's FrameLink; its clock is the host's steady clock.
#pragma once

#include <chrono>
#include <deque>
#include <string>

#include "hil/link.hpp"
#include "link/frame_link.hpp"
#include "serial/serial_port.hpp"

namespace obsctl::hil {

class SerialLink : public Link {
 public:
  // Throws serial::SerialError when the port cannot be opened at this rate.
  SerialLink(const std::string& path, std::uint32_t baud);
  void send(const std::vector<std::uint8_t>& bytes) override;
  std::optional<link::Frame> receive(double timeout) override;
  double seconds() override;
  void setDims(const obsctl_proto_dims_t& dims) override { link_.setSampleDims(dims); }
  std::uint64_t corruptFrames() const override { return link_.stats().corrupt(); }

 private:
  serial::SerialPort port_;
  link::FrameLink link_;
  std::deque<link::Frame> frames_;
  std::chrono::steady_clock::time_point start_ = std::chrono::steady_clock::now();
};

}  // namespace obsctl::hil
