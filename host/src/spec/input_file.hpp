// Reading a file the user gave: within a size limit, and any failure bad input, one line
// naming the file ("cannot read the <what>", or the limit it is over).
#pragma once

#include <cstddef>
#include <string>

#include "spec/limits.hpp"

namespace obsctl {

std::string readInputFile(const std::string& path, const std::string& what, std::size_t maxBytes = limits::kMaxSpecBytes);

}  // namespace obsctl
