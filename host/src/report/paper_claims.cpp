#include "report/paper_claims.hpp"

#include <toml++/toml.h>

#include <filesystem>
#include <set>

#include "spec/input_error.hpp"

namespace obsctl::report {
namespace {

class Reader {
 public:
  explicit Reader(std::string path) : path_(std::move(path)) {}

  [[noreturn]] void fail(const std::string& field, const std::string& reason, const toml::node* at = nullptr) const {
    std::string where = path_;
    if (at != nullptr && at->source().begin.line > 0) where += ":" + std::to_string(at->source().begin.line);
    throw InputError(where, field, reason);
  }

  void onlyKeys(const toml::table& t, const std::string& field, const std::set<std::string>& known) const {
    for (const auto& [key, node] : t)
      if (known.count(std::string(key.str())) == 0)
        fail(field.empty() ? std::string(key.str()) : field + "." + std::string(key.str()), "unknown key", &node);
  }

  const toml::node& node(const toml::table& t, const std::string& key, const std::string& field) const {
    const toml::node* n = t.get(key);
    if (n == nullptr) fail(field, "missing");
    return *n;
  }

  const toml::table& table(const toml::table& t, const std::string& key, const std::string& field) const {
    const toml::node& n = node(t, key, field);
    if (!n.is_table()) fail(field, "must be a table", &n);
    return *n.as_table();
  }

  std::string text(const toml::table& t, const std::string& key, const std::string& field) const {
    const toml::node& n = node(t, key, field);
    if (!n.is_string() || n.as_string()->get().empty()) fail(field, "must be a non-empty string", &n);
    return n.as_string()->get();
  }

  double number(const toml::node& n, const std::string& field) const {
    if (const auto* i = n.as_integer()) return static_cast<double>(i->get());
    if (const auto* d = n.as_floating_point()) return d->get();
    fail(field, "must be a number", &n);
  }
  double number(const toml::table& t, const std::string& key, const std::string& field) const {
    return number(node(t, key, field), field);
  }

  const toml::array& array(const toml::table& t, const std::string& key, const std::string& field) const {
    const toml::node& n = node(t, key, field);
    if (!n.is_array() || n.as_array()->empty()) fail(field, "must be a non-empty array", &n);
    return *n.as_array();
  }

  std::vector<double> numbers(const toml::table& t, const std::string& key, const std::string& field) const {
    std::vector<double> out;
    const toml::array& a = array(t, key, field);
    for (std::size_t i = 0; i < a.size(); ++i) out.push_back(number(*a.get(i), field + "[" + std::to_string(i + 1) + "]"));
    return out;
  }

  std::vector<std::string> verdicts(const toml::table& t, const std::string& key, const std::string& field) const {
    std::vector<std::string> out;
    const toml::array& a = array(t, key, field);
    for (std::size_t i = 0; i < a.size(); ++i) {
      const toml::node& n = *a.get(i);
      const auto* s = n.as_string();
      if (s == nullptr || (s->get() != "C" && s->get() != "D"))
        fail(field + "[" + std::to_string(i + 1) + "]", "must be \"C\" or \"D\" (Table I's letters)", &n);
      out.push_back(s->get());
    }
    return out;
  }

  // A quotation: where + text, and the fields the caller reads.
  Quote quote(const toml::table& t, const std::string& field, std::set<std::string> extra = {}) const {
    extra.insert({"where", "text"});
    onlyKeys(t, field, extra);
    return Quote{text(t, "where", field + ".where"), text(t, "text", field + ".text")};
  }
  Quote quoteAt(const toml::table& parent, const std::string& key) const { return quote(table(parent, key, key), key); }

 private:
  std::string path_;
};

}  // namespace

PaperClaims loadPaperClaims(const std::string& path) {
  PaperClaims c;
  c.path = path;
  toml::table root;
  try {
    root = toml::parse_file(path);
  } catch (const toml::parse_error& e) {
    const auto line = e.source().begin.line;
    throw InputError(path + (line > 0 ? ":" + std::to_string(line) : ""), "", std::string(e.description()));
  }
  const Reader r(path);
  r.onlyKeys(root, "", {"source", "gains_file", "gains", "example", "theorem1", "shared_parameter", "cost", "schur26",
                        "objective", "table1", "figure"});
  c.source = r.text(root, "source", "source");
  const std::string gainsFile = r.text(root, "gains_file", "gains_file");
  c.gainsPath = (std::filesystem::path(path).parent_path() / gainsFile).string();

  const toml::table& example = r.table(root, "example", "example");
  c.example = r.quote(example, "example", {"gamma", "x0", "xhat0", "vertices"});
  c.gamma = r.number(example, "gamma", "example.gamma");
  c.x0 = r.numbers(example, "x0", "example.x0");
  c.xhat0 = r.numbers(example, "xhat0", "example.xhat0");
  const toml::table& vertices = r.table(example, "vertices", "example.vertices");
  c.vertices = r.quote(vertices, "example.vertices", {"g22"});
  c.g22 = r.numbers(vertices, "g22", "example.vertices.g22");
  if (c.g22.size() != 2) r.fail("example.vertices.g22", "must be [lower, upper]");

  c.gains = r.quoteAt(root, "gains");
  c.theorem1 = r.quoteAt(root, "theorem1");
  c.sharedParameter = r.quoteAt(root, "shared_parameter");
  c.schur26 = r.quoteAt(root, "schur26");
  c.objective = r.quoteAt(root, "objective");

  const toml::table& cost = r.table(root, "cost", "cost");
  c.cost = r.quote(cost, "cost", {"values", "bound"});
  const toml::table& values = r.table(cost, "values", "cost.values");
  c.costValues = r.quote(values, "cost.values", {"Q", "R", "S"});
  c.Q = r.number(values, "Q", "cost.values.Q");
  c.R = r.number(values, "R", "cost.values.R");
  c.S = r.number(values, "S", "cost.values.S");
  c.costBound = r.quote(r.table(cost, "bound", "cost.bound"), "cost.bound");

  const toml::table& table1 = r.table(root, "table1", "table1");
  c.table1 = r.quote(table1, "table1", {"output", "gamma", "proposed", "method13", "legend"});
  c.table1Output = r.text(table1, "output", "table1.output");
  c.table1Legend = r.text(table1, "legend", "table1.legend");
  c.table1Gamma = r.numbers(table1, "gamma", "table1.gamma");
  c.table1Proposed = r.verdicts(table1, "proposed", "table1.proposed");
  c.table1Method13 = r.verdicts(table1, "method13", "table1.method13");
  if (c.table1Proposed.size() != c.table1Gamma.size() || c.table1Method13.size() != c.table1Gamma.size())
    r.fail("table1", "proposed and method13 need one letter per gamma");

  const toml::node& figures = r.node(root, "figure", "figure");
  if (!figures.is_array_of_tables()) r.fail("figure", "must be an array of tables ([[figure]])", &figures);
  const toml::array& list = *figures.as_array();
  for (std::size_t i = 0; i < list.size(); ++i) {
    const std::string field = "figure[" + std::to_string(i + 1) + "]";
    const toml::table& t = *list.get(i)->as_table();
    PaperFigure f;
    f.quote = r.quote(t, field, {"number", "frequency", "amplitude", "on_f", "state", "scenario"});
    f.number = static_cast<int>(r.number(t, "number", field + ".number"));
    const std::vector<double> band = r.numbers(t, "frequency", field + ".frequency");
    if (band.size() != 2) r.fail(field + ".frequency", "must be [from, to] in Hz");
    f.f0 = band[0];
    f.f1 = band[1];
    f.amplitude = r.number(t, "amplitude", field + ".amplitude");
    const toml::node& onF = r.node(t, "on_f", field + ".on_f");
    if (!onF.is_boolean()) r.fail(field + ".on_f", "must be true or false", &onF);
    f.onF = onF.as_boolean()->get();
    f.state = static_cast<int>(r.number(t, "state", field + ".state"));
    if (f.state < 1) r.fail(field + ".state", "must be a 1-based state index");
    f.scenario = r.text(t, "scenario", field + ".scenario");
    c.figures.push_back(std::move(f));
  }
  return c;
}

}  // namespace obsctl::report
