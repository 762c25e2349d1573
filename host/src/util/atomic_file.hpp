#pragma once

#include <string>

namespace obsctl {

// Writes the whole content to a temporary file beside the target, then renames it over
// the target, so a failure never leaves a half-written file. Throws std::runtime_error.
void writeFileAtomically(const std::string& path, const std::string& content);

std::string readFile(const std::string& path);  // throws std::runtime_error

}  // namespace obsctl
