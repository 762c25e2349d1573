// Text to GiNaC. A token pass runs before GiNaC's parser because GiNaC alone would read
// "3.33" as a binary float (we want the exact decimal, so that derivatives, folding and
// bounds are exact), would read 2*-x1 + 3 as 2*(-x1 + 3), gives messages that do not name
// the offending text, crashes on "sin()", and accepts its own literals (I, Pi, ...)
// whatever the symbol table says.
//
// Accepted: decimal numbers, the table's variables and parameters, the constant pi (unless
// the table defines that name), sin cos tan tanh exp sqrt abs of one argument, + - * / ^
// with numeric exponents, and parentheses.

#include <cctype>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <set>
#include <sstream>

#include "spec/limits.hpp"
#include "symbolic/detail.hpp"

namespace obsctl::symbolic::detail {
namespace {

const std::set<std::string> kFunctions = {"sin", "cos", "tan", "tanh", "exp", "sqrt", "abs"};
// GiNaC's lexer always turns these into constants, so no table entry could be reached.
const std::set<std::string> kReserved = {"I", "Pi", "Euler", "Catalan"};
// Decimal exponents past 9999 are far outside the double range, and computing 10^n exactly
// for them would take long.
constexpr std::size_t kMaxExponentDigits = 4;
constexpr long kMaxExponent = 1000000;

[[noreturn]] void fail(const std::string& reason) { throw ExpressionError(reason); }

bool isDigit(char c) { return std::isdigit(static_cast<unsigned char>(c)) != 0; }
bool isNameStart(char c) { return std::isalpha(static_cast<unsigned char>(c)) != 0 || c == '_'; }
bool isNameChar(char c) { return std::isalnum(static_cast<unsigned char>(c)) != 0 || c == '_'; }

std::string describe(char c) {
  if (std::isprint(static_cast<unsigned char>(c)) != 0) return std::string("'") + c + "'";
  std::ostringstream os;
  os << "byte 0x" << std::hex << static_cast<int>(static_cast<unsigned char>(c));
  return os.str();
}

struct Token {
  enum Kind { Name, Call, Number, Open, Close, Comma, Operator } kind;
  std::string text;
};

// Returns the end of the number starting at i: digits, optional fraction, optional exponent.
std::size_t scanNumber(const std::string& s, std::size_t i) {
  while (i < s.size() && isDigit(s[i])) ++i;
  if (i < s.size() && s[i] == '.') {
    ++i;
    while (i < s.size() && isDigit(s[i])) ++i;
  }
  if (i < s.size() && (s[i] == 'e' || s[i] == 'E')) {
    std::size_t j = i + 1;
    if (j < s.size() && (s[j] == '+' || s[j] == '-')) ++j;
    if (j < s.size() && isDigit(s[j])) {
      while (j < s.size() && isDigit(s[j])) ++j;
      i = j;
    }
  }
  return i;
}

std::vector<Token> tokenize(const std::string& text) {
  std::vector<Token> tokens;
  std::size_t i = 0;
  while (i < text.size()) {
    const char c = text[i];
    if (std::isspace(static_cast<unsigned char>(c)) != 0) {
      ++i;
    } else if (isNameStart(c)) {
      std::size_t j = i;
      while (j < text.size() && isNameChar(text[j])) ++j;
      tokens.push_back({Token::Name, text.substr(i, j - i)});
      i = j;
    } else if (isDigit(c) || (c == '.' && i + 1 < text.size() && isDigit(text[i + 1]))) {
      const std::size_t j = scanNumber(text, i);
      if (j < text.size() && (isNameChar(text[j]) || text[j] == '.')) {
        std::size_t k = j;
        while (k < text.size() && (isNameChar(text[k]) || text[k] == '.')) ++k;
        fail("malformed number '" + text.substr(i, k - i) + "'");
      }
      tokens.push_back({Token::Number, text.substr(i, j - i)});
      i = j;
    } else {
      switch (c) {
        case '(': tokens.push_back({Token::Open, "("}); break;
        case ')': tokens.push_back({Token::Close, ")"}); break;
        case ',': tokens.push_back({Token::Comma, ","}); break;
        case '+': case '-': case '*': case '/': case '^':
          tokens.push_back({Token::Operator, std::string(1, c)});
          break;
        default: fail("unexpected character " + describe(c));
      }
      ++i;
    }
  }
  for (std::size_t k = 0; k + 1 < tokens.size(); ++k) {
    if (tokens[k].kind == Token::Name && tokens[k + 1].kind == Token::Open) tokens[k].kind = Token::Call;
  }
  return tokens;
}

bool isSignToken(const Token& t) { return t.kind == Token::Operator && (t.text == "+" || t.text == "-"); }

bool endsOperand(Token::Kind k) { return k == Token::Name || k == Token::Number || k == Token::Close; }
bool startsOperand(Token::Kind k) {
  return k == Token::Name || k == Token::Call || k == Token::Number || k == Token::Open;
}

void checkTokens(const std::vector<Token>& tokens, const GiNaC::symtab& syms,
                 const SymbolTable& table) {
  if (tokens.empty()) fail("empty expression");
  struct Frame {
    std::string function;  // empty for a plain parenthesis
    std::size_t arguments;
  };
  std::vector<Frame> open;
  // GiNaC's parser, the sign rewrite and every pass over the tree recurse once per level of
  // parentheses and per sign, so the nesting is bounded before any of them runs.
  std::size_t signs = 0;
  for (std::size_t k = 0; k < tokens.size(); ++k) {
    const Token& t = tokens[k];
    signs = isSignToken(t) ? signs + 1 : 0;
    if (open.size() + signs > static_cast<std::size_t>(limits::kMaxExpressionDepth))
      fail("nested deeper than " + std::to_string(limits::kMaxExpressionDepth) +
           " levels (parentheses, function calls and signs)");
    if (k > 0 && endsOperand(tokens[k - 1].kind) && startsOperand(t.kind)) {
      fail("missing operator between '" + tokens[k - 1].text + "' and '" + t.text + "'");
    }
    switch (t.kind) {
      case Token::Name:
        if (syms.count(t.text) == 0) {
          const auto p = table.parameters.find(t.text);
          if (p != table.parameters.end()) fail("parameter '" + t.text + "' is not finite");
          fail("unknown symbol '" + t.text + "'");
        }
        break;
      case Token::Call:
        if (kFunctions.count(t.text) == 0) fail("unknown function '" + t.text + "'");
        break;
      case Token::Open:
        open.push_back({k > 0 && tokens[k - 1].kind == Token::Call ? tokens[k - 1].text : "", 0});
        break;
      case Token::Comma:
        if (open.empty() || open.back().function.empty()) fail("unexpected ','");
        ++open.back().arguments;
        break;
      case Token::Close:
        if (open.empty()) fail("unbalanced ')'");
        if (!open.back().function.empty()) {
          const bool empty = tokens[k - 1].kind == Token::Open;
          if (empty || open.back().arguments != 0) fail("'" + open.back().function + "' takes one argument");
        }
        open.pop_back();
        break;
      case Token::Number:
      case Token::Operator:
        break;
    }
  }
  if (!open.empty()) fail("missing ')'");
}

std::string toText(const GiNaC::ex& e) {
  std::ostringstream os;
  os << e;
  return os.str();
}

bool isSign(const Token& t) { return t.kind == Token::Operator && (t.text == "+" || t.text == "-"); }

// The end of the operand of a unary sign that starts at k: signs, a primary, and any powers
// (which bind tighter than the sign). Parentheses are balanced (checkTokens).
std::size_t unaryOperandEnd(const std::vector<Token>& tokens, std::size_t k) {
  while (k < tokens.size() && isSign(tokens[k])) ++k;
  if (k >= tokens.size()) return k;
  if (tokens[k].kind == Token::Call) ++k;
  if (tokens[k].kind == Token::Open) {
    for (int depth = 0; k < tokens.size(); ++k) {
      depth += tokens[k].kind == Token::Open ? 1 : tokens[k].kind == Token::Close ? -1 : 0;
      if (depth == 0) break;
    }
  }
  ++k;
  if (k < tokens.size() && tokens[k].text == "^") return unaryOperandEnd(tokens, k + 1);
  return k;
}

// GiNaC gives a sign after an operator the lowest precedence: it reads 2*-x1 + 3 as
// 2*(-x1 + 3) and x1 - -x2 + 1 as x1 - (-x2 + 1). Parentheses around the sign and its
// operand restore the usual reading. Numbers become exact fractions.
std::string rewrite(const std::vector<Token>& tokens) {
  std::vector<int> opens(tokens.size() + 1, 0);
  std::vector<int> closes(tokens.size() + 1, 0);
  for (std::size_t k = 1; k < tokens.size(); ++k) {
    if (isSign(tokens[k]) && tokens[k - 1].kind == Token::Operator) {
      ++opens[k];
      ++closes[std::min(unaryOperandEnd(tokens, k + 1), tokens.size())];
    }
  }
  std::string out;
  for (std::size_t k = 0; k <= tokens.size(); ++k) {
    out += std::string(static_cast<std::size_t>(closes[k]), ')') + std::string(static_cast<std::size_t>(opens[k]), '(');
    if (k == tokens.size()) break;
    out += tokens[k].kind == Token::Number ? "(" + toText(decimalValue(tokens[k].text)) + ")" : tokens[k].text;
    out += ' ';
  }
  return out;
}

// GiNaC's message is "GiNaC: parse error at line 0, column 0: <reason>\n[<source location>]".
std::string syntaxReason(const std::string& what) {
  std::string reason = what.substr(0, what.find('\n'));
  const std::size_t colon = reason.find(": ", reason.find("column"));
  if (colon != std::string::npos) reason = reason.substr(colon + 2);
  if (reason.find("got: EOF") != std::string::npos) return "syntax error: unexpected end of expression";
  return "syntax error: " + reason;
}

const GiNaC::prototype_table& functionTable() {
  // Entries copied from GiNaC's own table: it encodes functions in a way our readers
  // could not portably imitate.
  static const GiNaC::prototype_table table = [] {
    GiNaC::prototype_table t;
    for (const auto& entry : GiNaC::get_default_reader()) {
      if (kFunctions.count(entry.first.first) != 0 && entry.first.second == 1) t.insert(entry);
    }
    return t;
  }();
  return table;
}

// A parameter is a double read from a spec file that said "3.33", not 3.3300000000000000711;
// the shortest decimal that reads back as the double recovers what was written and makes
// a parameter mean the same as the literal.
GiNaC::numeric shortestDecimal(double value) {
  for (int digits = 1;; ++digits) {
    char buffer[40];
    std::snprintf(buffer, sizeof buffer, "%.*g", digits, std::fabs(value));
    if (digits == 17 || std::strtod(buffer, nullptr) == std::fabs(value)) {
      const GiNaC::numeric magnitude = decimalValue(buffer);
      return value < 0 ? -magnitude : magnitude;
    }
  }
}

GiNaC::symtab symbolTable(const SymbolTable& table, Symbols& symbols) {
  GiNaC::symtab syms;
  symbols.clear();
  auto claim = [&](const std::string& name) {
    if (kReserved.count(name) != 0) fail("symbol name '" + name + "' is reserved");
    if (syms.count(name) != 0) fail("symbol '" + name + "' is defined twice");
  };
  for (const std::string& name : table.variables) {
    claim(name);
    symbols.emplace_back(name);
    syms[name] = symbols.back();
  }
  for (const auto& [name, value] : table.parameters) {
    claim(name);
    // A non-finite parameter is an error only where it is used (checkTokens).
    if (std::isfinite(value)) syms[name] = shortestDecimal(value);
  }
  syms.emplace("pi", GiNaC::Pi);
  return syms;
}

}  // namespace

GiNaC::numeric exactValue(double value) {
  int exponent = 0;
  const double mantissa = std::frexp(value, &exponent);
  const long digits = static_cast<long>(std::ldexp(mantissa, 53));
  return GiNaC::numeric(digits) * GiNaC::numeric(2).power(exponent - 53);
}

GiNaC::numeric decimalValue(const std::string& literal) {
  std::string digits;
  long fractionDigits = 0;
  bool afterPoint = false;
  std::size_t i = 0;
  for (; i < literal.size() && literal[i] != 'e' && literal[i] != 'E'; ++i) {
    if (literal[i] == '.') {
      afterPoint = true;
      continue;
    }
    digits += literal[i];
    if (afterPoint) ++fractionDigits;
  }
  long exponent = 0;
  if (i < literal.size()) {
    std::string e = literal.substr(i + 1);
    const bool negative = !e.empty() && e[0] == '-';
    if (!e.empty() && (e[0] == '-' || e[0] == '+')) e.erase(0, 1);
    e.erase(0, e.find_first_not_of('0'));
    if (e.size() > kMaxExponentDigits) fail("number '" + literal + "' is out of range");
    exponent = e.empty() ? 0 : std::stol(e);
    if (negative) exponent = -exponent;
  }
  digits.erase(0, digits.find_first_not_of('0'));
  if (digits.empty()) return 0;
  const GiNaC::numeric value =
      GiNaC::numeric(digits.c_str()) * GiNaC::numeric(10).power(exponent - fractionDigits);
  if (!std::isfinite(value.to_double())) fail("number '" + literal + "' is out of range");
  return value;
}

GiNaC::ex parseText(const std::string& text, const SymbolTable& table, Symbols& symbols) {
  if (text.size() > limits::kMaxExpressionLength)
    fail("longer than " + std::to_string(limits::kMaxExpressionLength) + " characters");
  const GiNaC::symtab syms = symbolTable(table, symbols);
  const std::vector<Token> tokens = tokenize(text);
  checkTokens(tokens, syms, table);

  const std::string rewritten = rewrite(tokens);

  GiNaC::ex e;
  try {
    GiNaC::parser reader(syms, true, functionTable());
    e = reader(rewritten);
  } catch (const GiNaC::parse_error& error) {
    fail(syntaxReason(error.what()));
  } catch (const GiNaC::pole_error& error) {
    const std::string what = error.what();
    fail(what.find("division by zero") != std::string::npos ? "division by zero"
                                                             : "not finite: " + what);
  } catch (const std::exception& error) {
    const std::string what = error.what();
    if (what.find("power should have exactly 2 operands") != std::string::npos) {
      fail("'a^b^c' is ambiguous: add parentheses");
    }
    fail("invalid expression: " + what.substr(0, what.find('\n')));
  }
  checkSupported(e, symbols);
  return e;
}

void checkSupported(const GiNaC::ex& e, const Symbols& symbols) {
  auto shown = [&] { return "'" + print(e, symbols, nullptr) + "'"; };
  if (GiNaC::is_a<GiNaC::numeric>(e)) {
    const auto& n = GiNaC::ex_to<GiNaC::numeric>(e);
    if (!n.is_rational()) fail("expression is not real");
    if (!std::isfinite(n.to_double())) fail("number " + shown() + " is out of range");
    return;
  }
  if (GiNaC::is_a<GiNaC::symbol>(e)) return;  // the parser only knows the table's symbols
  if (GiNaC::is_a<GiNaC::constant>(e)) {
    if (!e.is_equal(GiNaC::Pi)) fail("unsupported constant '" + toText(e) + "'");
    return;
  }
  if (GiNaC::is_a<GiNaC::power>(e)) {
    if (!GiNaC::is_a<GiNaC::numeric>(e.op(1))) {
      fail("exponent must be a number in " + shown() + " (use exp for variable exponents)");
    }
    // Larger powers only overflow or underflow a double, and past 2^53 pow() could not
    // tell odd exponents from even ones.
    if (GiNaC::abs(GiNaC::ex_to<GiNaC::numeric>(e.op(1))).compare(kMaxExponent) > 0) {
      fail("exponent in " + shown() + " is too large");
    }
  } else if (GiNaC::is_a<GiNaC::function>(e)) {
    functionOf(e);
  } else if (!GiNaC::is_a<GiNaC::add>(e) && !GiNaC::is_a<GiNaC::mul>(e)) {
    fail("unsupported expression '" + toText(e) + "'");
  }
  for (std::size_t i = 0; i < e.nops(); ++i) checkSupported(e.op(i), symbols);
  // GiNaC keeps sqrt(-2) or (-8)^(1/3) unevaluated as complex numbers, and exp(1000) is
  // real but not a double.
  if (!hasVariable(e, symbols) && !std::isfinite(evaluate(e, symbols, {}))) {
    fail(shown() + " is not a finite real number");
  }
}

Function functionOf(const GiNaC::ex& e) {
  const std::string& name = GiNaC::ex_to<GiNaC::function>(e).get_name();
  if (name == "sin") return Function::Sin;
  if (name == "cos") return Function::Cos;
  if (name == "tan") return Function::Tan;
  if (name == "tanh") return Function::Tanh;
  if (name == "exp") return Function::Exp;
  if (name == "abs") return Function::Abs;
  fail("unsupported function '" + name + "'");
}

std::size_t indexOf(const GiNaC::ex& symbol, const Symbols& symbols) {
  for (std::size_t i = 0; i < symbols.size(); ++i) {
    if (symbol.is_equal(symbols[i])) return i;
  }
  throw std::logic_error("symbol '" + toText(symbol) + "' is not in the table");
}

bool hasVariable(const GiNaC::ex& e, const Symbols& symbols) {
  for (const auto& s : symbols) {
    if (e.has(s)) return true;
  }
  return false;
}

}  // namespace obsctl::symbolic::detail
