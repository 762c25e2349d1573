#include "io/json_text.hpp"

#include "spec/input_error.hpp"

namespace obsctl::io {

nlohmann::json parseJsonText(const std::string& text, const std::string& path) {
  try {
    return nlohmann::json::parse(text);
  } catch (const nlohmann::json::exception& e) {
    // parse_error for bad syntax, out_of_range for a number past the double range.
    throw InputError(path, "", std::string("malformed JSON: ") + e.what());
  }
}

}  // namespace obsctl::io
