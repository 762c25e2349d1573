#include "link/frame_decoder.hpp"

#include <stdexcept>
#include <string>

namespace obsctl::link {

obsctl_proto_frame_t Frame::view() const {
  obsctl_proto_frame_t f{};
  f.type = type;
  f.seq = seq;
  f.payload = payload.data();
  f.payload_len = payload.size();
  return f;
}

std::vector<std::uint8_t> encodeFrame(std::uint8_t type, std::uint16_t seq, const std::vector<std::uint8_t>& payload) {
  std::vector<std::uint8_t> wire(OBSCTL_PROTO_MAX_WIRE_BYTES);
  std::size_t len = 0;
  if (obsctl_proto_encode(type, seq, payload.empty() ? nullptr : payload.data(), payload.size(), wire.data(),
                          wire.size(), &len) != OBSCTL_PROTO_OK)
    throw std::length_error("a payload of " + std::to_string(payload.size()) + " bytes does not fit in a frame");
  wire.resize(len);
  return wire;
}

FrameDecoder::FrameDecoder() { obsctl_cobs_decoder_init(&dec_, buf_, sizeof buf_); }

bool FrameDecoder::recheckLength(const Frame& frame) {
  if (!sampleDims_) return true;
  const obsctl_proto_frame_t view = frame.view();
  if (obsctl_proto_check_length(&view, &*sampleDims_) == OBSCTL_PROTO_OK) return true;
  --stats_.frames;
  ++stats_.badLength;
  return false;
}

void FrameDecoder::resync() { obsctl_cobs_decoder_resync(&dec_); }

std::optional<Frame> FrameDecoder::feed(std::uint8_t byte, std::uint64_t cycle) {
  ++stats_.bytes;
  if (byte != 0) {
    // No frame's encoding is this long: count it now rather than at a delimiter that may
    // never come.
    if (++sinceDelimiter_ % OBSCTL_PROTO_MAX_WIRE_BYTES == 0) {
      ++stats_.overlong;
      runCounted_ = true;
    }
  }
  const bool counted = runCounted_;
  if (byte == 0) {
    sinceDelimiter_ = 0;
    runCounted_ = false;
  }
  const std::uint8_t event = obsctl_cobs_decoder_feed(&dec_, byte);
  // Whatever the decoder makes of the end of a run already counted, it is that run.
  if (counted) return std::nullopt;
  switch (event) {
    case OBSCTL_COBS_DEC_NONE:
      return std::nullopt;
    case OBSCTL_COBS_DEC_OVERLONG:
      ++stats_.overlong;
      return std::nullopt;
    case OBSCTL_COBS_DEC_MALFORMED:
      ++stats_.malformed;
      return std::nullopt;
    default:
      break;
  }
  obsctl_proto_frame_t parsed{};
  const std::uint8_t rc = obsctl_proto_parse(dec_.buf, dec_.len, &parsed);
  if (rc == OBSCTL_PROTO_ERR_SHORT) {
    ++stats_.shortFrames;
    return std::nullopt;
  }
  if (rc != OBSCTL_PROTO_OK) {
    ++stats_.crcErrors;
    return std::nullopt;
  }
  const bool sampleUnchecked = parsed.type == OBSCTL_PROTO_MSG_SAMPLE && !sampleDims_;
  if (!sampleUnchecked && obsctl_proto_check_length(&parsed, sampleDims_ ? &*sampleDims_ : nullptr) != OBSCTL_PROTO_OK) {
    ++stats_.badLength;
    return std::nullopt;
  }
  ++stats_.frames;
  std::optional<std::uint16_t>& last = lastSeq_[obsctl_proto_seq_stream(parsed.type)];
  if (last) {
    const auto gap = static_cast<std::uint16_t>(parsed.seq - *last - 1u);
    stats_.seqGaps += gap;
  }
  last = parsed.seq;

  Frame f;
  f.cycle = cycle;
  f.type = parsed.type;
  f.seq = parsed.seq;
  f.payload.assign(parsed.payload, parsed.payload + parsed.payload_len);
  return f;
}

}  // namespace obsctl::link
