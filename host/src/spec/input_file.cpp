#include "spec/input_file.hpp"

#include <stdexcept>

#include "spec/input_error.hpp"
#include "spec/toml_text.hpp"
#include "util/atomic_file.hpp"

namespace obsctl {

std::string readInputFile(const std::string& path, const std::string& what, std::size_t maxBytes) {
  try {
    return readFile(path, maxBytes);
  } catch (const FileTooLarge& e) {
    throw InputError(path, "", e.what());
  } catch (const std::runtime_error&) {
    throw InputError(path, "", "cannot read the " + what);
  }
}

toml::table parseTomlText(const std::string& text, const std::string& path) {
  try {
    return toml::parse(text, path);
  } catch (const toml::parse_error& e) {
    const auto& where = e.source().begin;
    throw InputError(path + ":" + std::to_string(where.line) + ":" + std::to_string(where.column), "",
                     "malformed TOML: " + std::string(e.description()));
  }
}

}  // namespace obsctl
