// A byte link to the chip with the frames it sends, and the clock the host measures by:
// simavr in-process (simulated time) or a serial port (wall time).
#pragma once

#include <cstdint>
#include <optional>
#include <vector>

#include "link/frame_decoder.hpp"

namespace obsctl::hil {

class Link {
 public:
  virtual ~Link() = default;
  virtual void send(const std::vector<std::uint8_t>& bytes) = 0;
  // The next CRC-checked frame, or nothing once `timeout` seconds of seconds() pass.
  virtual std::optional<link::Frame> receive(double timeout) = 0;
  virtual double seconds() = 0;
  // The chip's n, m, p once its PING reply confirmed them: frames whose length depends on
  // them (HIL_U) are length-checked, and only then accepted.
  virtual void setDims(const obsctl_proto_dims_t& dims) = 0;
  // Frames that failed COBS, CRC or the length check so far (never handed out as data).
  virtual std::uint64_t corruptFrames() const = 0;
};

}  // namespace obsctl::hil
