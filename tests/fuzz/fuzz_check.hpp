// What a fuzz target does when an input breaks a promise: says which, then aborts, which
// libFuzzer reports as a crash (and keeps the input) and the replay test as a failure.
#pragma once

#include <cstdio>
#include <cstdlib>

#define OBSCTL_FUZZ_CHECK(cond, what)                                                   \
  do {                                                                                \
    if (!(cond)) {                                                                    \
      std::fprintf(stderr, "%s:%d: fuzz check failed: %s (%s)\n", __FILE__, __LINE__, \
                   what, #cond);                                                      \
      std::abort();                                                                   \
    }                                                                                 \
  } while (0)

#include <string>

// A bad-input message is one line (README: one line naming file, field and reason).
inline void obsctlFuzzCheckOneLine(const std::string& message) {
  if (message.find('\n') != std::string::npos) std::fprintf(stderr, "message: [%s]\n", message.c_str());
  OBSCTL_FUZZ_CHECK(message.find('\n') == std::string::npos, "one line per message");
}
