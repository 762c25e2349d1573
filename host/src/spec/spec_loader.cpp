// TOML -> Spec. Every check names the file, the field (with 1-based indices) and the
// reason, so a user can fix the spec from the message alone.
#include <toml++/toml.h>

#include <algorithm>
#include <cmath>
#include <set>
#include <sstream>
#include <utility>
#include <vector>

#include "spec/input_error.hpp"
#include "spec/input_file.hpp"
#include "spec/toml_text.hpp"
#include "spec/limits.hpp"
#include "spec/noise_scenarios.hpp"
#include "spec/spec.hpp"
#include "spec/toml_reader.hpp"
#include "util/atomic_file.hpp"
#include "util/sha256.hpp"
#include "util/text.hpp"

namespace obsctl {
namespace {

// toml++ keeps a table's keys sorted; the spec's meaning follows the file's order.
std::vector<std::pair<std::string, const toml::node*>> inFileOrder(const toml::table& table) {
  std::vector<std::pair<std::string, const toml::node*>> entries;
  for (const auto& [key, node] : table) entries.emplace_back(std::string(key.str()), &node);
  std::stable_sort(entries.begin(), entries.end(), [](const auto& a, const auto& b) {
    const auto& pa = a.second->source().begin;
    const auto& pb = b.second->source().begin;
    return pa.line != pb.line ? pa.line < pb.line : pa.column < pb.column;
  });
  return entries;
}

class Reader : public TomlReader {
 public:
  Reader(std::string path, const std::map<std::string, double>& parameters)
      : TomlReader(std::move(path)), parameters_(parameters) {}

  const toml::table& table(const toml::table& parent, const std::string& key, const std::string& field) const {
    const toml::node* node = parent.get(key);
    if (node == nullptr) fail(field, "missing table");
    if (!node->is_table()) fail(field, "must be a table", node);
    return *node->as_table();
  }

  // A number, or a string holding an expression in the spec's parameters.
  double number(const toml::node& node, const std::string& field) const {
    double value = 0.0;
    if (const auto* i = node.as_integer()) {
      value = static_cast<double>(i->get());
    } else if (const auto* d = node.as_floating_point()) {
      value = d->get();
    } else if (const auto* s = node.as_string()) {
      try {
        const symbolic::SymbolTable symbols{{}, parameters_};
        value = symbolic::Expression::parse(s->get(), symbols).evaluate({});
      } catch (const symbolic::ExpressionError& e) {
        fail(field, e.what(), &node);
      }
    } else {
      fail(field, "must be a number or an expression string", &node);
    }
    if (!std::isfinite(value)) fail(field, "must be finite", &node);
    // Squares and products of the spec's numbers reach the solver and the exact check:
    // a bound here keeps every one of them a finite double.
    if (std::fabs(value) > limits::kMaxMagnitude)
      fail(field, "magnitude " + shortNumber(value) + " is above the limit " + shortNumber(limits::kMaxMagnitude), &node);
    return value;
  }

  double number(const toml::table& parent, const std::string& key, const std::string& field,
                std::optional<double> fallback = std::nullopt) const {
    const toml::node* node = parent.get(key);
    if (node == nullptr) {
      if (fallback) return *fallback;
      fail(field, "missing");
    }
    return number(*node, field);
  }

  Eigen::VectorXd vector(const toml::node& node, const std::string& field, int expected) const {
    const toml::array& items = array(node, field);
    if (expected >= 0 && static_cast<int>(items.size()) != expected)
      fail(field, "has " + std::to_string(items.size()) + " entries, expected " + std::to_string(expected), &node);
    Eigen::VectorXd v(static_cast<Eigen::Index>(items.size()));
    for (std::size_t i = 0; i < items.size(); ++i)
      v(static_cast<Eigen::Index>(i)) = number(items[i], field + "[" + std::to_string(i + 1) + "]");
    return v;
  }

  // An array of rows. A bare number c stands for c*I when the matrix is square
  // (convenient for cost weights). rows/cols < 0 mean "any".
  Eigen::MatrixXd matrix(const toml::node& node, const std::string& field, int rows, int cols) const {
    if (node.is_number() || node.is_string()) {
      if (rows < 0 || rows != cols) fail(field, "must be an array of rows", &node);
      return number(node, field) * Eigen::MatrixXd::Identity(rows, cols);
    }
    const toml::array& rowItems = array(node, field);
    if (rowItems.empty()) fail(field, "must not be empty", &node);
    if (rows >= 0 && static_cast<int>(rowItems.size()) != rows)
      fail(field, "has " + std::to_string(rowItems.size()) + " rows, expected " + std::to_string(rows), &node);
    Eigen::MatrixXd out;
    for (std::size_t r = 0; r < rowItems.size(); ++r) {
      const std::string rowField = field + "[" + std::to_string(r + 1) + "]";
      const toml::array& entries = array(rowItems[r], rowField);
      const int width = cols >= 0 ? cols : (out.size() > 0 ? static_cast<int>(out.cols()) : static_cast<int>(entries.size()));
      if (static_cast<int>(entries.size()) != width || width == 0)
        fail(rowField, "has " + std::to_string(entries.size()) + " entries, expected " + std::to_string(width), &rowItems[r]);
      if (r == 0) out.resize(static_cast<Eigen::Index>(rowItems.size()), width);
      for (int c = 0; c < width; ++c)
        out(static_cast<Eigen::Index>(r), c) =
            number(entries[static_cast<std::size_t>(c)], rowField + "[" + std::to_string(c + 1) + "]");
    }
    return out;
  }

  std::vector<std::string> strings(const toml::node& node, const std::string& field, int expected) const {
    const toml::array& items = array(node, field);
    if (expected >= 0 && static_cast<int>(items.size()) != expected)
      fail(field, "has " + std::to_string(items.size()) + " entries, expected " + std::to_string(expected), &node);
    std::vector<std::string> out;
    for (std::size_t i = 0; i < items.size(); ++i) {
      const auto* s = items[i].as_string();
      if (s == nullptr) fail(field + "[" + std::to_string(i + 1) + "]", "must be a string", &items[i]);
      out.push_back(s->get());
    }
    return out;
  }

  std::string string(const toml::table& parent, const std::string& key, const std::string& field,
                     const std::string& fallback, const std::set<std::string>& allowed = {}) const {
    const toml::node* node = parent.get(key);
    if (node == nullptr) return fallback;
    const auto* s = node->as_string();
    if (s == nullptr) fail(field, "must be a string", node);
    if (!allowed.empty() && allowed.count(s->get()) == 0) {
      std::string list;
      for (const auto& a : allowed) list += (list.empty() ? "" : ", ") + a;
      fail(field, "'" + s->get() + "' is not one of: " + list, node);
    }
    return s->get();
  }

  // Names reach the generated header, gnuplot scripts and one-line messages: no control
  // characters, and short.
  void printable(const std::string& text, const std::string& field, const toml::node* at) const {
    constexpr std::size_t kMaxNameLength = 200;
    if (text.size() > kMaxNameLength) fail(field, "longer than " + std::to_string(kMaxNameLength) + " characters", at);
    for (const char ch : text)
      if (static_cast<unsigned char>(ch) < 0x20 || ch == 0x7f) fail(field, "must not hold control characters", at);
  }

  const std::map<std::string, double>& parameters() const { return parameters_; }
  void setParameters(std::map<std::string, double> p) { parameters_ = std::move(p); }

 private:
  std::map<std::string, double> parameters_;
};

// In file order, so that a parameter may use those above it (docs/spec.md); an override
// takes the place of the file's value where it stands, so those below it see it too.
std::map<std::string, double> readParameters(Reader& reader, const toml::table& root,
                                             const std::map<std::string, double>& overrides) {
  for (const auto& [name, value] : overrides) {
    if (!std::isfinite(value)) reader.fail("parameters." + name, "override must be finite");
    if (std::fabs(value) > limits::kMaxMagnitude)
      reader.fail("parameters." + name, "override magnitude " + shortNumber(value) + " is above the limit " +
                                            shortNumber(limits::kMaxMagnitude));
  }
  std::map<std::string, double> params;
  if (const toml::node* node = root.get("parameters")) {
    if (!node->is_table()) reader.fail("parameters", "must be a table", node);
    for (const auto& [name, valueNode] : inFileOrder(*node->as_table())) {
      const toml::node& value = *valueNode;
      if (name.size() >= 2 && (name[0] == 'x' || name[0] == 'u') &&
          name.find_first_not_of("0123456789", 1) == std::string::npos)
        reader.fail("parameters." + name, "name is reserved for a state or input", &value);
      const auto overridden = overrides.find(name);
      params[name] = overridden != overrides.end() ? overridden->second : reader.number(value, "parameters." + name);
      reader.setParameters(params);
    }
  }
  for (const auto& [name, value] : overrides)
    if (params.count(name) == 0) reader.fail("parameters." + name, "cannot override: no such parameter");
  reader.setParameters(params);
  return params;
}

std::vector<symbolic::Expression> readExpressions(const Reader& reader, const toml::node& node,
                                                  const std::string& field, int expected,
                                                  const symbolic::SymbolTable& symbols,
                                                  std::vector<std::string>& texts) {
  texts = reader.strings(node, field, expected);
  std::vector<symbolic::Expression> out;
  const toml::array& items = *node.as_array();
  for (std::size_t i = 0; i < texts.size(); ++i) {
    try {
      out.push_back(symbolic::Expression::parse(texts[i], symbols));
    } catch (const symbolic::ExpressionError& e) {
      reader.fail(field + "[" + std::to_string(i + 1) + "]", e.what(), &items[i]);
    }
  }
  return out;
}

std::vector<JacobianBound> readUserBounds(const Reader& reader, const toml::node& node, int n, int p) {
  std::vector<JacobianBound> bounds;
  const toml::array& items = reader.array(node, "plant.jacobian_bounds");
  for (std::size_t i = 0; i < items.size(); ++i) {
    const std::string field = "plant.jacobian_bounds[" + std::to_string(i + 1) + "]";
    if (!items[i].is_table()) reader.fail(field, "must be a table", &items[i]);
    const toml::table& t = *items[i].as_table();
    reader.onlyKeys(t, field, {"function", "row", "col", "lo", "hi"});
    JacobianBound b;
    const std::string fn = reader.string(t, "function", field + ".function", "", {"f", "g"});
    if (fn.empty()) reader.fail(field + ".function", "missing (\"f\" or \"g\")", &items[i]);
    b.function = fn[0];
    const int rows = b.function == 'f' ? n : p;
    const double row = reader.number(t, "row", field + ".row");
    const double col = reader.number(t, "col", field + ".col");
    if (row != std::floor(row) || row < 1 || row > rows)
      reader.fail(field + ".row", "must be an integer in 1.." + std::to_string(rows), &items[i]);
    if (col != std::floor(col) || col < 1 || col > n)
      reader.fail(field + ".col", "must be an integer in 1.." + std::to_string(n), &items[i]);
    b.row = static_cast<int>(row) - 1;
    b.col = static_cast<int>(col) - 1;
    b.lo = reader.number(t, "lo", field + ".lo");
    b.hi = reader.number(t, "hi", field + ".hi");
    if (!(b.lo <= b.hi)) reader.fail(field, "lo must not exceed hi", &items[i]);
    bounds.push_back(b);
  }
  return bounds;
}

void readPlant(const Reader& reader, const toml::table& plant, Spec& spec) {
  reader.onlyKeys(plant, "plant", {"states", "inputs", "outputs", "A", "B", "f", "g", "jacobian_bounds", "box", "true"});
  const toml::node* a = plant.get("A");
  if (a == nullptr) reader.fail("plant.A", "missing");
  spec.A = reader.matrix(*a, "plant.A", -1, -1);
  if (spec.A.rows() != spec.A.cols())
    reader.fail("plant.A", "must be square, is " + std::to_string(spec.A.rows()) + "x" + std::to_string(spec.A.cols()), a);
  const int n = spec.n();
  const toml::node* b = plant.get("B");
  if (b == nullptr) reader.fail("plant.B", "missing");
  spec.B = reader.matrix(*b, "plant.B", n, -1);
  const int m = spec.m();

  symbolic::SymbolTable symbols{{}, reader.parameters()};
  for (int i = 1; i <= n; ++i) symbols.variables.push_back("x" + std::to_string(i));
  for (int i = 1; i <= m; ++i) symbols.variables.push_back("u" + std::to_string(i));

  const toml::node* f = plant.get("f");
  if (f == nullptr) reader.fail("plant.f", "missing (use \"0\" entries for a linear plant)");
  spec.f = readExpressions(reader, *f, "plant.f", n, symbols, spec.fText);
  for (int i = 0; i < n; ++i)
    for (int k = 0; k < m; ++k)
      if (spec.f[static_cast<std::size_t>(i)].dependsOn(static_cast<std::size_t>(n + k)))
        reader.fail("plant.f[" + std::to_string(i + 1) + "]", "must not depend on the input u" + std::to_string(k + 1) + " (the model is xdot = A x + B u + f(x))", f);
  const toml::node* g = plant.get("g");
  if (g == nullptr) reader.fail("plant.g", "missing");
  spec.g = readExpressions(reader, *g, "plant.g", -1, symbols, spec.gText);
  if (spec.g.empty()) reader.fail("plant.g", "needs at least one output", g);
  const int p = spec.p();

  auto names = [&](const char* key, int count, const char* prefix) {
    std::vector<std::string> out;
    if (const toml::node* node = plant.get(key)) {
      out = reader.strings(*node, std::string("plant.") + key, count);
    } else {
      for (int i = 1; i <= count; ++i) out.push_back(prefix + std::to_string(i));
    }
    return out;
  };
  spec.stateNames = names("states", n, "x");
  spec.inputNames = names("inputs", m, "u");
  spec.outputNames = names("outputs", p, "y");
  for (const auto& [key, list] : {std::pair<const char*, const std::vector<std::string>*>{"states", &spec.stateNames},
                                  {"inputs", &spec.inputNames},
                                  {"outputs", &spec.outputNames}})
    for (std::size_t i = 0; i < list->size(); ++i)
      reader.printable((*list)[i], std::string("plant.") + key + "[" + std::to_string(i + 1) + "]", plant.get(key));

  if (const toml::node* bounds = plant.get("jacobian_bounds")) spec.userBounds = readUserBounds(reader, *bounds, n, p);
  if (const toml::node* boxNode = plant.get("box")) {
    if (!boxNode->is_table()) reader.fail("plant.box", "must be a table with lo and hi", boxNode);
    const toml::table& box = *boxNode->as_table();
    reader.onlyKeys(box, "plant.box", {"lo", "hi"});
    if (!box.get("lo") || !box.get("hi")) reader.fail("plant.box", "needs both lo and hi", boxNode);
    StateBox sb{reader.vector(*box.get("lo"), "plant.box.lo", n), reader.vector(*box.get("hi"), "plant.box.hi", n)};
    for (int i = 0; i < n; ++i)
      if (!(sb.lo(i) < 0.0 && 0.0 < sb.hi(i)))
        reader.fail("plant.box", "must contain the origin in its interior (x" + std::to_string(i + 1) + ")", boxNode);
    spec.box = sb;
  }
}

// [plant.true]: the emulated plant's own parameters (each one of [parameters]) and A. An
// A left out is plant.A read again with those parameters, so entries written in them follow.
void readTruePlant(const Reader& design, const toml::table& plant, Spec& spec) {
  const toml::node* node = plant.get("true");
  if (node == nullptr) return;
  if (!node->is_table()) design.fail("plant.true", "must be a table", node);
  const toml::table& t = *node->as_table();
  design.onlyKeys(t, "plant.true", {"parameters", "A"});
  TruePlant tp;
  tp.parameters = spec.parameters;
  if (const toml::node* params = t.get("parameters")) {
    if (!params->is_table()) design.fail("plant.true.parameters", "must be a table", params);
    for (const auto& [key, value] : *params->as_table()) {
      const std::string name(key.str());
      if (spec.parameters.count(name) == 0) design.fail("plant.true.parameters." + name, "no such parameter in [parameters]", &value);
      tp.parameters[name] = design.number(value, "plant.true.parameters." + name);
    }
  }
  Reader reader = design;
  reader.setParameters(tp.parameters);
  const int n = spec.n();
  if (const toml::node* a = t.get("A")) {
    tp.A = reader.matrix(*a, "plant.true.A", n, n);
  } else {
    tp.A = reader.matrix(*plant.get("A"), "plant.A", n, n);
  }
  symbolic::SymbolTable symbols{{}, tp.parameters};
  for (int i = 1; i <= n; ++i) symbols.variables.push_back("x" + std::to_string(i));
  for (int i = 1; i <= spec.m(); ++i) symbols.variables.push_back("u" + std::to_string(i));
  std::vector<std::string> texts;
  tp.f = readExpressions(reader, *plant.get("f"), "plant.f", n, symbols, texts);
  spec.truePlant = std::move(tp);
}

void readDesign(const Reader& reader, const toml::table& design, Spec& spec) {
  reader.onlyKeys(design, "design", {"Q", "R", "S", "x0", "xhat0", "K_max", "L_max", "decay_rate",
                                     "strictness", "verify_margin", "scaling", "relaxation", "loop",
                                     "noise_amplitude"});
  const int n = spec.n();
  const int m = spec.m();
  DesignSettings& d = spec.design;
  auto need = [&](const char* key) -> const toml::node& {
    const toml::node* node = design.get(key);
    if (node == nullptr) reader.fail(std::string("design.") + key, "missing");
    return *node;
  };
  d.Q = reader.matrix(need("Q"), "design.Q", n, n);
  d.R = reader.matrix(need("R"), "design.R", m, m);
  d.S = design.get("S") ? reader.matrix(need("S"), "design.S", n, m) : Eigen::MatrixXd::Zero(n, m);
  if (!d.Q.isApprox(d.Q.transpose(), 0.0)) reader.fail("design.Q", "must be symmetric", design.get("Q"));
  if (!d.R.isApprox(d.R.transpose(), 0.0)) reader.fail("design.R", "must be symmetric", design.get("R"));
  d.x0 = reader.vector(need("x0"), "design.x0", n);
  d.xhat0 = reader.vector(need("xhat0"), "design.xhat0", n);
  d.maxGainK = reader.number(design, "K_max", "design.K_max");
  d.maxGainL = reader.number(design, "L_max", "design.L_max");
  if (!(d.maxGainK > 0)) reader.fail("design.K_max", "must be positive", design.get("K_max"));
  if (!(d.maxGainL > 0)) reader.fail("design.L_max", "must be positive", design.get("L_max"));
  d.decayRate = reader.number(design, "decay_rate", "design.decay_rate", 0.0);
  if (d.decayRate < 0) reader.fail("design.decay_rate", "must not be negative", design.get("decay_rate"));
  d.strictness = reader.number(design, "strictness", "design.strictness", 1e-6);
  if (!(d.strictness > 0)) reader.fail("design.strictness", "must be positive", design.get("strictness"));
  d.noiseAmplitude = reader.number(design, "noise_amplitude", "design.noise_amplitude", 0.0);
  if (!(d.noiseAmplitude >= 0 && d.noiseAmplitude < 1))
    reader.fail("design.noise_amplitude", "must be in [0, 1)", design.get("noise_amplitude"));
  d.verifyMargin = reader.number(design, "verify_margin", "design.verify_margin", 1e-9);
  if (!(d.verifyMargin > 0)) reader.fail("design.verify_margin", "must be positive", design.get("verify_margin"));
  d.scaling = reader.string(design, "scaling", "design.scaling", "auto", {"auto", "on", "off"});
  d.relaxation = reader.string(design, "relaxation", "design.relaxation", "auto", {"auto", "vertices", "d-scaling"});
  d.loop = reader.string(design, "loop", "design.loop", "continuous", {"continuous", "sampled"});
}

bool isSignalName(const Spec& spec, const std::string& s) {
  const auto indexed = [&](const std::string& prefix, int count) {
    if (s.rfind(prefix, 0) != 0 || s.size() == prefix.size()) return false;
    const std::string digits = s.substr(prefix.size());
    if (digits.find_first_not_of("0123456789") != std::string::npos || digits[0] == '0') return false;
    if (digits.size() > 4) return false;  // no dimension reaches 10^4; std::stoi must not overflow
    const int k = std::stoi(digits);
    return k >= 1 && k <= count;
  };
  return indexed("xhat", spec.n()) || indexed("x", spec.n()) || indexed("u", spec.m()) || indexed("y", spec.p());
}

void readFirmware(const Reader& reader, const toml::table& fw, Spec& spec) {
  reader.onlyKeys(fw, "firmware", {"rate_hz", "integrator", "arithmetic", "baud", "decimation", "scenario", "pwm"});
  FirmwareSettings& s = spec.firmware;
  s.rateHz = reader.number(fw, "rate_hz", "firmware.rate_hz", 1000.0);
  // The header carries the rate as an integer (OBSCTL_RATE_HZ), and the host references
  // hold every step of a scenario in memory.
  if (s.rateHz != std::floor(s.rateHz) || s.rateHz < 1 || s.rateHz > limits::kMaxRateHz)
    reader.fail("firmware.rate_hz", "must be an integer in 1.." + std::to_string(static_cast<long>(limits::kMaxRateHz)),
                fw.get("rate_hz"));
  s.integrator = reader.string(fw, "integrator", "firmware.integrator", "euler", {"euler", "rk4"});
  s.arithmetic = reader.string(fw, "arithmetic", "firmware.arithmetic", "float", {"float", "fixed"});
  if (s.arithmetic == "fixed" && s.integrator != "euler")
    reader.fail("firmware.arithmetic", "\"fixed\" needs integrator = \"euler\" (the fixed-point step is Euler only)", fw.get("arithmetic"));
  const double baud = reader.number(fw, "baud", "firmware.baud", 1000000.0);
  if (baud != std::floor(baud) || baud < 1 || baud > limits::kMaxBaud)
    reader.fail("firmware.baud", "must be an integer in 1.." + std::to_string(static_cast<long>(limits::kMaxBaud)),
                fw.get("baud"));
  s.baud = static_cast<long>(baud);
  const double decimation = reader.number(fw, "decimation", "firmware.decimation", 10.0);
  if (decimation != std::floor(decimation) || decimation < 1 || decimation > 65535)
    reader.fail("firmware.decimation", "must be an integer in 1..65535", fw.get("decimation"));
  s.decimation = static_cast<int>(decimation);
  s.scenario = reader.string(fw, "scenario", "firmware.scenario", "clean",
                             {noiseScenarioNames().begin(), noiseScenarioNames().end()});
  if (const toml::node* pwm = fw.get("pwm")) {
    const toml::array& items = reader.array(*pwm, "firmware.pwm");
    std::set<std::string> pins;
    for (std::size_t i = 0; i < items.size(); ++i) {
      const std::string field = "firmware.pwm[" + std::to_string(i + 1) + "]";
      if (!items[i].is_table()) reader.fail(field, "must be a table", &items[i]);
      const toml::table& t = *items[i].as_table();
      reader.onlyKeys(t, field, {"pin", "signal", "min", "max"});
      PwmChannel c;
      c.pin = reader.string(t, "pin", field + ".pin", "", {"D3", "D5", "D6", "D11"});
      if (c.pin.empty()) reader.fail(field + ".pin", "missing", &items[i]);
      if (!pins.insert(c.pin).second) reader.fail(field + ".pin", "pin " + c.pin + " is used twice", &items[i]);
      c.signal = reader.string(t, "signal", field + ".signal", "");
      if (!isSignalName(spec, c.signal))
        reader.fail(field + ".signal", "'" + c.signal + "' is not a signal (x1..xn, xhat1..xhatn, u1..um, y1..yp)", &items[i]);
      c.min = reader.number(t, "min", field + ".min");
      c.max = reader.number(t, "max", field + ".max");
      if (!(c.min < c.max)) reader.fail(field, "min must be below max", &items[i]);
      s.pwm.push_back(c);
    }
  }
}

}  // namespace

Spec parseSpec(const std::string& text, const std::string& path, const std::map<std::string, double>& overrides) {
  const toml::table root = parseTomlText(text, path);
  Spec spec;
  spec.path = path;
  std::string hashed = text;
  for (const auto& [name, value] : overrides) {
    std::ostringstream line;
    line.precision(17);
    line << "\n# override " << name << " = " << value;
    hashed += line.str();
  }
  spec.sha256 = sha256Hex(hashed);

  Reader reader(path, {});
  reader.onlyKeys(root, "", {"name", "parameters", "plant", "design", "firmware"});
  spec.parameters = readParameters(reader, root, overrides);
  spec.name = reader.string(root, "name", "name", "unnamed");
  reader.printable(spec.name, "name", root.get("name"));
  readPlant(reader, reader.table(root, "plant", "plant"), spec);
  readTruePlant(reader, reader.table(root, "plant", "plant"), spec);
  readDesign(reader, reader.table(root, "design", "design"), spec);
  if (const toml::node* fw = root.get("firmware")) {
    if (!fw->is_table()) reader.fail("firmware", "must be a table", fw);
    readFirmware(reader, *fw->as_table(), spec);
  }
  // The RK4 step is dense and shares its matrices between the plant and the observer.
  if (spec.truePlant && spec.firmware.integrator != "euler")
    reader.fail("plant.true", "needs [firmware] integrator = \"euler\" (the RK4 step has one model for plant and observer)");
  return spec;
}

Spec plantModel(const Spec& spec) {
  Spec plant = spec;
  if (spec.truePlant) {
    plant.A = spec.truePlant->A;
    plant.parameters = spec.truePlant->parameters;
    plant.f = spec.truePlant->f;
  }
  plant.truePlant.reset();
  return plant;
}

std::string readSpecText(const std::string& path) { return readInputFile(path, "spec file"); }

Spec loadSpec(const std::string& path, const std::map<std::string, double>& overrides) {
  return parseSpec(readSpecText(path), path, overrides);
}

}  // namespace obsctl
