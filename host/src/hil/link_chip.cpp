#include "hil/link_chip.hpp"

#include <iomanip>
#include <sstream>

#include "link/commands.hpp"
#include "run/firmware_run.hpp"

namespace obsctl::hil {

namespace {

std::string nakText(const link::Frame& f) {
  obsctl_proto_nak_t n{};
  const obsctl_proto_frame_t v = f.view();
  std::string s = "HIL: the chip answered " + link::describeReply(f);
  if (obsctl_proto_decode_nak(&v, &n) == OBSCTL_PROTO_OK)
    s += " to a frame of type " + std::to_string(n.cmd_type) + ", seq " + std::to_string(n.cmd_seq);
  return s;
}

std::string hex(const std::uint8_t* b, std::size_t n) {
  std::ostringstream s;
  for (std::size_t i = 0; i < n; ++i) s << std::hex << std::setw(2) << std::setfill('0') << static_cast<int>(b[i]);
  return s.str();
}

}  // namespace

LinkChip::LinkChip(Link& link, const obsctl_proto_dims_t& dims, const LinkChipOptions& options)
    : link_(link), dims_(dims), options_(options) {}

link::Frame LinkChip::command(std::uint8_t type) {
  std::vector<std::uint8_t> wire(OBSCTL_PROTO_MAX_WIRE_BYTES);
  std::size_t len = 0;
  const std::uint16_t seq = seq_++;
  obsctl_proto_encode(type, seq, nullptr, 0, wire.data(), wire.size(), &len);
  wire.resize(len);
  link_.send(wire);
  const double until = link_.seconds() + options_.replyTimeout;
  for (double left = options_.replyTimeout; left > 0; left = until - link_.seconds()) {
    const auto f = link_.receive(left);
    if (!f) break;
    if (!link::isReply(f->type) || link::answeredSeq(*f) != seq) continue;
    if (f->type != OBSCTL_PROTO_MSG_NAK) return *f;
    // A NAK for a frame the chip could not decode names no command (type 0): bytes sent
    // before the chip was listening, say. Only a NAK naming this command refuses it.
    obsctl_proto_nak_t n{};
    const obsctl_proto_frame_t v = f->view();
    if (obsctl_proto_decode_nak(&v, &n) == OBSCTL_PROTO_OK && n.cmd_type == type) throw run::RunFailure(nakText(*f));
  }
  throw run::RunFailure("HIL: no reply to command 0x" + hex(&type, 1) + " within " +
                        std::to_string(options_.replyTimeout) + " s");
}

void LinkChip::handshake(const std::string& specSha256Hex) {
  // A delimiter first: whatever the chip's decoder holds (line noise, a board that just
  // reset) ends there, and an empty frame is ignored.
  link_.send({0x00});
  const double bootUntil = link_.seconds() + options_.bootTimeout;
  link::Frame ping;
  for (;;) {
    try {
      ping = command(OBSCTL_PROTO_MSG_PING);
      break;
    } catch (const run::RunFailure&) {
      if (link_.seconds() >= bootUntil) throw;
    }
  }
  obsctl_proto_ping_reply_t r{};
  const obsctl_proto_frame_t v = ping.view();
  if (obsctl_proto_decode_ping_reply(&v, &r) != OBSCTL_PROTO_OK) throw run::RunFailure("HIL: malformed PING reply");
  if (r.version != OBSCTL_PROTO_VERSION)
    throw run::RunFailure("HIL: the chip speaks protocol version " + std::to_string(r.version) + ", obsctl " +
                          std::to_string(OBSCTL_PROTO_VERSION));
  if (r.n != dims_.n || r.m != dims_.m || r.p != dims_.p)
    throw run::RunFailure("HIL: the chip's loop has n, m, p = " + std::to_string(r.n) + ", " + std::to_string(r.m) +
                          ", " + std::to_string(r.p) + ", not the spec's");
  const std::string chipHash = hex(r.spec_hash, OBSCTL_PROTO_SPEC_HASH_BYTES);
  if (chipHash != specSha256Hex)
    throw run::RunFailure("HIL: the chip was built from spec " + chipHash.substr(0, 12) + "..., not this spec (" +
                          specSha256Hex.substr(0, 12) + "...)");
  link_.setDims(dims_);
  command(OBSCTL_PROTO_MSG_STOP);
  command(OBSCTL_PROTO_MSG_RESET);
  command(OBSCTL_PROTO_MSG_START);
}

bool LinkChip::stop() {
  // An overloaded chip may lose the command's bytes: a few tries.
  for (int attempt = 0; attempt < 3; ++attempt) {
    try {
      command(OBSCTL_PROTO_MSG_STOP);
      return true;
    } catch (const run::RunFailure&) {
    }
  }
  return false;
}

void LinkChip::sendY(std::uint32_t step, const std::vector<float>& y) {
  std::vector<float> v = y;
  obsctl_proto_hil_y_t h{step, v.data()};
  std::vector<std::uint8_t> wire(OBSCTL_PROTO_MAX_WIRE_BYTES);
  std::size_t len = 0;
  obsctl_proto_encode_hil_y(seq_++, &dims_, &h, wire.data(), wire.size(), &len);
  wire.resize(len);
  link_.send(wire);
  ySentAt_ = link_.seconds();
}

ChipReply LinkChip::awaitU(std::uint32_t step) {
  const double period = 1.0 / options_.rateHz;
  const double giveUp = ySentAt_ + options_.stallTimeout;
  for (;;) {
    const double left = giveUp - link_.seconds();
    const auto f = left > 0 ? link_.receive(left) : std::nullopt;
    if (!f)
      throw run::RunFailure("HIL: no HIL_U for step " + std::to_string(step) + " within " +
                            std::to_string(options_.stallTimeout) +
                            " s of its y: the chip stalled, or it is not the HIL firmware (make -f Makefile.avr HIL=1)");
    // A HIL_Y the chip could not decode (bytes lost or corrupted): counted; its tick
    // shows as missed in the chip's counter too.
    if (f->type == OBSCTL_PROTO_MSG_NAK) ++rejected_;
    if (f->type != OBSCTL_PROTO_MSG_HIL_U) continue;
    ChipReply r;
    r.u.resize(dims_.m);
    r.xhat.resize(dims_.n);
    std::vector<float> u(dims_.m), xhat(dims_.n);
    obsctl_proto_hil_u_t h{};
    h.u = u.data();
    h.xhat = xhat.data();
    const obsctl_proto_frame_t v = f->view();
    if (obsctl_proto_decode_hil_u(&v, &dims_, &h) != OBSCTL_PROTO_OK) throw run::RunFailure("HIL: malformed HIL_U");
    r.step = h.step;
    r.yStep = h.y_step;
    r.u.assign(u.begin(), u.end());
    r.xhat.assign(xhat.begin(), xhat.end());
    r.fresh = h.missed == lastMissed_;
    lastMissed_ = h.missed;
    r.roundTripUs = r.fresh ? h.y_cycles / options_.cpuHz * 1e6 : 0.0;
    r.cycles = h.cycles;
    r.chipMissed = h.missed;
    // The chip's tick is exact, so u_k is due at the arrival of u_0 plus k periods; one
    // that comes more than a period after that is a deadline the host saw missed (a
    // stalled chip, skipped ticks, a link that held the frame back).
    const double arrived = link_.seconds();
    const double after = arrived - ySentAt_;
    if (h.step == 0) firstUAt_ = arrived;
    if (arrived > firstUAt_ + (h.step + 1.0) * period) ++hostLate_;
    r.hostLate = hostLate_;
    r.uAfterYUs = after * 1e6;
    return r;
  }
}

}  // namespace obsctl::hil
