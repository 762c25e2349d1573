// `obsctl rate-check GAINS.json`: the firmware build's policy on the loop rate. The build
// runs it on the gains.json that synth wrote beside the header; it passes only when the
// sampled-data certificate holds at the spec's rate_hz (gains.json "sampled"), and
// otherwise names the certified range.
#include <nlohmann/json.hpp>

#include <iostream>

#include "cli/commands.hpp"
#include "cli/exit_codes.hpp"
#include "sampled_check/sampled_check.hpp"
#include "io/json_text.hpp"
#include "spec/input_error.hpp"
#include "spec/input_file.hpp"
#include "util/atomic_file.hpp"

namespace obsctl::cli {

int runRateCheck(const std::string& gainsPath, const CommonOptions&) {
  using nlohmann::json;
  const std::string text = readInputFile(gainsPath, "gains file");
  const json doc = io::parseJsonText(text, gainsPath);
  if (!doc.is_object() || !doc.contains("sampled") || !doc["sampled"].is_object())
    throw InputError(gainsPath, "sampled", "missing: these gains carry no sampled-data verdict (written by obsctl synth)");
  const json& s = doc["sampled"];
  const auto number = [&](const json& j, const char* key) {
    if (!j.contains(key) || !j[key].is_number()) throw InputError(gainsPath, std::string("sampled.") + key, "must be a number");
    return j[key].get<double>();
  };
  // A reason to print: json's value() would throw on a key of another type.
  const auto reason = [&](const json& j, const char* key, const std::string& fallback) {
    return j.contains(key) && j[key].is_string() ? j[key].get<std::string>() : fallback;
  };
  const auto flag = [&](const json& j, const char* key) {
    if (!j.contains(key) || !j[key].is_boolean()) throw InputError(gainsPath, std::string("sampled.") + key, "must be true or false");
    return j[key].get<bool>();
  };
  const double rate = number(s, "rate_hz");
  const std::string where = "firmware.rate_hz = " + sampled::hz(rate);
  if (!flag(s, "covered")) {
    std::cerr << "error: " << where << " is not certified: " << reason(s, "not_covered", "not covered") << "\n";
    return exit_code::notCertified;
  }
  if (!s.contains("certified_rates") || !s["certified_rates"].is_object())
    throw InputError(gainsPath, "sampled.certified_rates", "missing");
  const json& r = s["certified_rates"];
  const bool found = flag(r, "found");
  std::string range;
  if (found) {
    range = "certified rates are every rate >= " + sampled::hz(number(r, "lowest_hz"));
  } else {
    range = "no rate up to " + sampled::hz(number(r, "refused_hz")) + " is certified";
  }
  if (flag(s, "firmware_rate_certified")) {
    std::cout << "rate " << sampled::hz(rate) << ": sampled-data certificate proven (the solve's gains and the header's constants); "
              << range << "\n";
    return exit_code::ok;
  }
  std::cerr << "error: " << where << " is outside the range these gains are certified for: " << range;
  if (found && rate >= number(r, "lowest_hz")) std::cerr << ", but the certificate with the header's constants at this rate failed";
  std::cerr << " (sampled-data certificate, " << gainsPath << "; refused: " << reason(r, "refusal", "") << ")\n";
  return exit_code::notCertified;
}

}  // namespace obsctl::cli
