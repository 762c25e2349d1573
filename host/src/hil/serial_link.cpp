#include "hil/serial_link.hpp"

namespace obsctl::hil {

SerialLink::SerialLink(const std::string& path, std::uint32_t baud) : port_(path, baud), link_(port_) {}

void SerialLink::send(const std::vector<std::uint8_t>& bytes) { port_.writeAll(bytes); }

double SerialLink::seconds() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
}

std::optional<link::Frame> SerialLink::receive(double timeout) {
  const double until = seconds() + timeout;
  while (frames_.empty()) {
    const double left = until - seconds();
    if (left <= 0) break;
    link_.receive(std::chrono::microseconds(static_cast<long long>(left * 1e6) + 1),
                  [this](const link::Frame& f) { frames_.push_back(f); });
  }
  if (frames_.empty()) return std::nullopt;
  link::Frame f = std::move(frames_.front());
  frames_.pop_front();
  return f;
}

}  // namespace obsctl::hil
