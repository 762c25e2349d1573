// The host's frame decoder (what obsctl simavr, log and hil read the firmware's bytes
// with) on any byte stream. The first byte picks the decoder's setup: bit 0, SAMPLE
// dimensions known from the start (the robot's 4, 1, 2); bit 1, a resync first. Checked:
// every event comes from a delimiter or a run too long for a frame; every frame it hands
// over decodes with its type's decoder, and re-encoded decodes to itself.
#include <cstddef>
#include <cstdint>
#include <vector>

#include "fuzz_check.hpp"
#include "link/frame_decoder.hpp"

namespace {

constexpr obsctl_proto_dims_t kDims{4, 1, 2};

// The typed decoder's verdict on a frame, into a value of its type.
template <typename Out>
std::uint8_t decodeAs(std::uint8_t (*decode)(const obsctl_proto_frame_t*, Out*), const obsctl_proto_frame_t& view) {
  Out out{};
  return decode(&view, &out);
}

void decodesByType(const obsctl::link::Frame& frame, bool dimsKnown) {
  const obsctl_proto_frame_t view = frame.view();
  std::uint8_t rc = OBSCTL_PROTO_OK;
  switch (frame.type) {
    case OBSCTL_PROTO_MSG_ACK: rc = decodeAs(obsctl_proto_decode_ack, view); break;
    case OBSCTL_PROTO_MSG_NAK: rc = decodeAs(obsctl_proto_decode_nak, view); break;
    case OBSCTL_PROTO_MSG_PING_REPLY: rc = decodeAs(obsctl_proto_decode_ping_reply, view); break;
    case OBSCTL_PROTO_MSG_STATUS_REPLY: rc = decodeAs(obsctl_proto_decode_status_reply, view); break;
    case OBSCTL_PROTO_MSG_SAMPLE:
      if (dimsKnown) {
        std::uint32_t x[4], xhat[4], u[1], y[2];
        obsctl_proto_sample_t s{};
        s.x = x;
        s.xhat = xhat;
        s.u = u;
        s.y = y;
        rc = obsctl_proto_decode_sample(&view, &kDims, &s);
      }
      break;
    default:
      break;
  }
  OBSCTL_FUZZ_CHECK(rc == OBSCTL_PROTO_OK, "a frame the decoder passed decodes by its type");
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  const std::uint8_t setup = data[0];
  const bool dimsKnown = (setup & 1u) != 0;
  obsctl::link::FrameDecoder decoder;
  if (dimsKnown) decoder.setSampleDims(kDims);
  if (setup & 2u) decoder.resync();

  std::vector<obsctl::link::Frame> frames;
  std::uint64_t zeros = 0;
  for (std::size_t i = 1; i < size; ++i) {
    zeros += data[i] == 0 ? 1u : 0u;
    if (auto f = decoder.feed(data[i], i)) frames.push_back(std::move(*f));
  }
  const obsctl::link::FrameStats& st = decoder.stats();
  OBSCTL_FUZZ_CHECK(st.bytes == size - 1, "every byte counted");
  OBSCTL_FUZZ_CHECK(st.frames == frames.size(), "every good frame handed over");
  // An event ends a frame at its delimiter, or counts a run too long for any frame
  // (at most one per OBSCTL_PROTO_MAX_WIRE_BYTES bytes without a delimiter).
  const std::uint64_t nonzero = (size - 1) - zeros;
  OBSCTL_FUZZ_CHECK(st.frames + st.corrupt() <= zeros + nonzero / OBSCTL_PROTO_MAX_WIRE_BYTES,
                    "one event per delimiter or overlong run at most");

  for (const auto& f : frames) {
    decodesByType(f, dimsKnown);
    OBSCTL_FUZZ_CHECK(f.payload.size() <= OBSCTL_PROTO_MAX_PAYLOAD_BYTES, "payload fits a frame");
    obsctl::link::FrameDecoder again;
    if (dimsKnown) again.setSampleDims(kDims);
    std::optional<obsctl::link::Frame> back;
    for (const std::uint8_t b : obsctl::link::encodeFrame(f.type, f.seq, f.payload))
      if (auto g = again.feed(b)) back = std::move(g);
    OBSCTL_FUZZ_CHECK(back && back->type == f.type && back->seq == f.seq && back->payload == f.payload,
                      "a frame re-encoded decodes to itself");
  }
  return 0;
}
