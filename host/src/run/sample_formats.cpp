#include "run/sample_formats.hpp"

#include <cstdio>

#include "spec/input_error.hpp"

namespace obsctl::run {

namespace {

std::string hex(const std::uint8_t* bytes, std::size_t n) {
  std::string s;
  char two[3];
  for (std::size_t i = 0; i < n; ++i) {
    std::snprintf(two, sizeof two, "%02x", bytes[i]);
    s += two;
  }
  return s;
}

}  // namespace

SampleFormats sampleFormats(const io::FirmwareFile& fw) {
  SampleFormats f;
  f.source = fw.path;
  const std::string& hash = fw.specSha256;
  const bool isHex = hash.size() == 2 * OBSCTL_PROTO_SPEC_HASH_BYTES &&
                     hash.find_first_not_of("0123456789abcdef") == std::string::npos;
  if (!isHex) throw InputError(fw.path, "spec.sha256", "not a lowercase hex SHA-256");
  f.specSha256 = hash;
  const long signals = 2L * fw.n + fw.m + fw.p;
  if (static_cast<long>(fw.signals.size()) != signals)
    throw InputError(fw.path, "signals",
                     std::to_string(fw.signals.size()) + " formats for " + std::to_string(signals) + " streamed signals");
  for (std::size_t i = 0; i < fw.signals.size(); ++i) {
    const io::NumberFormat& format = fw.signals[i].format;
    if (!format.fixed) {
      f.word.push_back(OBSCTL_PROTO_FORMAT_FLOAT32);
      continue;
    }
    if (format.frac < 0 || format.frac > static_cast<int>(OBSCTL_PROTO_MAX_FRAC))
      throw InputError(fw.path, "signals[" + std::to_string(i + 1) + "].format.frac",
                       "fractional bits " + std::to_string(format.frac) + " outside 0.." +
                           std::to_string(static_cast<int>(OBSCTL_PROTO_MAX_FRAC)) + ": not a SAMPLE word format");
    f.word.push_back(static_cast<std::uint8_t>(format.frac));
  }
  return f;
}

void requireSameBuild(const SampleFormats& formats, const sim::Frame& pingReply, const std::string& source) {
  const obsctl_proto_frame_t view = pingReply.view();
  obsctl_proto_ping_reply_t reply{};
  if (obsctl_proto_decode_ping_reply(&view, &reply) != OBSCTL_PROTO_OK) throw InputError(source, "PING_REPLY", "malformed");
  const std::string firmware = hex(reply.spec_hash, OBSCTL_PROTO_SPEC_HASH_BYTES);
  if (firmware != formats.specSha256)
    throw InputError(source, "PING_REPLY",
                     "the firmware's spec hash " + firmware.substr(0, 16) + "... is not that of " + formats.source + " (" +
                         formats.specSha256.substr(0, 16) + "...): its samples would be converted with another build's formats");
  const std::size_t signals = 2u * reply.n + reply.m + reply.p;
  if (signals != formats.word.size())
    throw InputError(source, "PING_REPLY",
                     "the firmware sends " + std::to_string(signals) + " signals a sample, " + formats.source + " describes " +
                         std::to_string(formats.word.size()));
}

}  // namespace obsctl::run
