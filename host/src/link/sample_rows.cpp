#include "link/sample_rows.hpp"

#include <stdexcept>
#include <string>
#include <vector>

#include "spec/input_error.hpp"

namespace obsctl::link {

std::uint32_t SampleRows::Extended::update(std::uint16_t low) {
  // The first value is taken as the total itself: the counters start at 0 at power-up.
  total = last ? total + static_cast<std::uint16_t>(low - *last) : low;
  last = low;
  return total;
}

SampleRows::SampleRows(const obsctl_proto_dims_t& dims, double rateHz, SampleFormats formats)
    : dims_(dims), rate_(rateHz), formats_(std::move(formats)) {
  if (formats_.word.size() != 2u * dims.n + dims.m + dims.p)
    throw std::invalid_argument("SampleRows: " + std::to_string(formats_.word.size()) + " formats for n=" +
                                std::to_string(dims.n) + " m=" + std::to_string(dims.m) + " p=" + std::to_string(dims.p));
  trajectory_.n = dims.n;
  trajectory_.m = dims.m;
  trajectory_.p = dims.p;
}

std::uint8_t decodeRawSample(const Frame& frame, const obsctl_proto_dims_t& dims, RawSample& out) {
  out.words.assign(2u * dims.n + dims.m + dims.p, 0);
  obsctl_proto_sample_t s{};
  s.x = out.words.data();
  s.xhat = s.x + dims.n;
  s.u = s.xhat + dims.n;
  s.y = s.u + dims.m;
  const obsctl_proto_frame_t view = frame.view();
  const std::uint8_t rc = obsctl_proto_decode_sample(&view, &dims, &s);
  out.step = s.step;
  out.cycles = s.cycles;
  out.overruns = s.overruns;
  out.drops = s.drops;
  return rc;
}

trajectory::Sample SampleRows::decode(const Frame& frame) {
  RawSample s;
  const std::uint8_t rc = decodeRawSample(frame, dims_, s);
  const std::vector<std::uint32_t>& words = s.words;
  if (rc != OBSCTL_PROTO_OK)
    throw std::runtime_error("frame seq " + std::to_string(frame.seq) + " is not a SAMPLE of n=" +
                             std::to_string(dims_.n) + " m=" + std::to_string(dims_.m) + " p=" +
                             std::to_string(dims_.p) + " (protocol error " + std::to_string(rc) + ")");
  // Each word to float as the build defines it, then to the row's double (exact).
  const auto values = [&](std::size_t from, std::size_t count) {
    std::vector<double> v(count);
    for (std::size_t i = 0; i < count; ++i)
      v[i] = static_cast<double>(obsctl_proto_sample_value(words[from + i], formats_.word[from + i]));
    return v;
  };
  trajectory::Sample row;
  row.seq = seq_.update(frame.seq);
  row.step = s.step;
  row.t = static_cast<double>(s.step) / rate_;
  row.x = values(0, dims_.n);
  row.xhat = values(dims_.n, dims_.n);
  row.u = values(2u * dims_.n, dims_.m);
  row.y = values(2u * dims_.n + dims_.m, dims_.p);
  row.cycles = s.cycles;
  row.overruns = overruns_.update(s.overruns);
  row.dropped = drops_.update(s.drops);
  return row;
}

const trajectory::Sample& SampleRows::add(const Frame& frame) {
  trajectory_.samples.push_back(decode(frame));
  return trajectory_.samples.back();
}

std::optional<obsctl_proto_dims_t> dimsFromPingReply(const Frame& frame) {
  const obsctl_proto_frame_t view = frame.view();
  obsctl_proto_ping_reply_t reply{};
  if (obsctl_proto_decode_ping_reply(&view, &reply) != OBSCTL_PROTO_OK) return std::nullopt;
  return obsctl_proto_dims_t{reply.n, reply.m, reply.p};
}

void requireProtocolVersion(const Frame& pingReply, const std::string& source) {
  const obsctl_proto_frame_t view = pingReply.view();
  obsctl_proto_ping_reply_t reply{};
  if (obsctl_proto_decode_ping_reply(&view, &reply) != OBSCTL_PROTO_OK)
    throw InputError(source, "PING_REPLY", "malformed");
  if (reply.version != OBSCTL_PROTO_VERSION)
    throw InputError(source, "PING_REPLY",
                     "the firmware speaks protocol version " + std::to_string(reply.version) + ", this obsctl " +
                         std::to_string(OBSCTL_PROTO_VERSION) + ": build the firmware and obsctl from the same tree");
}

}  // namespace obsctl::link
