#include "run/gains_header.hpp"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <regex>
#include <sstream>

#include "spec/input_error.hpp"
#include "spec/limits.hpp"
#include "util/atomic_file.hpp"

namespace obsctl::run {

namespace {

std::string signalName(const std::string& kind, int index) {
  static const std::map<std::string, std::string> prefix{{"X", "x"}, {"XHAT", "xhat"}, {"U", "u"}, {"Y", "y"}};
  return prefix.at(kind) + std::to_string(index + 1);  // the CSV counts from 1, the header from 0
}

double parseFloat(const GainsHeader& h, const std::string& text) {
  std::string t = text;
  if (!t.empty() && (t.back() == 'f' || t.back() == 'F')) t.pop_back();
  char* end = nullptr;
  const double v = std::strtod(t.c_str(), &end);
  if (t.empty() || *end != '\0') throw InputError(h.path, "OBSCTL_PWM_CHANNELS", "not a number: '" + text + "'");
  if (!std::isfinite(v)) throw InputError(h.path, "OBSCTL_PWM_CHANNELS", "not finite: '" + text + "'");
  return v;
}

}  // namespace

std::optional<long> GainsHeader::integer(const std::string& name) const {
  const auto it = defines.find(name);
  if (it == defines.end()) return std::nullopt;
  std::string t = it->second;
  while (!t.empty() && (t.back() == 'u' || t.back() == 'U' || t.back() == 'l' || t.back() == 'L')) t.pop_back();
  char* end = nullptr;
  errno = 0;
  const long v = std::strtol(t.c_str(), &end, 0);
  if (t.empty() || *end != '\0') throw InputError(path, name, "not an integer: '" + it->second + "'");
  if (errno == ERANGE) throw InputError(path, name, "out of range: '" + it->second + "'");
  return v;
}

GainsHeader readGainsHeader(const std::string& path) {
  GainsHeader h;
  h.path = path;
  std::string text;
  try {
    text = readFile(path, limits::kMaxSpecBytes);
  } catch (const FileTooLarge& e) {
    throw InputError(path, "", e.what());
  } catch (const std::runtime_error&) {
    throw InputError(path, "", "cannot read the generated header");
  }
  static const std::regex define(R"(^#define\s+(OBSCTL_\w+)\s+(.*?)\s*$)");
  // std::regex recurses once per character it matches: a line longer than any define this
  // reads is skipped rather than matched.
  constexpr std::size_t kLongestDefine = 4096;
  std::istringstream in(text);
  std::string line;
  while (std::getline(in, line)) {
    if (line.size() > kLongestDefine || line.rfind("#define", 0) != 0) continue;
    std::smatch m;
    if (std::regex_match(line, m, define)) h.defines[m[1]] = m[2];
  }
  if (!h.defines.count("OBSCTL_N")) throw InputError(path, "OBSCTL_N", "missing: not an obsctl_gains.h");

  const auto channels = h.defines.find("OBSCTL_PWM_CHANNELS");
  if (channels != h.defines.end()) {
    static const std::regex entry(
        R"(\{\s*OBSCTL_PIN_(\w+)\s*,\s*OBSCTL_SIGNAL_(XHAT|X|U|Y)\s*,\s*(\d+)\s*,\s*([^,}]+?)\s*,\s*([^,}]+?)\s*\})");
    const std::string& list = channels->second;
    for (auto it = std::sregex_iterator(list.begin(), list.end(), entry); it != std::sregex_iterator(); ++it) {
      const auto& m = *it;
      if (m[3].length() > 4) throw InputError(path, "OBSCTL_PWM_CHANNELS", "signal index out of range: " + m[3].str());
      h.pwm.push_back({m[1], signalName(m[2], std::stoi(m[3])), parseFloat(h, m[4]), parseFloat(h, m[5])});
    }
    const auto count = h.integer("OBSCTL_PWM_COUNT");
    if (count && *count != static_cast<long>(h.pwm.size()))
      throw InputError(path, "OBSCTL_PWM_CHANNELS",
                       "lists " + std::to_string(h.pwm.size()) + " channels, OBSCTL_PWM_COUNT says " +
                           std::to_string(*count));
  }
  return h;
}

std::optional<std::string> headerBesideElf(const std::string& elfPath) {
  const auto candidate = std::filesystem::path(elfPath).parent_path() / "gen" / "obsctl_gains.h";
  std::error_code ec;
  if (std::filesystem::is_regular_file(candidate, ec)) return candidate.string();
  return std::nullopt;
}

}  // namespace obsctl::run
