// The spec loader on any text: a Spec whose dimensions agree, or InputError with a
// one-line message. Anything else (another exception, a signal, a sanitizer report) is a
// bug: obsctl would report bad input as an internal error, or crash.
#include <cstddef>
#include <cstdint>
#include <string>

#include "fuzz_check.hpp"
#include "spec/input_error.hpp"
#include "spec/spec.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const obsctl::Spec spec = obsctl::parseSpec(text, "fuzz.toml");
    const int n = spec.n();
    OBSCTL_FUZZ_CHECK(n >= 1 && spec.A.cols() == n, "A is square");
    OBSCTL_FUZZ_CHECK(spec.B.rows() == n && spec.m() >= 1, "B has n rows");
    OBSCTL_FUZZ_CHECK(static_cast<int>(spec.f.size()) == n, "one f per state");
    OBSCTL_FUZZ_CHECK(spec.p() >= 1 && spec.gText.size() == spec.g.size(), "g and its text");
  } catch (const obsctl::InputError& e) {
    obsctlFuzzCheckOneLine(e.what());
  }
  return 0;
}
