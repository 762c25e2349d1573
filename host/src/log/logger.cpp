#include "log/logger.hpp"

#include <algorithm>
#include <cstdio>

#include "protocol/obsctl_protocol.h"

namespace obsctl::log {

namespace {
constexpr auto kPollSlice = std::chrono::milliseconds(50);

Logger::Clock::duration toDuration(double seconds) {
  return std::chrono::duration_cast<Logger::Clock::duration>(std::chrono::duration<double>(seconds));
}
}  // namespace

Logger::Logger(serial::SerialPort& port, const LoggerOptions& options, std::function<bool()> stop)
    : link_(port), options_(options), stop_(std::move(stop)), start_(Clock::now()), portPath_(port.path()) {}

double Logger::elapsed() const { return std::chrono::duration<double>(Clock::now() - start_).count(); }

const trajectory::Trajectory& Logger::trajectory() const { return rows_ ? rows_->trajectory() : empty_; }

void Logger::onFrame(const link::Frame& f) {
  const bool sample = f.type == OBSCTL_PROTO_MSG_SAMPLE;
  tracker_.onFrame(link_.stats(), sample);
  if (sample) {
    if (!rows_) {
      early_.push_back(f);
      return;
    }
    addRow(f);
  } else if (link::isReply(f.type)) {
    replies_.push_back(f);
  }
}

void Logger::addRow(const link::Frame& f) {
  const trajectory::Sample& row = rows_->add(f);
  tracker_.onSampleCounters(row.overruns, row.dropped);
  if (sink_) sink_->onSample(row);
}

bool Logger::receiveUntil(const std::function<bool()>& done, Clock::time_point deadline) {
  const auto handler = [this](const link::Frame& f) { onFrame(f); };
  while (!done()) {
    if (stopRequested()) return false;
    const auto now = Clock::now();
    if (now >= deadline) return false;
    const auto wait = std::min<Clock::duration>(deadline - now, kPollSlice);
    link_.receive(std::chrono::duration_cast<std::chrono::microseconds>(wait), handler);
  }
  return true;
}

std::string Logger::ping() {
  const link::Command pingCommand = link::parseCommand("ping");
  const auto deadline = Clock::now() + toDuration(options_.replyTimeout);
  std::vector<std::uint16_t> sent;
  std::optional<link::Frame> reply;
  const auto answered = [&] {
    for (const link::Frame& f : replies_)
      if (f.type == OBSCTL_PROTO_MSG_PING_REPLY &&
          std::find(sent.begin(), sent.end(), link::answeredSeq(f)) != sent.end())
        reply = f;
    replies_.clear();
    return reply.has_value();
  };
  // A board's bootloader or a half-received first PING can eat a request: ask again.
  while (!reply && Clock::now() < deadline && !stopRequested()) {
    sent.push_back(link_.send(pingCommand));
    receiveUntil(answered, std::min(deadline, Clock::now() + toDuration(options_.pingRetry)));
  }
  if (!reply) {
    if (stopRequested()) throw NoReply("stopped before the board answered PING");
    char within[32];
    std::snprintf(within, sizeof within, "%g", options_.replyTimeout);
    throw NoReply(std::string("no PING reply within ") + within +
                  " s: not an obsctl firmware, a different baud rate, or the board is still in its bootloader");
  }
  link::requireProtocolVersion(*reply, portPath_);
  link::requireSameBuild(options_.formats, *reply, portPath_);
  const auto dims = link::dimsFromPingReply(*reply);
  if (!dims) throw NoReply("malformed PING reply");
  dims_ = dims;
  link_.setSampleDims(*dims);
  rows_.emplace(*dims, options_.rateHz, options_.formats);
  if (sink_) sink_->onLayout(dims->n, dims->m, dims->p, options_.rateHz);
  for (const link::Frame& f : early_)
    if (link_.recheckLength(f)) addRow(f);
  early_.clear();
  return link::describeReply(*reply);
}

std::optional<std::string> Logger::exchange(const link::Command& command) {
  const std::uint16_t seq = link_.send(command);
  std::optional<link::Frame> reply;
  const auto answered = [&] { return link::takeReplyTo(replies_, seq, reply); };
  receiveUntil(answered, Clock::now() + toDuration(options_.replyTimeout));
  lastRefused_ = false;
  lastNakReason_ = 0;
  if (!reply) return std::nullopt;
  if (reply->type == OBSCTL_PROTO_MSG_NAK) {
    lastRefused_ = true;
    const obsctl_proto_frame_t view = reply->view();
    obsctl_proto_nak_t nak{};
    if (obsctl_proto_decode_nak(&view, &nak) == OBSCTL_PROTO_OK) lastNakReason_ = nak.reason;
  }
  return link::describeReply(*reply);
}

bool Logger::stream(std::optional<double> seconds, const std::function<void(double)>& onTick) {
  const auto begin = Clock::now();
  const auto deadline = seconds ? begin + toDuration(*seconds) : Clock::time_point::max();
  const auto handler = [this](const link::Frame& f) { onFrame(f); };
  while (!stopRequested()) {
    const auto now = Clock::now();
    if (now >= deadline) return false;
    const auto wait = std::min<Clock::duration>(deadline - now, kPollSlice);
    link_.receive(std::chrono::duration_cast<std::chrono::microseconds>(wait), handler);
    replies_.clear();  // unsolicited replies (to nobody's command) are not data
    if (sink_) sink_->onCounters(counters(), elapsed());
    if (onTick) onTick(elapsed());
  }
  return true;
}

}  // namespace obsctl::log
