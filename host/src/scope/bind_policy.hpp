// Where the scope may listen. The page can stop, reset and reconfigure the firmware, so by
// default only this machine may reach it: a loopback address. Any other address needs both
// the explicit flag and a token, which every request must then carry.
#pragma once

#include <string>

namespace obsctl::scope {

struct BindRequest {
  std::string host = "127.0.0.1";
  int port = 0;             // 0: any free port
  bool allowRemote = false; // --scope-allow-remote
  std::string token;        // --scope-token
};

// 127.0.0.0/8, ::1 and "localhost".
bool isLoopback(const std::string& host);

// Throws InputError naming the option when the request breaks the rule above or the port
// is out of range. Tokens are at least kMinTokenLength characters.
void checkBind(const BindRequest& request);
constexpr std::size_t kMinTokenLength = 16;

// "127.0.0.1:8080" or "[::1]:0" or "8080" (loopback) into host and port; throws InputError.
BindRequest parseListenAddress(const std::string& text);

// Compares in time independent of where the strings differ.
bool tokenMatches(const std::string& given, const std::string& expected);

}  // namespace obsctl::scope
