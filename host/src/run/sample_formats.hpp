// How a firmware build encodes the signals of its SAMPLE frames (common/protocol: w32): per
// signal in wire order (x, xhat, u, y), a fixed-point format (fractional bits) or float32,
// and the spec hash of the build, which the firmware's PING reply must match before its
// samples are converted with them.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "protocol/obsctl_protocol.h"
#include "io/firmware_file.hpp"
#include "simavr/frame_decoder.hpp"

namespace obsctl::run {

struct SampleFormats {
  std::string source;      // where they came from, for messages
  std::string specSha256;  // lowercase hex
  std::vector<std::uint8_t> word;  // 2n + m + p: frac bits, or OBSCTL_PROTO_FORMAT_FLOAT32
};

// The one place the host learns a build's formats: the firmware.json the build wrote
// (signals[].format). Throws InputError naming the file and the field when they do not fit
// the wire (one format per streamed signal, 0..31 fractional bits).
SampleFormats sampleFormats(const io::FirmwareFile& firmware);

// Throws InputError(source, "PING_REPLY", ...) unless the reply's spec hash and dimensions
// are the formats' build's: another build's formats would convert its words wrongly.
void requireSameBuild(const SampleFormats& formats, const sim::Frame& pingReply, const std::string& source);

}  // namespace obsctl::run
