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

// The C printer builds CExprs, so the text it writes and the value the host's double build
// computes from that text are one construction (symbolic/c_expr.hpp).
CExpr literal(double v) { return CExpr::floatLiteral(cNumber(v)); }

struct CTerm {
  bool constant;
  CExpr magnitude;
  bool negative;
};

CExpr product(std::vector<CExpr> parts) {
  std::sort(parts.begin(), parts.end(), [](const CExpr& a, const CExpr& b) { return a.text() < b.text(); });
  CExpr body = parts.front();
  for (std::size_t i = 1; i < parts.size(); ++i) body = body * parts[i];
  return body;
}

class CPrinter {
 public:
  CPrinter(const Symbols& symbols, const std::vector<CExpr>& variables) : symbols_(symbols), variables_(variables) {}

  CExpr operator()(const GiNaC::ex& e) const {
    if (GiNaC::is_a<GiNaC::numeric>(e)) {
      const double v = GiNaC::ex_to<GiNaC::numeric>(e).to_double();
      return v < 0 ? literal(v).parenthesised() : literal(v);
    }
    if (GiNaC::is_a<GiNaC::symbol>(e)) return variables_[indexOf(e, symbols_)];
    if (GiNaC::is_a<GiNaC::constant>(e)) return literal(kPi);
    if (GiNaC::is_a<GiNaC::add>(e)) return sum(e).parenthesised();
    if (GiNaC::is_a<GiNaC::mul>(e)) return mul(e);
    if (GiNaC::is_a<GiNaC::power>(e)) return power((*this)(e.op(0)), GiNaC::ex_to<GiNaC::numeric>(e.op(1)));
    return CExpr::call(function(functionOf(e)), (*this)(e.op(0)));
  }

 private:
  // Added terms, subtracted terms, the constant, each group in the order of its text:
  // "a - b" rather than "a + -b".
  CExpr sum(const GiNaC::ex& e) const {
    std::vector<CTerm> terms;
    for (std::size_t i = 0; i < e.nops(); ++i) {
      const GiNaC::ex& t = e.op(i);
      const bool negative = isNegative(t);
      terms.push_back({GiNaC::is_a<GiNaC::numeric>(t), (*this)(negative ? GiNaC::ex(-t) : t), negative});
    }
    std::sort(terms.begin(), terms.end(), [](const CTerm& a, const CTerm& b) {
      return std::tie(a.constant, a.negative, a.magnitude.text()) < std::tie(b.constant, b.negative, b.magnitude.text());
    });
    CExpr s = terms[0].negative ? terms[0].magnitude.negated() : terms[0].magnitude;
    for (std::size_t i = 1; i < terms.size(); ++i) s = terms[i].negative ? s - terms[i].magnitude : s + terms[i].magnitude;
    return s;
  }

  CExpr mul(const GiNaC::ex& e) const {
    GiNaC::numeric c = 1;
    std::vector<CExpr> parts;
    for (std::size_t i = 0; i < e.nops(); ++i) {
      if (GiNaC::is_a<GiNaC::numeric>(e.op(i)))
        c = GiNaC::ex_to<GiNaC::numeric>(e.op(i));
      else
        parts.push_back((*this)(e.op(i)));
    }
    if (c == 1) return parts.size() == 1 ? parts.front() : product(parts).parenthesised();
    std::sort(parts.begin(), parts.end(), [](const CExpr& a, const CExpr& b) { return a.text() < b.text(); });
    if (c == -1) parts.front() = parts.front().negated();
    else parts.insert(parts.begin(), literal(c.to_double()));
    CExpr body = parts.front();  // the coefficient first, then the sorted factors
    for (std::size_t i = 1; i < parts.size(); ++i) body = body * parts[i];
    return body.parenthesised();
  }

  static CExpr power(const CExpr& base, const GiNaC::numeric& r) {
    const CExpr one = CExpr::floatLiteral("1.0f");
    if (r == kHalf) return CExpr::call(CExpr::Function::Sqrt, base);
    if (r == -kHalf) return (one / CExpr::call(CExpr::Function::Sqrt, base)).parenthesised();
    const GiNaC::numeric magnitude = GiNaC::abs(r);
    if (!r.is_integer()) return CExpr::pow(base, literal(r.to_double()));
    CExpr positive = base;
    if (magnitude <= 4) {
      for (int i = 1; i < magnitude.to_int(); ++i) positive = positive * base;
      if (magnitude != 1) positive = positive.parenthesised();
    } else {
      positive = CExpr::pow(base, literal(magnitude.to_double()));
    }
    return r.is_negative() ? (one / positive).parenthesised() : positive;
  }

  static CExpr::Function function(Function f) {
    switch (f) {
      case Function::Sin: return CExpr::Function::Sin;
      case Function::Cos: return CExpr::Function::Cos;
      case Function::Tan: return CExpr::Function::Tan;
      case Function::Tanh: return CExpr::Function::Tanh;
      case Function::Exp: return CExpr::Function::Exp;
      case Function::Abs: return CExpr::Function::Fabs;
    }
    throw std::logic_error("unreachable");
  }

  const Symbols& symbols_;
  const std::vector<CExpr>& variables_;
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
  std::vector<CExpr> variables;
  for (std::size_t k = 0; k < cNames->size(); ++k) variables.push_back(CExpr::variable((*cNames)[k], static_cast<int>(k)));
  return CPrinter(symbols, variables)(e).text();
}

CExpr printC(const GiNaC::ex& e, const Symbols& symbols, const std::vector<CExpr>& variables) {
  if (variables.size() != symbols.size()) throw std::invalid_argument("toCExpr needs one variable per symbol");
  return CPrinter(symbols, variables)(e);
}

}  // namespace obsctl::symbolic::detail
