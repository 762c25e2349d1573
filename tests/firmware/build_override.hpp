// A test built against one firmware build runs on another when the environment names it
// (CTest's *_at_5khz and *_on_protocol_fixture entries set OBSCTL_FIRMWARE_ELF and friends).
#pragma once

#include <cstdlib>
#include <string>

namespace obsctl::test {

// The environment's value of `name` when set and not empty, else the compiled-in path.
inline std::string pathFromEnvironment(const char* name, const char* builtIn) {
  const char* env = std::getenv(name);
  return env != nullptr && *env != 0 ? env : builtIn;
}

}  // namespace obsctl::test
