// A TOML document from its text, a syntax error reported as bad input at its line and
// column (file:line:col: malformed TOML: ...). Shared by the spec, its --set edits and
// campaign files.
#pragma once

#include <toml++/toml.h>

#include <string>

namespace obsctl {

toml::table parseTomlText(const std::string& text, const std::string& path);

}  // namespace obsctl
