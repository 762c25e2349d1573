// The trajectory CSV reader (obsctl compare's input) on any text: rows of the header's
// dimensions, or InputError with a one-line message. Anything else is a bug.
#include <cstddef>
#include <cstdint>
#include <string>

#include "fuzz_check.hpp"
#include "spec/input_error.hpp"
#include "trajectory/trajectory.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using obsctl::trajectory::parseCsv;
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const obsctl::trajectory::Trajectory t = parseCsv(text, "run.csv");
    for (const auto& s : t.samples) {
      OBSCTL_FUZZ_CHECK(static_cast<int>(s.x.size()) == t.n && static_cast<int>(s.xhat.size()) == t.n, "x, xhat");
      OBSCTL_FUZZ_CHECK(static_cast<int>(s.u.size()) == t.m && static_cast<int>(s.y.size()) == t.p, "u, y");
    }
  } catch (const obsctl::InputError& e) {
    obsctlFuzzCheckOneLine(e.what());
  }
  return 0;
}
