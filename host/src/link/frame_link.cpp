#include "link/frame_link.hpp"

namespace obsctl::link {

std::uint16_t FrameLink::send(const Command& command) {
  const std::uint16_t seq = seq_;
  port_.writeAll(encodeFrame(command.type, seq, command.payload));
  ++seq_;
  return seq;
}

std::size_t FrameLink::receive(std::chrono::microseconds timeout, const FrameHandler& onFrame) {
  std::uint8_t buf[1024];
  const std::size_t n = port_.read(buf, sizeof buf, timeout);
  for (std::size_t i = 0; i < n; ++i)
    if (auto frame = decoder_.feed(buf[i])) onFrame(*frame);
  return n;
}

}  // namespace obsctl::link
