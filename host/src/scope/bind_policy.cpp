#include "scope/bind_policy.hpp"

#include <arpa/inet.h>

#include <cstdlib>

#include "spec/input_error.hpp"

namespace obsctl::scope {

bool isLoopback(const std::string& host) {
  if (host == "localhost" || host == "::1") return true;
  in_addr a{};
  if (inet_pton(AF_INET, host.c_str(), &a) != 1) return false;
  return (ntohl(a.s_addr) >> 24) == 127;
}

void checkBind(const BindRequest& r) {
  if (r.port < 0 || r.port > 65535) throw InputError("command line", "--scope", "port must be 0..65535");
  if (!r.token.empty() && r.token.size() < kMinTokenLength)
    throw InputError("command line", "--scope-token", "must be at least " + std::to_string(kMinTokenLength) + " characters");
  if (isLoopback(r.host)) return;
  if (!r.allowRemote || r.token.empty())
    throw InputError("command line", "--scope",
                     r.host + " is not a loopback address: the page controls the firmware, so it listens on "
                              "127.0.0.1 unless --scope-allow-remote and --scope-token are both given");
}

BindRequest parseListenAddress(const std::string& text) {
  BindRequest r;
  std::string port = text;
  if (!text.empty() && text.front() == '[') {
    const auto close = text.find(']');
    if (close == std::string::npos || close + 1 >= text.size() || text[close + 1] != ':')
      throw InputError("command line", "--scope", "expected [ADDRESS]:PORT, got '" + text + "'");
    r.host = text.substr(1, close - 1);
    port = text.substr(close + 2);
  } else if (const auto colon = text.rfind(':'); colon != std::string::npos) {
    r.host = text.substr(0, colon);
    port = text.substr(colon + 1);
  }
  char* end = nullptr;
  const long p = std::strtol(port.c_str(), &end, 10);
  if (port.empty() || *end != '\0' || p < 0 || p > 65535)
    throw InputError("command line", "--scope", "expected PORT or ADDRESS:PORT with a port 0..65535, got '" + text + "'");
  r.port = static_cast<int>(p);
  return r;
}

bool tokenMatches(const std::string& given, const std::string& expected) {
  unsigned diff = given.size() == expected.size() ? 0u : 1u;
  for (std::size_t i = 0; i < expected.size(); ++i)
    diff |= static_cast<unsigned>(static_cast<unsigned char>(expected[i]) ^
                                  static_cast<unsigned char>(i < given.size() ? given[i] : 0));
  return diff == 0;
}

}  // namespace obsctl::scope
