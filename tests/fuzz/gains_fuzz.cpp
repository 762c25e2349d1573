// gains.json on any text, for the robot's dimensions (n = 4, m = 1, p = 2): gains of those
// sizes, finite, with symmetric Pc and P0 when present, or InputError with a one-line
// message. Anything else is a bug.
#include <cstddef>
#include <cstdint>
#include <string>

#include "fuzz_check.hpp"
#include "io/gains_file.hpp"
#include "spec/input_error.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const obsctl::io::Gains g = obsctl::io::parseGains(text, "gains.json", 4, 1, 2);
    OBSCTL_FUZZ_CHECK(g.K.rows() == 1 && g.K.cols() == 4 && g.L.rows() == 4 && g.L.cols() == 2, "sizes");
    OBSCTL_FUZZ_CHECK(g.K.allFinite() && g.L.allFinite(), "finite gains");
    OBSCTL_FUZZ_CHECK(g.Pc.has_value() == g.P0.has_value(), "Pc and P0 together");
    if (g.Pc) OBSCTL_FUZZ_CHECK(*g.Pc == g.Pc->transpose() && *g.P0 == g.P0->transpose(), "symmetric");
  } catch (const obsctl::InputError& e) {
    obsctlFuzzCheckOneLine(e.what());
  }
  return 0;
}
