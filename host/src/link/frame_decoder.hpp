// Byte stream -> protocol frames, for any byte source (the simulated UART here, a serial
// port later). Wraps the incremental COBS decoder of common/protocol, checks each frame's
// CRC, and keeps the counts a test or a run report needs to say whether the link was clean.
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <vector>

#include "protocol/obsctl_protocol.h"

namespace obsctl::link {

// One CRC-checked frame. `cycle` is the simulated cycle of its delimiter (0 for byte
// sources without a clock); header fields are unpacked, the payload is copied out.
struct Frame {
  std::uint64_t cycle = 0;
  std::uint8_t type = 0;
  std::uint16_t seq = 0;
  std::vector<std::uint8_t> payload;

  // The protocol's view, pointing into `payload`: valid while this Frame lives unchanged.
  obsctl_proto_frame_t view() const;
};

struct FrameStats {
  std::uint64_t bytes = 0;      // every byte fed, delimiters included
  std::uint64_t frames = 0;     // passed COBS and CRC
  std::uint64_t crcErrors = 0;  // decoded, but CRC wrong
  std::uint64_t shortFrames = 0;  // decoded to fewer bytes than header + CRC
  std::uint64_t malformed = 0;  // COBS: delimiter inside a block (a truncated frame)
  // COBS: larger than any protocol frame. A run of bytes without a delimiter counts here
  // once per OBSCTL_PROTO_MAX_WIRE_BYTES of it as it arrives, so a stream that never
  // delimits a frame is corrupt too, not merely quiet.
  std::uint64_t overlong = 0;
  // CRC right, but the payload length is not the one its type requires (or the type is
  // unknown). The CRC alone cannot catch a zero byte gained or lost at the end of a frame
  // (CRC-16/MCRF4XX has no final XOR: a frame followed by its CRC leaves the register at
  // 0, and a 0x00 keeps it there), which a flipped delimiter or a stray 0x01 code byte
  // before it produces; the length check does.
  std::uint64_t badLength = 0;
  // Frames missing from the sender's sequences (its stream's and its replies',
  // obsctl_proto_seq_stream), from gaps in seq between consecutive good frames of each
  // (mod 2^16). A lost frame that was also corrupted counts once in each column.
  std::uint64_t seqGaps = 0;

  std::uint64_t corrupt() const { return crcErrors + shortFrames + malformed + overlong + badLength; }
};

// One frame on the wire (COBS, delimiter included), as the host sends its commands.
// Throws std::length_error when the payload does not fit in a frame.
std::vector<std::uint8_t> encodeFrame(std::uint8_t type, std::uint16_t seq, const std::vector<std::uint8_t>& payload);

class FrameDecoder {
 public:
  FrameDecoder();
  // The COBS decoder keeps a pointer to buf_: copying would alias it.
  FrameDecoder(const FrameDecoder&) = delete;
  FrameDecoder& operator=(const FrameDecoder&) = delete;

  // A frame when this byte completes a good one.
  std::optional<Frame> feed(std::uint8_t byte, std::uint64_t cycle = 0);

  // From now on a SAMPLE must have the payload length of these dimensions (a PING reply's).
  // Until then only the other types' lengths are checked: SAMPLE's depends on n, m, p.
  void setSampleDims(const obsctl_proto_dims_t& dims) { sampleDims_ = dims; }
  // For a SAMPLE decoded before setSampleDims: true when its length fits them; otherwise it
  // is moved from the good frames to badLength and false is returned.
  bool recheckLength(const Frame& frame);

  // Skip to the next delimiter, e.g. after attaching to a stream already running.
  void resync();
  // Forget seq continuity (after a firmware reset, say) without touching counters.
  void resetSequence() {
    for (auto& last : lastSeq_) last.reset();
  }

  const FrameStats& stats() const { return stats_; }

 private:
  // Largest decoded frame is OBSCTL_PROTO_MAX_FRAME_BYTES; one more byte lets the COBS
  // decoder tell "exactly max" from "over max".
  std::uint8_t buf_[OBSCTL_PROTO_MAX_FRAME_BYTES + 1] = {};
  obsctl_cobs_decoder_t dec_{};
  FrameStats stats_;
  std::optional<std::uint16_t> lastSeq_[2];  // by obsctl_proto_seq_stream()
  std::optional<obsctl_proto_dims_t> sampleDims_;
  std::size_t sinceDelimiter_ = 0;  // bytes since the last 0x00
  bool runCounted_ = false;         // this undelimited run is already in overlong
};

}  // namespace obsctl::link
