// firmware/hil over a Link: the handshake (PING checks protocol version, dimensions and
// spec hash; then STOP, RESET, START), HIL_Y out, HIL_U in, and the host's count of
// missed deadlines: a u_k that comes more than one period after it was due, due being
// the arrival of u_0 plus k periods of the chip's (exact) tick.
#pragma once

#include <cstdint>
#include <string>

#include "hil/chip.hpp"
#include "hil/hil_loop.hpp"
#include "hil/link.hpp"
#include "protocol/obsctl_protocol.h"

namespace obsctl::hil {

struct LinkChipOptions {
  double rateHz = 1000.0;
  double cpuHz = 16e6;        // the chip's clock, to turn its cycle counts into time
  double replyTimeout = 0.5;  // seconds for a command's reply
  // Seconds the first PING is repeated for (every replyTimeout): a board that resets when
  // its port is opened sits in its bootloader first.
  double bootTimeout = 5.0;
  double stallTimeout = 1.0;  // seconds without any HIL_U: the run fails
};

class LinkChip : public Chip, public HostClock {
 public:
  LinkChip(Link& link, const obsctl_proto_dims_t& dims, const LinkChipOptions& options);
  // Throws RunFailure when the chip does not answer or does not match the spec.
  void handshake(const std::string& specSha256Hex);
  void sendY(std::uint32_t step, const std::vector<float>& y) override;
  ChipReply awaitU(std::uint32_t step) override;
  // STOP at the end, so the chip does not count missed ticks forever; false when the
  // chip never acknowledged it.
  bool stop();
  double seconds() override { return link_.seconds(); }
  // Frames the chip NAKed during the run (HIL_Y it could not decode).
  std::uint32_t rejected() const { return rejected_; }

 private:
  link::Frame command(std::uint8_t type);
  Link& link_;
  obsctl_proto_dims_t dims_;
  LinkChipOptions options_;
  std::uint16_t seq_ = 1;  // 0 is what a NAK of an undecodable frame names
  double ySentAt_ = 0.0;
  double firstUAt_ = 0.0;
  std::uint32_t lastMissed_ = 0;
  std::uint32_t hostLate_ = 0;
  std::uint32_t rejected_ = 0;
};

}  // namespace obsctl::hil
