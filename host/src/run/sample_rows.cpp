#include "run/sample_rows.hpp"

#include <stdexcept>
#include <string>
#include <vector>

#include "spec/input_error.hpp"

namespace obsctl::run {

std::uint32_t SampleRows::Extended::update(std::uint16_t low) {
  // The first value is taken as the total itself: the counters start at 0 at power-up.
  total = last ? total + static_cast<std::uint16_t>(low - *last) : low;
  last = low;
  return total;
}

SampleRows::SampleRows(const obsctl_proto_dims_t& dims, double rateHz) : dims_(dims), rate_(rateHz) {
  trajectory_.n = dims.n;
  trajectory_.m = dims.m;
  trajectory_.p = dims.p;
}

const trajectory::Sample& SampleRows::add(const sim::Frame& frame) {
  std::vector<float> x(dims_.n), xhat(dims_.n), u(dims_.m), y(dims_.p);
  obsctl_proto_sample_t s{};
  s.x = x.data();
  s.xhat = xhat.data();
  s.u = u.data();
  s.y = y.data();
  const obsctl_proto_frame_t view = frame.view();
  const std::uint8_t rc = obsctl_proto_decode_sample(&view, &dims_, &s);
  if (rc != OBSCTL_PROTO_OK)
    throw std::runtime_error("frame seq " + std::to_string(frame.seq) + " is not a SAMPLE of n=" +
                             std::to_string(dims_.n) + " m=" + std::to_string(dims_.m) + " p=" +
                             std::to_string(dims_.p) + " (protocol error " + std::to_string(rc) + ")");
  trajectory::Sample row;
  row.seq = seq_.update(frame.seq);
  row.step = s.step;
  row.t = static_cast<double>(s.step) / rate_;
  row.x.assign(x.begin(), x.end());
  row.xhat.assign(xhat.begin(), xhat.end());
  row.u.assign(u.begin(), u.end());
  row.y.assign(y.begin(), y.end());
  row.cycles = s.cycles;
  row.overruns = overruns_.update(s.overruns);
  row.dropped = drops_.update(s.drops);
  trajectory_.samples.push_back(std::move(row));
  return trajectory_.samples.back();
}

std::optional<obsctl_proto_dims_t> dimsFromPingReply(const sim::Frame& frame) {
  const obsctl_proto_frame_t view = frame.view();
  obsctl_proto_ping_reply_t reply{};
  if (obsctl_proto_decode_ping_reply(&view, &reply) != OBSCTL_PROTO_OK) return std::nullopt;
  return obsctl_proto_dims_t{reply.n, reply.m, reply.p};
}

void requireProtocolVersion(const sim::Frame& pingReply, const std::string& source) {
  const obsctl_proto_frame_t view = pingReply.view();
  obsctl_proto_ping_reply_t reply{};
  if (obsctl_proto_decode_ping_reply(&view, &reply) != OBSCTL_PROTO_OK)
    throw InputError(source, "PING_REPLY", "malformed");
  if (reply.version != OBSCTL_PROTO_VERSION)
    throw InputError(source, "PING_REPLY",
                     "the firmware speaks protocol version " + std::to_string(reply.version) + ", this obsctl " +
                         std::to_string(OBSCTL_PROTO_VERSION) + ": build the firmware and obsctl from the same tree");
}

}  // namespace obsctl::run
