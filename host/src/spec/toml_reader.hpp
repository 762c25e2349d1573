// What every reader of an obsctl TOML file (parsed with spec/toml_text.hpp's parseTomlText) (the spec, a campaign file) does alike: a
// failure is one line naming the file (with line and column where the node has them), the
// field and the reason; a key the schema does not know is refused, so a typo is not
// silently ignored.
#pragma once

#include <toml++/toml.h>

#include <set>
#include <string>
#include <utility>

#include "spec/input_error.hpp"

namespace obsctl {

class TomlReader {
 public:
  explicit TomlReader(std::string path) : path_(std::move(path)) {}

  [[noreturn]] void fail(const std::string& field, const std::string& reason, const toml::node* at = nullptr) const {
    std::string where = path_;
    if (at != nullptr && at->source().begin.line > 0)
      where += ":" + std::to_string(at->source().begin.line) + ":" + std::to_string(at->source().begin.column);
    throw InputError(where, field, reason);
  }

  void onlyKeys(const toml::table& table, const std::string& field, const std::set<std::string>& known) const {
    for (const auto& [key, node] : table) {
      const std::string name(key.str());
      if (known.count(name) == 0) fail(field.empty() ? name : field + "." + name, "unknown key", &node);
    }
  }

  const toml::array& array(const toml::node& node, const std::string& field) const {
    if (!node.is_array()) fail(field, "must be an array", &node);
    return *node.as_array();
  }

 private:
  std::string path_;
};

}  // namespace obsctl
