// A JSON document from the text of a file the user gave: bad syntax, and a number past
// the double range (1e400), are bad input naming the file.
#pragma once

#include <nlohmann/json.hpp>

#include <string>

namespace obsctl::io {

nlohmann::json parseJsonText(const std::string& text, const std::string& path);

}  // namespace obsctl::io
