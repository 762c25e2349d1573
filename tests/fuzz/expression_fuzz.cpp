// Plant expressions on any text, through everything the pipeline does with one: parse,
// every partial derivative, the interval bound on a box, evaluation and C code. Only
// ExpressionError is an answer (the spec loader turns it into a bad-input line); any other
// exception or a crash is a bug.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "fuzz_check.hpp"
#include "symbolic/expression.hpp"

namespace {

const obsctl::symbolic::SymbolTable& table() {
  static const obsctl::symbolic::SymbolTable t{{"x1", "x2", "x3", "x4", "u1"}, {{"gamma", 3.33}, {"k", -0.5}}};
  return t;
}

void exercise(const obsctl::symbolic::Expression& e, const std::vector<obsctl::symbolic::Interval>& box) {
  using obsctl::symbolic::ExpressionError;
  try {
    const obsctl::symbolic::Interval r = e.bound(box);
    OBSCTL_FUZZ_CHECK(!(r.lo > r.hi), "an enclosure is an interval");
    // The enclosure is sound: the value at a point of the box lies inside it.
    const double v = e.evaluate(std::vector<double>(box.size(), 0.25));
    if (std::isfinite(v)) {
      const double slack = 1e-9 * (1.0 + std::fabs(v));
      OBSCTL_FUZZ_CHECK(r.lo <= v + slack && v - slack <= r.hi, "value inside the enclosure");
    }
  } catch (const ExpressionError&) {
  }
  (void)e.toC({{"x[0]", "x[1]", "x[2]", "x[3]", "u[0]"}});
  (void)e.toString();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace obsctl::symbolic;
  const std::string text(reinterpret_cast<const char*>(data), size);
  const std::vector<Interval> box(table().variables.size(), Interval{-1.0, 1.0});
  try {
    const Expression e = Expression::parse(text, table());
    exercise(e, box);
    for (std::size_t k = 0; k < table().variables.size(); ++k) {
      try {
        const Expression d = e.derivative(k);
        OBSCTL_FUZZ_CHECK(e.dependsOn(k) || d.isConstant(), "the derivative in a variable not used is constant");
        exercise(d, box);
      } catch (const ExpressionError&) {
      }
    }
  } catch (const ExpressionError&) {
  }
  return 0;
}
