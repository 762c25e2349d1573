#pragma once

#include <string>

namespace obsctl {

// Lower-case hex SHA-256 of the bytes (nettle).
std::string sha256Hex(const std::string& bytes);

}  // namespace obsctl
