#include "run/sample_formats.hpp"

#include <cstdio>
#include <sstream>

#include "spec/input_error.hpp"

namespace obsctl::run {

namespace {

// "{30, 30, 29}" -> its integers.
std::vector<long> integerList(const GainsHeader& h, const std::string& name) {
  const auto it = h.defines.find(name);
  if (it == h.defines.end()) throw InputError(h.path, name, "missing: a fixed-point build's header has it");
  std::string text = it->second;
  for (char& c : text)
    if (c == '{' || c == '}' || c == ',') c = ' ';
  std::istringstream in(text);
  std::vector<long> out;
  std::string token;
  while (in >> token) {
    try {
      std::size_t used = 0;
      const long v = std::stol(token, &used);
      if (used != token.size()) throw std::invalid_argument(token);
      out.push_back(v);
    } catch (const std::exception&) {
      throw InputError(h.path, name, "not an integer: '" + token + "'");
    }
  }
  return out;
}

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

SampleFormats sampleFormats(const GainsHeader& h) {
  SampleFormats f;
  f.source = h.path;
  const auto hash = h.defines.find("OBSCTL_SPEC_SHA256");
  if (hash == h.defines.end() || hash->second.size() != 2 + 2 * OBSCTL_PROTO_SPEC_HASH_BYTES)
    throw InputError(h.path, "OBSCTL_SPEC_SHA256", "missing or not a quoted SHA-256");
  f.specSha256 = hash->second.substr(1, 2 * OBSCTL_PROTO_SPEC_HASH_BYTES);
  const auto n = h.integer("OBSCTL_N"), m = h.integer("OBSCTL_M"), p = h.integer("OBSCTL_P");
  if (!n || !m || !p) throw InputError(h.path, "OBSCTL_N", "the dimensions OBSCTL_N, _M, _P are required");
  const auto arithmetic = h.defines.find("OBSCTL_ARITHMETIC");
  const bool fixed = arithmetic != h.defines.end() && arithmetic->second == "OBSCTL_ARITHMETIC_FIXED";
  if (!fixed) {
    f.word.assign(static_cast<std::size_t>(2 * *n + *m + *p), OBSCTL_PROTO_FORMAT_FLOAT32);
    return f;
  }
  const std::vector<long> x = integerList(h, "OBSCTL_FX_X_FRAC");
  const std::vector<long> u = integerList(h, "OBSCTL_FX_U_FRAC");
  const std::vector<long> y = integerList(h, "OBSCTL_FX_Y_FRAC");
  const std::pair<const char*, std::pair<std::size_t, long>> sizes[] = {
      {"OBSCTL_FX_X_FRAC", {x.size(), *n}}, {"OBSCTL_FX_U_FRAC", {u.size(), *m}}, {"OBSCTL_FX_Y_FRAC", {y.size(), *p}}};
  for (const auto& [name, s] : sizes)
    if (static_cast<long>(s.first) != s.second)
      throw InputError(h.path, name, std::to_string(s.first) + " formats for " + std::to_string(s.second) + " signals");
  std::vector<long> all;
  for (int pass = 0; pass < 2; ++pass) all.insert(all.end(), x.begin(), x.end());  // x, then xhat: one format per state
  all.insert(all.end(), u.begin(), u.end());
  all.insert(all.end(), y.begin(), y.end());
  for (long frac : all) {
    if (frac < 0 || frac > static_cast<long>(OBSCTL_PROTO_MAX_FRAC))
      throw InputError(h.path, "OBSCTL_FX_*_FRAC", "fractional bits " + std::to_string(frac) + " outside 0..31");
    f.word.push_back(static_cast<std::uint8_t>(frac));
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
