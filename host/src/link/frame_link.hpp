// Protocol frames over a serial port: commands out with the host's own sequence numbers,
// received bytes through the same FrameDecoder the simulator harness uses.
#pragma once

#include <chrono>
#include <cstdint>
#include <functional>

#include "link/commands.hpp"
#include "serial/serial_port.hpp"
#include "link/frame_decoder.hpp"

namespace obsctl::link {

class FrameLink {
 public:
  using FrameHandler = std::function<void(const Frame&)>;

  explicit FrameLink(serial::SerialPort& port) : port_(port) {}

  // Encodes and writes one command frame; returns its seq (what the reply will name).
  std::uint16_t send(const Command& command);

  // Reads what arrives within `timeout` (returning as soon as something does) and hands
  // each good frame to onFrame. Returns the number of bytes read: 0 on timeout or signal.
  // SerialError (Disconnected, Io) passes through.
  std::size_t receive(std::chrono::microseconds timeout, const FrameHandler& onFrame);

  // See FrameDecoder: SAMPLE lengths are checked once the PING reply gave n, m, p.
  void setSampleDims(const obsctl_proto_dims_t& dims) { decoder_.setSampleDims(dims); }
  bool recheckLength(const Frame& frame) { return decoder_.recheckLength(frame); }

  const FrameStats& stats() const { return decoder_.stats(); }
  serial::SerialPort& port() { return port_; }

 private:
  serial::SerialPort& port_;
  FrameDecoder decoder_;
  std::uint16_t seq_ = 0;
};

}  // namespace obsctl::link
