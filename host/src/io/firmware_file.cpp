#include "io/firmware_file.hpp"

#include <nlohmann/json.hpp>

#include <cmath>
#include <filesystem>
#include <stdexcept>

#include "io/json_text.hpp"
#include "spec/input_error.hpp"
#include "spec/input_file.hpp"
#include "spec/limits.hpp"

namespace obsctl::io {
namespace {

using nlohmann::json;

constexpr int kFormatVersion = 1;

json format(const NumberFormat& f) {
  if (!f.fixed) return {{"number", "float"}};
  return {{"number", "fixed"}, {"frac", f.frac}};
}

// Field by field, each failure one line naming the file and the field.
class Reader {
 public:
  explicit Reader(std::string path) : path_(std::move(path)) {}

  [[noreturn]] void fail(const std::string& field, const std::string& reason) const { throw InputError(path_, field, reason); }

  const json& at(const json& obj, const std::string& key, const std::string& field) const {
    if (!obj.is_object() || !obj.contains(key)) fail(field, "missing");
    return obj.at(key);
  }
  std::string text(const json& obj, const std::string& key, const std::string& field) const {
    const json& v = at(obj, key, field);
    if (!v.is_string()) fail(field, "must be a string");
    return v.get<std::string>();
  }
  double number(const json& v, const std::string& field) const {
    if (!v.is_number()) fail(field, "must be a number");
    const double d = v.get<double>();
    if (!std::isfinite(d) || std::fabs(d) > limits::kMaxMagnitude) fail(field, "must be finite and at most 1e9 in magnitude");
    return d;
  }
  double number(const json& obj, const std::string& key, const std::string& field) const { return number(at(obj, key, field), field); }
  long integer(const json& obj, const std::string& key, const std::string& field, long lo, long hi) const {
    const json& v = at(obj, key, field);
    if (!v.is_number_integer()) fail(field, "must be an integer");
    const auto i = v.get<long long>();
    if (i < lo || i > hi) fail(field, "must be in " + std::to_string(lo) + ".." + std::to_string(hi));
    return static_cast<long>(i);
  }
  bool boolean(const json& obj, const std::string& key, const std::string& field) const {
    const json& v = at(obj, key, field);
    if (!v.is_boolean()) fail(field, "must be true or false");
    return v.get<bool>();
  }
  const json& array(const json& obj, const std::string& key, const std::string& field, std::size_t size) const {
    const json& v = at(obj, key, field);
    if (!v.is_array()) fail(field, "must be an array");
    if (size != kAnySize && v.size() != size) fail(field, "must have " + std::to_string(size) + " entries");
    return v;
  }
  std::vector<double> numbers(const json& obj, const std::string& key, const std::string& field, std::size_t size) const {
    std::vector<double> out;
    const json& v = array(obj, key, field, size);
    for (std::size_t i = 0; i < v.size(); ++i) out.push_back(number(v[i], field + "[" + std::to_string(i + 1) + "]"));
    return out;
  }
  NumberFormat numberFormat(const json& v, const std::string& field) const {
    NumberFormat f;
    const std::string kind = text(v, "number", field + ".number");
    if (kind == "fixed") {
      f.fixed = true;
      f.frac = static_cast<int>(integer(v, "frac", field + ".frac", -31, 62));
    } else if (kind != "float") {
      fail(field + ".number", "'" + kind + "' is not float or fixed");
    }
    return f;
  }

  static constexpr std::size_t kAnySize = static_cast<std::size_t>(-1);

 private:
  std::string path_;
};

}  // namespace

double NumberFormat::value(std::int32_t raw) const {
  return fixed ? std::ldexp(static_cast<double>(raw), -frac) : static_cast<double>(raw);
}

const StreamedSignal& FirmwareFile::signal(const std::string& name) const {
  for (const StreamedSignal& s : signals)
    if (s.name == name) return s;
  throw std::out_of_range("firmware.json: no streamed signal " + name);
}

std::string firmwareJson(const FirmwareFile& f) {
  json doc;
  doc["format"] = "obsctl-firmware";
  doc["format_version"] = kFormatVersion;
  doc["generator"] = f.generator;
  doc["spec"] = {{"name", f.specName}, {"sha256", f.specSha256}};
  doc["header_sha256"] = f.headerSha256;
  doc["dimensions"] = {{"n", f.n}, {"m", f.m}, {"p", f.p}};
  doc["rate_hz"] = f.rateHz;
  doc["integrator"] = f.integrator;
  doc["arithmetic"] = f.arithmetic;
  doc["fixed_available"] = f.fixedAvailable;
  doc["baud"] = f.baud;
  doc["decimation"] = f.decimation;
  doc["scenario"] = f.scenario;
  json scenarios = json::array();
  for (const FirmwareScenario& s : f.scenarios)
    scenarios.push_back({{"name", s.name}, {"index", s.index}, {"amplitude", s.amplitude}, {"on_f", s.onF}, {"f0_hz", s.f0},
                         {"f1_hz", s.f1}, {"sweep_seconds", s.sweepSeconds}, {"applied", s.applied}});
  doc["scenarios"] = scenarios;
  json pwm = json::array();
  for (const PwmChannel& c : f.pwm) pwm.push_back({{"pin", c.pin}, {"signal", c.signal}, {"at_duty_0", c.min}, {"at_duty_255", c.max}});
  doc["pwm"] = pwm;
  doc["x0"] = f.x0;
  doc["xhat0"] = f.xhat0;
  json signals = json::array();
  for (const StreamedSignal& s : f.signals) {
    json one = format(s.format);
    one["name"] = s.name;
    signals.push_back(one);
  }
  doc["signals"] = signals;
  if (f.truePlant) doc["plant_true"] = {{"A", f.truePlant->A}, {"parameters", f.truePlant->parameters}};
  doc["caveats"] = f.caveats;
  return doc.dump(2) + "\n";
}

FirmwareFile readFirmwareFile(const std::string& path) {
  const std::string text = readInputFile(path, "firmware description");
  const json doc = parseJsonText(text, path);
  const Reader r(path);
  if (!doc.is_object() || !doc.contains("format") || doc["format"] != "obsctl-firmware")
    r.fail("format", "missing or not \"obsctl-firmware\": not a firmware.json");
  if (r.integer(doc, "format_version", "format_version", 0, 1000) != kFormatVersion)
    r.fail("format_version", "this obsctl reads version " + std::to_string(kFormatVersion));

  FirmwareFile f;
  f.path = path;
  f.generator = r.text(doc, "generator", "generator");
  const json& spec = r.at(doc, "spec", "spec");
  f.specName = r.text(spec, "name", "spec.name");
  f.specSha256 = r.text(spec, "sha256", "spec.sha256");
  f.headerSha256 = r.text(doc, "header_sha256", "header_sha256");
  const json& dims = r.at(doc, "dimensions", "dimensions");
  f.n = static_cast<int>(r.integer(dims, "n", "dimensions.n", 1, 255));
  f.m = static_cast<int>(r.integer(dims, "m", "dimensions.m", 1, 255));
  f.p = static_cast<int>(r.integer(dims, "p", "dimensions.p", 1, 255));
  f.rateHz = r.number(doc, "rate_hz", "rate_hz");
  if (!(f.rateHz >= 1 && f.rateHz <= limits::kMaxRateHz))
    r.fail("rate_hz", "must be in 1.." + std::to_string(static_cast<long>(limits::kMaxRateHz)) + " Hz");
  f.integrator = r.text(doc, "integrator", "integrator");
  f.arithmetic = r.text(doc, "arithmetic", "arithmetic");
  f.fixedAvailable = r.boolean(doc, "fixed_available", "fixed_available");
  f.baud = r.integer(doc, "baud", "baud", 1, static_cast<long>(limits::kMaxBaud));
  f.decimation = static_cast<int>(r.integer(doc, "decimation", "decimation", 1, 65535));
  f.scenario = r.text(doc, "scenario", "scenario");
  const json& scenarios = r.array(doc, "scenarios", "scenarios", Reader::kAnySize);
  for (std::size_t i = 0; i < scenarios.size(); ++i) {
    const std::string field = "scenarios[" + std::to_string(i + 1) + "]";
    const json& s = scenarios[i];
    FirmwareScenario sc;
    sc.name = r.text(s, "name", field + ".name");
    sc.index = static_cast<int>(r.integer(s, "index", field + ".index", 0, 255));
    sc.amplitude = r.number(s, "amplitude", field + ".amplitude");
    sc.onF = r.boolean(s, "on_f", field + ".on_f");
    sc.f0 = r.number(s, "f0_hz", field + ".f0_hz");
    sc.f1 = r.number(s, "f1_hz", field + ".f1_hz");
    sc.sweepSeconds = r.number(s, "sweep_seconds", field + ".sweep_seconds");
    sc.applied = r.text(s, "applied", field + ".applied");
    f.scenarios.push_back(sc);
  }
  const json& pwm = r.array(doc, "pwm", "pwm", Reader::kAnySize);
  for (std::size_t i = 0; i < pwm.size(); ++i) {
    const std::string field = "pwm[" + std::to_string(i + 1) + "]";
    PwmChannel c;
    c.pin = r.text(pwm[i], "pin", field + ".pin");
    c.signal = r.text(pwm[i], "signal", field + ".signal");
    c.min = r.number(pwm[i], "at_duty_0", field + ".at_duty_0");
    c.max = r.number(pwm[i], "at_duty_255", field + ".at_duty_255");
    f.pwm.push_back(c);
  }
  const auto n = static_cast<std::size_t>(f.n);
  f.x0 = r.numbers(doc, "x0", "x0", n);
  f.xhat0 = r.numbers(doc, "xhat0", "xhat0", n);
  const std::size_t streamed = 2 * n + static_cast<std::size_t>(f.m + f.p);
  const json& signals = r.array(doc, "signals", "signals", streamed);
  for (std::size_t i = 0; i < signals.size(); ++i) {
    const std::string field = "signals[" + std::to_string(i + 1) + "]";
    f.signals.push_back({r.text(signals[i], "name", field + ".name"), r.numberFormat(signals[i], field)});
  }
  if (doc.contains("plant_true")) {
    const json& t = doc["plant_true"];
    FirmwareTruePlant tp;
    const json& rows = r.array(t, "A", "plant_true.A", n);
    for (std::size_t i = 0; i < rows.size(); ++i) {
      const std::string field = "plant_true.A[" + std::to_string(i + 1) + "]";
      if (!rows[i].is_array() || rows[i].size() != n) r.fail(field, "must have " + std::to_string(n) + " entries");
      std::vector<double> row;
      for (std::size_t c = 0; c < n; ++c) row.push_back(r.number(rows[i][c], field + "[" + std::to_string(c + 1) + "]"));
      tp.A.push_back(row);
    }
    const json& params = r.at(t, "parameters", "plant_true.parameters");
    if (!params.is_object()) r.fail("plant_true.parameters", "must be an object");
    for (const auto& [name, value] : params.items()) tp.parameters[name] = r.number(value, "plant_true.parameters." + name);
    f.truePlant = tp;
  }
  const json& caveats = r.array(doc, "caveats", "caveats", Reader::kAnySize);
  for (std::size_t i = 0; i < caveats.size(); ++i) {
    if (!caveats[i].is_string()) r.fail("caveats[" + std::to_string(i + 1) + "]", "must be a string");
    f.caveats.push_back(caveats[i].get<std::string>());
  }
  return f;
}

std::optional<std::string> firmwareFileBesideElf(const std::string& elfPath) {
  const auto candidate = std::filesystem::path(elfPath).parent_path() / "gen" / "firmware.json";
  std::error_code ec;
  if (std::filesystem::is_regular_file(candidate, ec)) return candidate.string();
  return std::nullopt;
}

}  // namespace obsctl::io
