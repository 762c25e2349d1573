#include "campaign/campaign_file.hpp"

#include <toml++/toml.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <limits>
#include <regex>
#include <set>
#include <sstream>
#include <tuple>

#include "spec/input_error.hpp"
#include "spec/input_file.hpp"
#include "spec/limits.hpp"
#include "spec/toml_text.hpp"
#include "spec/noise_scenarios.hpp"
#include "spec/spec.hpp"
#include "spec/toml_reader.hpp"
#include "util/atomic_file.hpp"
#include "util/sha256.hpp"

namespace obsctl::campaign {
namespace {

namespace fs = std::filesystem;

// The campaign file, its spec and its gains are read whole (they are hashed into every
// record): each within the limit of a spec (readInputFile), so /dev/zero is refused.

// A number as a message shows it: 1e-300, 1000, 0.5.
std::string shown(double v) {
  std::ostringstream out;
  out << v;
  return out.str();
}

// A 1-based index of A as the regex matched it (digits only); 0 when it does not fit an int.
int entryIndex(const std::string& digits) {
  int v = 0;
  const auto [end, error] = std::from_chars(digits.data(), digits.data() + digits.size(), v);
  return error == std::errc() && end == digits.data() + digits.size() ? v : 0;
}

class Reader : public TomlReader {
 public:
  using TomlReader::TomlReader;

  double number(const toml::node& node, const std::string& field) const {
    double v = 0.0;
    if (const auto* i = node.as_integer()) {
      v = static_cast<double>(i->get());
    } else if (const auto* d = node.as_floating_point()) {
      v = d->get();
    } else {
      fail(field, "must be a number", &node);
    }
    if (!std::isfinite(v)) fail(field, "must be finite", &node);
    // As a spec's numbers: starts, relative errors and factors of this size overflow the
    // runs' float and fixed arithmetic into records of NaN.
    if (std::fabs(v) > limits::kMaxMagnitude)
      fail(field, "magnitude " + shown(v) + " is above the limit " + shown(limits::kMaxMagnitude), &node);
    return v;
  }

  long integer(const toml::table& t, const std::string& key, const std::string& field, long lo, long hi,
               std::optional<long> fallback = std::nullopt) const {
    const toml::node* node = t.get(key);
    if (node == nullptr) {
      if (fallback) return *fallback;
      fail(field, "missing");
    }
    const auto* i = node->as_integer();
    if (i == nullptr || i->get() < lo || i->get() > hi)
      fail(field, "must be an integer in " + std::to_string(lo) + ".." + std::to_string(hi), node);
    return static_cast<long>(i->get());
  }

  std::string string(const toml::table& t, const std::string& key, const std::string& field,
                     std::optional<std::string> fallback = std::nullopt) const {
    const toml::node* node = t.get(key);
    if (node == nullptr) {
      if (fallback) return *fallback;
      fail(field, "missing");
    }
    const auto* s = node->as_string();
    if (s == nullptr) fail(field, "must be a string", node);
    return s->get();
  }

  const toml::table* table(const toml::table& t, const std::string& key, const std::string& field) const {
    const toml::node* node = t.get(key);
    if (node == nullptr) return nullptr;
    if (!node->is_table()) fail(field, "must be a table", node);
    return node->as_table();
  }

  // [a, b] of two numbers.
  std::pair<double, double> pair(const toml::node& node, const std::string& field) const {
    const toml::array& a = array(node, field);
    if (a.size() != 2) fail(field, "must be two numbers", &node);
    return {number(a[0], field + "[1]"), number(a[1], field + "[2]")};
  }

  // A table with exactly one of uniform = [lo, hi] and normal = [mean, sd].
  Distribution distribution(const toml::table& t, const std::string& field, const toml::node* at) const {
    const toml::node* u = t.get("uniform");
    const toml::node* n = t.get("normal");
    if ((u == nullptr) == (n == nullptr)) fail(field, "needs one of uniform = [lo, hi] or normal = [mean, sd]", at);
    Distribution d;
    if (u != nullptr) {
      std::tie(d.a, d.b) = pair(*u, field + ".uniform");
      if (!(d.a <= d.b)) fail(field + ".uniform", "lo must not exceed hi", u);
    } else {
      d.kind = Distribution::Kind::Normal;
      std::tie(d.a, d.b) = pair(*n, field + ".normal");
      if (!(d.b >= 0.0)) fail(field + ".normal", "the standard deviation must not be negative", n);
    }
    return d;
  }

};

// [x0] or [xhat0]: box = [[lo, hi], ...] or mean = [...] with sd = [...].
StartDistribution readStart(const Reader& r, const toml::table& root, const std::string& key, int n) {
  StartDistribution s;
  const toml::table* t = r.table(root, key, key);
  if (t == nullptr) return s;
  r.onlyKeys(*t, key, {"box", "mean", "sd"});
  s.drawn = true;
  if (const toml::node* box = t->get("box")) {
    if (t->get("mean") || t->get("sd")) r.fail(key, "give box, or mean and sd, not both", box);
    const toml::array& rows = r.array(*box, key + ".box");
    if (static_cast<int>(rows.size()) != n)
      r.fail(key + ".box", "has " + std::to_string(rows.size()) + " entries, the spec has " + std::to_string(n) + " states", box);
    for (std::size_t i = 0; i < rows.size(); ++i) {
      const std::string f = key + ".box[" + std::to_string(i + 1) + "]";
      Distribution d;
      std::tie(d.a, d.b) = r.pair(rows[i], f);
      if (!(d.a <= d.b)) r.fail(f, "lo must not exceed hi", &rows[i]);
      s.perState.push_back(d);
    }
    return s;
  }
  const toml::node* mean = t->get("mean");
  const toml::node* sd = t->get("sd");
  if (mean == nullptr || sd == nullptr) r.fail(key, "needs box = [[lo, hi], ...], or mean = [...] and sd = [...]");
  const toml::array& m = r.array(*mean, key + ".mean");
  const toml::array& d = r.array(*sd, key + ".sd");
  if (static_cast<int>(m.size()) != n || static_cast<int>(d.size()) != n)
    r.fail(key, "mean and sd need one entry per state (" + std::to_string(n) + ")", mean);
  for (int i = 0; i < n; ++i) {
    Distribution g;
    g.kind = Distribution::Kind::Normal;
    g.a = r.number(m[static_cast<std::size_t>(i)], key + ".mean[" + std::to_string(i + 1) + "]");
    g.b = r.number(d[static_cast<std::size_t>(i)], key + ".sd[" + std::to_string(i + 1) + "]");
    if (!(g.b >= 0.0)) r.fail(key + ".sd[" + std::to_string(i + 1) + "]", "must not be negative", &d[static_cast<std::size_t>(i)]);
    s.perState.push_back(g);
  }
  return s;
}

std::vector<Mismatch> readMismatch(const Reader& r, const toml::table& root, const Spec& spec) {
  std::vector<Mismatch> out;
  const toml::node* node = root.get("mismatch");
  if (node == nullptr) return out;
  const toml::array& items = r.array(*node, "mismatch");
  std::set<std::string> names;
  static const std::regex entry(R"(A\[\s*([0-9]+)\s*,\s*([0-9]+)\s*\])");
  for (std::size_t k = 0; k < items.size(); ++k) {
    const std::string field = "mismatch[" + std::to_string(k + 1) + "]";
    if (!items[k].is_table()) r.fail(field, "must be a table ([[mismatch]])", &items[k]);
    const toml::table& t = *items[k].as_table();
    r.onlyKeys(t, field, {"name", "parameter", "entries", "uniform", "normal", "bins", "levels"});
    Mismatch m;
    const bool byParameter = t.get("parameter") != nullptr;
    const bool byEntries = t.get("entries") != nullptr;
    if (byParameter == byEntries) r.fail(field, "needs one of parameter = \"NAME\" or entries = [\"A[i,j]\", ...]", &items[k]);
    if (byParameter) {
      m.parameter = r.string(t, "parameter", field + ".parameter");
      if (spec.parameters.count(m.parameter) == 0)
        r.fail(field + ".parameter", "'" + m.parameter + "' is not in the spec's [parameters]", t.get("parameter"));
    } else {
      const toml::array& e = r.array(*t.get("entries"), field + ".entries");
      if (e.empty()) r.fail(field + ".entries", "must name at least one entry", t.get("entries"));
      for (std::size_t i = 0; i < e.size(); ++i) {
        const std::string f = field + ".entries[" + std::to_string(i + 1) + "]";
        const auto* s = e[i].as_string();
        std::smatch match;
        std::string text = s ? s->get() : std::string();
        if (s == nullptr || !std::regex_match(text, match, entry)) r.fail(f, "must be \"A[row,col]\" (1-based)", &e[i]);
        const int row = entryIndex(match[1].str()), col = entryIndex(match[2].str());
        if (row < 1 || row > spec.n() || col < 1 || col > spec.n())
          r.fail(f, "A is " + std::to_string(spec.n()) + "x" + std::to_string(spec.n()), &e[i]);
        if (spec.A(row - 1, col - 1) == 0.0) r.fail(f, "is zero in the spec: a relative mismatch would leave it zero", &e[i]);
        // Scaled once per listing: twice would be (1 + d)^2, not the mismatch drawn.
        if (std::find(m.entries.begin(), m.entries.end(), std::make_pair(row - 1, col - 1)) != m.entries.end())
          r.fail(f, "A[" + std::to_string(row) + "," + std::to_string(col) + "] is listed twice", &e[i]);
        m.entries.emplace_back(row - 1, col - 1);
      }
    }
    m.name = r.string(t, "name", field + ".name", byParameter ? m.parameter : std::string());
    if (m.name.empty()) r.fail(field + ".name", "missing (entries need a name for the summary)", &items[k]);
    if (m.name.find_first_not_of("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789_") != std::string::npos)
      r.fail(field + ".name", "must be letters, digits and _ (it names a CSV column and a plot)", t.get("name"));
    if (!names.insert(m.name).second) r.fail(field + ".name", "'" + m.name + "' is used twice", &items[k]);
    m.relative = r.distribution(t, field, &items[k]);
    if (m.relative.lo() <= -1.0) r.fail(field, "a relative mismatch must stay above -1 (the value would change sign)", &items[k]);
    m.bins = static_cast<int>(r.integer(t, "bins", field + ".bins", 1, 100, 6));
    m.levels = static_cast<int>(r.integer(t, "levels", field + ".levels", 0, 1000, 0));
    if (m.levels == 1) r.fail(field + ".levels", "must be 0 (none) or at least 2: the ends of the range and the values between", t.get("levels"));
    out.push_back(m);
  }
  return out;
}

}  // namespace

Campaign loadCampaign(const std::string& path, const std::string& gains) {
  const std::string text = readInputFile(path, "campaign file", limits::kMaxSpecBytes);
  const toml::table root = parseTomlText(text, path);
  const Reader r(path);
  r.onlyKeys(root, "", {"spec", "gains", "runs", "seed", "seconds", "backend", "decimation", "x0", "xhat0", "mismatch", "noise", "convergence"});
  Campaign c;
  c.path = path;
  c.sha256 = sha256Hex(text);
  const fs::path dir = fs::path(path).parent_path();
  const auto resolve = [&](const std::string& p) { return fs::path(p).is_absolute() ? p : (dir / p).lexically_normal().string(); };
  c.specPath = resolve(r.string(root, "spec", "spec"));
  if (gains.empty() && root.get("gains") == nullptr) r.fail("gains", "missing (or give --gains on the command line)");
  c.gainsPath = gains.empty() ? resolve(r.string(root, "gains", "gains")) : gains;
  c.runs = r.integer(root, "runs", "runs", 1, 100000000);
  c.seed = static_cast<std::uint64_t>(r.integer(root, "seed", "seed", 0, std::numeric_limits<long>::max()));
  if (const toml::node* s = root.get("seconds")) {
    c.seconds = r.number(*s, "seconds");
    if (!(c.seconds > 0.0 && c.seconds <= 3600.0)) r.fail("seconds", "must be in (0, 3600] simulated seconds", s);
  }
  c.backend = r.string(root, "backend", "backend", std::string("double"));
  if (c.backend != "double" && c.backend != "float" && c.backend != "fixed" && c.backend != "simavr")
    r.fail("backend", "'" + c.backend + "' is not one of: double, float, fixed, simavr", root.get("backend"));
  if (root.get("decimation") != nullptr && c.backend != "simavr")
    r.fail("decimation", "only the simavr backend streams samples (the host backends see every step)", root.get("decimation"));
  c.decimation = static_cast<int>(r.integer(root, "decimation", "decimation", 1, 1000, 2));

  const Spec spec = loadSpec(c.specPath);
  // A record is of these three files: the same campaign with other gains is another one.
  const std::string gainsText = readInputFile(c.gainsPath, "gains file");
  c.sha256 = sha256Hex(text + "\n# spec\n" + readInputFile(c.specPath, "spec file") + "\n# gains\n" + gainsText);
  // A run is llround(seconds * rate) steps: none is no run at all.
  if (std::llround(c.seconds * spec.firmware.rateHz) < 1)
    r.fail("seconds", shown(c.seconds) + " s holds no loop step at the spec's rate " + shown(spec.firmware.rateHz) + " Hz",
           root.get("seconds"));
  if (spec.firmware.integrator != "euler")
    r.fail("spec", c.specPath + " integrates with " + spec.firmware.integrator + "; a campaign's plant step is Euler, as the firmware's");
  c.x0 = readStart(r, root, "x0", spec.n());
  c.xhat0 = readStart(r, root, "xhat0", spec.n());
  c.mismatch = readMismatch(r, root, spec);

  c.scenarios = {spec.firmware.scenario};
  if (const toml::table* noise = r.table(root, "noise", "noise")) {
    r.onlyKeys(*noise, "noise", {"scenarios", "amplitude"});
    if (const toml::node* s = noise->get("scenarios")) {
      const toml::array& list = r.array(*s, "noise.scenarios");
      if (list.empty()) r.fail("noise.scenarios", "must name at least one scenario", s);
      c.scenarios.clear();
      for (std::size_t i = 0; i < list.size(); ++i) {
        const auto* name = list[i].as_string();
        const std::string f = "noise.scenarios[" + std::to_string(i + 1) + "]";
        if (name == nullptr) r.fail(f, "must be a string", &list[i]);
        try {
          noiseScenarioIndex(name->get());
        } catch (const InputError& e) {
          r.fail(f, e.reason(), &list[i]);
        }
        if (std::find(c.scenarios.begin(), c.scenarios.end(), name->get()) != c.scenarios.end())
          r.fail(f, "'" + name->get() + "' is listed twice", &list[i]);
        c.scenarios.push_back(name->get());
      }
    }
    if (const toml::table* a = r.table(*noise, "amplitude", "noise.amplitude")) {
      r.onlyKeys(*a, "noise.amplitude", {"uniform", "normal"});
      c.amplitude = r.distribution(*a, "noise.amplitude", noise->get("amplitude"));
      if (c.amplitude->lo() < 0.0) r.fail("noise.amplitude", "the factor on the scenario's amplitude must not go below 0", noise->get("amplitude"));
    }
  }
  // The fixed step's output formats leave room for the table's largest amplitude only.
  const bool fixedStep = c.backend == "fixed" || (c.backend == "simavr" && spec.firmware.arithmetic == "fixed");
  if (fixedStep && c.amplitude) {
    double largest = 0.0, chosen = 0.0;
    for (const NoiseScenario& s : noiseScenarios()) {
      largest = std::max(largest, s.amplitude);
      if (std::find(c.scenarios.begin(), c.scenarios.end(), s.name) != c.scenarios.end()) chosen = std::max(chosen, s.amplitude);
    }
    if (c.amplitude->kind != Distribution::Kind::Uniform || c.amplitude->hi() * chosen > largest)
      r.fail("noise.amplitude", "the fixed backend's formats hold amplitudes up to " + std::to_string(largest) +
                                    ": give a uniform factor whose top times the scenarios' amplitude stays below it", root.at_path("noise.amplitude").node());
  }
  if (const toml::table* conv = r.table(root, "convergence", "convergence")) {
    r.onlyKeys(*conv, "convergence", {"band", "start_bins"});
    if (const toml::node* b = conv->get("band")) {
      c.band = r.number(*b, "convergence.band");
      if (!(c.band > 0.0 && c.band < 1.0)) r.fail("convergence.band", "must be in (0, 1): a fraction of |x(0)|", b);
    }
    c.startBins = static_cast<int>(r.integer(*conv, "start_bins", "convergence.start_bins", 1, 100, 5));
  }
  return c;
}

}  // namespace obsctl::campaign
