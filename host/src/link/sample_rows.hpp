// SAMPLE frames -> trajectory rows. The layout comes from the PING reply's n, m, p (the
// firmware's own word for it), the unpacking from common/protocol, each raw word's value
// from the build's formats (link/sample_formats.hpp). The frame's 16-bit seq,
// overruns and drops are extended to 32 bits by the modular difference between
// consecutive samples, as the protocol intends.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "protocol/obsctl_protocol.h"
#include "link/sample_formats.hpp"
#include "link/frame_decoder.hpp"
#include "trajectory/trajectory.hpp"

namespace obsctl::link {

// One SAMPLE frame's raw contents: the words in wire order (x, xhat, u, y), unconverted,
// and its tail.
struct RawSample {
  std::vector<std::uint32_t> words;
  std::uint32_t step = 0, cycles = 0;
  std::uint16_t overruns = 0, drops = 0;
};
// OBSCTL_PROTO_OK and out filled, or the protocol's error when the frame is not a SAMPLE
// of these dimensions.
std::uint8_t decodeRawSample(const Frame& frame, const obsctl_proto_dims_t& dims, RawSample& out);

class SampleRows {
 public:
  // rateHz turns the step index into t = step / rate; formats must describe 2n + m + p
  // signals (std::invalid_argument otherwise).
  SampleRows(const obsctl_proto_dims_t& dims, double rateHz, SampleFormats formats);

  // The row of the next SAMPLE frame, its counters extended as add() does, without keeping
  // it: the decoded-sample type every consumer (CSV, log, a live view) shares. Same errors
  // as add().
  trajectory::Sample decode(const Frame& frame);

  // Appends the row of one SAMPLE frame; throws std::runtime_error when the frame is not a
  // SAMPLE of these dimensions (a firmware or protocol bug, the CRC having passed).
  const trajectory::Sample& add(const Frame& frame);

  const trajectory::Trajectory& trajectory() const { return trajectory_; }

 private:
  // A 16-bit counter's running 32-bit total.
  struct Extended {
    std::optional<std::uint16_t> last;
    std::uint32_t total = 0;
    std::uint32_t update(std::uint16_t low);
  };

  obsctl_proto_dims_t dims_;
  double rate_;
  SampleFormats formats_;
  trajectory::Trajectory trajectory_;
  Extended seq_, overruns_, drops_;
};

// The dimensions a PING_REPLY announces; nullopt for any other frame.
std::optional<obsctl_proto_dims_t> dimsFromPingReply(const Frame& frame);

// Throws InputError(source, "PING_REPLY", ...) when the reply is malformed or announces a
// protocol version other than this obsctl's: its frames would be read with the wrong layout.
void requireProtocolVersion(const Frame& pingReply, const std::string& source);

}  // namespace obsctl::link
