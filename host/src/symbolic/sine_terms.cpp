#include <cmath>

#include "symbolic/detail.hpp"

namespace obsctl::symbolic {
namespace {

bool isNumber(const GiNaC::ex& e) { return GiNaC::is_a<GiNaC::numeric>(e) && GiNaC::ex_to<GiNaC::numeric>(e).is_real(); }
double toDouble(const GiNaC::ex& e) { return GiNaC::ex_to<GiNaC::numeric>(e).to_double(); }

// number * factor, or factor alone: the factor and the number.
void splitCoefficient(const GiNaC::ex& term, GiNaC::ex& factor, double& coefficient) {
  coefficient = 1.0;
  factor = term;
  if (GiNaC::is_a<GiNaC::mul>(term) && term.nops() == 2) {
    if (isNumber(term.op(0))) {
      coefficient = toDouble(term.op(0));
      factor = term.op(1);
    } else if (isNumber(term.op(1))) {
      coefficient = toDouble(term.op(1));
      factor = term.op(0);
    }
  }
}

std::optional<SineTerm> termOf(const GiNaC::ex& term, const detail::Symbols& symbols) {
  SineTerm t;
  GiNaC::ex factor;
  splitCoefficient(term, factor, t.coefficient);
  if (GiNaC::is_a<GiNaC::symbol>(factor)) {
    t.variable = detail::indexOf(factor, symbols);
    return t;
  }
  if (!GiNaC::is_a<GiNaC::function>(factor) || factor.nops() != 1) return std::nullopt;
  const std::string& name = GiNaC::ex_to<GiNaC::function>(factor).get_name();
  if (name != "sin" && name != "cos") return std::nullopt;
  t.kind = name == "sin" ? SineTerm::Kind::Sin : SineTerm::Kind::Cos;
  GiNaC::ex inner;
  splitCoefficient(factor.op(0), inner, t.frequency);
  if (!GiNaC::is_a<GiNaC::symbol>(inner)) return std::nullopt;
  t.variable = detail::indexOf(inner, symbols);
  return t;
}

}  // namespace

std::optional<std::vector<SineTerm>> Expression::sineTerms() const {
  const GiNaC::ex e = impl_->ex.expand();
  std::vector<SineTerm> terms;
  if (e.is_zero()) return terms;
  const bool sum = GiNaC::is_a<GiNaC::add>(e);
  const std::size_t count = sum ? e.nops() : 1;
  for (std::size_t i = 0; i < count; ++i) {
    const std::optional<SineTerm> t = termOf(sum ? e.op(i) : e, impl_->symbols);
    if (!t || !std::isfinite(t->coefficient) || !std::isfinite(t->frequency)) return std::nullopt;
    terms.push_back(*t);
  }
  return terms;
}

}  // namespace obsctl::symbolic
