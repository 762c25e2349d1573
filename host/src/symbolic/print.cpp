// C source and readable text. GiNaC orders the terms of a sum by hash values that depend on
// when its symbols were created, so both printers sort what they print: the same expression
// gives the same text in every run.

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>
#include <tuple>

#include "symbolic/detail.hpp"

namespace obsctl::symbolic::detail {
namespace {

bool isNegative(const GiNaC::ex& term) {
  if (GiNaC::is_a<GiNaC::numeric>(term)) return GiNaC::ex_to<GiNaC::numeric>(term).is_negative();
  if (GiNaC::is_a<GiNaC::mul>(term)) {
    for (std::size_t i = 0; i < term.nops(); ++i) {
      if (GiNaC::is_a<GiNaC::numeric>(term.op(i))) return GiNaC::ex_to<GiNaC::numeric>(term.op(i)).is_negative();
    }
  }
  return false;
}

struct Term {
  bool constant;
  std::string magnitude;
  bool negative;
  bool operator<(const Term& o) const {
    return std::tie(constant, negative, magnitude) < std::tie(o.constant, o.negative, o.magnitude);
  }
};

// Splits a sum into sign and magnitude so that it prints as "a - b", in a fixed order:
// added terms, subtracted terms, the constant.
template <class Printer>
std::vector<Term> sortedTerms(const GiNaC::ex& sum, const Printer& print) {
  std::vector<Term> terms;
  for (std::size_t i = 0; i < sum.nops(); ++i) {
    const GiNaC::ex& t = sum.op(i);
    const bool negative = isNegative(t);
    terms.push_back({GiNaC::is_a<GiNaC::numeric>(t), print(negative ? GiNaC::ex(-t) : t), negative});
  }
  std::sort(terms.begin(), terms.end());
  return terms;
}

std::string joinTerms(const std::vector<Term>& terms) {
  std::string s = (terms[0].negative ? "-" : "") + terms[0].magnitude;
  for (std::size_t i = 1; i < terms.size(); ++i) s += (terms[i].negative ? " - " : " + ") + terms[i].magnitude;
  return s;
}

std::string join(std::vector<std::string> parts, const std::string& separator) {
  std::sort(parts.begin(), parts.end());
  std::string s;
  for (const std::string& p : parts) s += (s.empty() ? "" : separator) + p;
  return s;
}

// Splits a product into its numeric coefficient and the other factors.
template <class Printer>
std::vector<std::string> factors(const GiNaC::ex& product, const Printer& print, GiNaC::numeric& coefficient) {
  std::vector<std::string> parts;
  coefficient = 1;
  for (std::size_t i = 0; i < product.nops(); ++i) {
    if (GiNaC::is_a<GiNaC::numeric>(product.op(i))) {
      coefficient = GiNaC::ex_to<GiNaC::numeric>(product.op(i));
    } else {
      parts.push_back(print(product.op(i)));
    }
  }
  return parts;
}

const GiNaC::numeric kHalf(1, 2);

std::string cNumber(double v) {
  if (!std::isfinite(v)) throw std::logic_error("non-finite constant in toC");
  char buffer[40];
  std::snprintf(buffer, sizeof buffer, "%.9g", v);
  std::string s = buffer;
  // "%.9g" prints 2 as "2", which with a suffix would be an invalid literal "2f".
  if (s.find_first_of(".e") == std::string::npos) s += ".0";
  return s + "f";
}

class CPrinter {
 public:
  CPrinter(const Symbols& symbols, const std::vector<std::string>& names) : symbols_(symbols), names_(names) {}

  std::string operator()(const GiNaC::ex& e) const {
    if (GiNaC::is_a<GiNaC::numeric>(e)) {
      const double v = GiNaC::ex_to<GiNaC::numeric>(e).to_double();
      return v < 0 ? "(" + cNumber(v) + ")" : cNumber(v);
    }
    if (GiNaC::is_a<GiNaC::symbol>(e)) return names_[indexOf(e, symbols_)];
    if (GiNaC::is_a<GiNaC::constant>(e)) return cNumber(kPi);
    if (GiNaC::is_a<GiNaC::add>(e)) return "(" + joinTerms(sortedTerms(e, *this)) + ")";
    if (GiNaC::is_a<GiNaC::mul>(e)) return product(e);
    if (GiNaC::is_a<GiNaC::power>(e)) return power((*this)(e.op(0)), GiNaC::ex_to<GiNaC::numeric>(e.op(1)));
    return macro(functionOf(e)) + "(" + (*this)(e.op(0)) + ")";
  }

 private:
  std::string product(const GiNaC::ex& e) const {
    GiNaC::numeric c;
    const std::vector<std::string> parts = factors(e, *this, c);
    const std::string body = join(parts, " * ");
    if (c == 1) return parts.size() == 1 ? body : "(" + body + ")";
    if (c == -1) return "(-" + body + ")";
    return "(" + cNumber(c.to_double()) + " * " + body + ")";
  }

  static std::string power(const std::string& base, const GiNaC::numeric& r) {
    if (r == kHalf) return "OBSCTL_SQRT(" + base + ")";
    if (r == -kHalf) return "(1.0f / OBSCTL_SQRT(" + base + "))";
    const GiNaC::numeric magnitude = GiNaC::abs(r);
    std::string positive;
    if (r.is_integer() && magnitude <= 4) {
      positive = base;
      for (int i = 1; i < magnitude.to_int(); ++i) positive += " * " + base;
      if (magnitude != 1) positive = "(" + positive + ")";
    } else if (r.is_integer()) {
      positive = "OBSCTL_POW(" + base + ", " + cNumber(magnitude.to_double()) + ")";
    } else {
      return "OBSCTL_POW(" + base + ", " + cNumber(r.to_double()) + ")";
    }
    return r.is_negative() ? "(1.0f / " + positive + ")" : positive;
  }

  static std::string macro(Function f) {
    switch (f) {
      case Function::Sin: return "OBSCTL_SIN";
      case Function::Cos: return "OBSCTL_COS";
      case Function::Tan: return "OBSCTL_TAN";
      case Function::Tanh: return "OBSCTL_TANH";
      case Function::Exp: return "OBSCTL_EXP";
      case Function::Abs: return "OBSCTL_FABS";
    }
    throw std::logic_error("unreachable");
  }

  const Symbols& symbols_;
  const std::vector<std::string>& names_;
};

// Binding strength of the printed text, to decide where parentheses are needed.
enum Level { kSum, kProduct, kPower, kAtom };

struct Text {
  std::string s;
  Level level;
};

std::string wrap(const Text& t, Level needed) { return t.level < needed ? "(" + t.s + ")" : t.s; }

std::string ginacText(const GiNaC::ex& e) {
  std::ostringstream os;
  os << e;
  return os.str();
}

// The shortest decimal that parse() reads back as exactly this number (3.33 rather than
// 333/100); numbers without one, like 1/3, keep GiNaC's fraction form.
Text number(const GiNaC::numeric& n) {
  const Level sign = n.is_negative() ? kSum : kAtom;
  if (n.is_integer()) return {ginacText(n), sign};
  const GiNaC::numeric magnitude = GiNaC::abs(n);
  const double d = magnitude.to_double();
  if (std::isfinite(d)) {
    for (int digits = 1; digits <= 17; ++digits) {
      char buffer[40];
      std::snprintf(buffer, sizeof buffer, "%.*g", digits, d);
      if (decimalValue(buffer) == magnitude) return {(n.is_negative() ? "-" : "") + std::string(buffer), sign};
    }
  }
  return {ginacText(n), n.is_negative() ? kSum : kProduct};
}

class TextPrinter {
 public:
  explicit TextPrinter(const Symbols& symbols) : symbols_(symbols) {}

  std::string operator()(const GiNaC::ex& e) const { return text(e).s; }

  Text text(const GiNaC::ex& e) const {
    if (GiNaC::is_a<GiNaC::numeric>(e)) return number(GiNaC::ex_to<GiNaC::numeric>(e));
    if (GiNaC::is_a<GiNaC::symbol>(e)) return {symbols_[indexOf(e, symbols_)].get_name(), kAtom};
    if (GiNaC::is_a<GiNaC::constant>(e)) return {"pi", kAtom};
    if (GiNaC::is_a<GiNaC::add>(e)) return {joinTerms(sortedTerms(e, *this)), kSum};
    if (GiNaC::is_a<GiNaC::mul>(e)) return product(e);
    if (GiNaC::is_a<GiNaC::power>(e)) {
      // Error messages also print unsupported powers such as 2^x1.
      if (e.op(1).is_equal(kHalf)) return {"sqrt(" + text(e.op(0)).s + ")", kAtom};
      return {wrap(text(e.op(0)), kAtom) + "^" + wrap(text(e.op(1)), kAtom), kPower};
    }
    return {GiNaC::ex_to<GiNaC::function>(e).get_name() + "(" + text(e.op(0)).s + ")", kAtom};
  }

 private:
  Text product(const GiNaC::ex& e) const {
    GiNaC::numeric c;
    const std::vector<std::string> parts = factors(e, [this](const GiNaC::ex& f) { return wrap(text(f), kProduct); }, c);
    const std::string body = join(parts, "*");
    if (c == 1) return {body, kProduct};
    if (c == -1) return {"-" + body, kSum};
    return {number(c).s + "*" + body, c.is_negative() ? kSum : kProduct};
  }

  const Symbols& symbols_;
};

}  // namespace

std::string print(const GiNaC::ex& e, const Symbols& symbols, const std::vector<std::string>* cNames) {
  if (cNames == nullptr) return TextPrinter(symbols)(e);
  if (cNames->size() != symbols.size()) throw std::invalid_argument("toC needs one name per variable");
  return CPrinter(symbols, *cNames)(e);
}

}  // namespace obsctl::symbolic::detail
