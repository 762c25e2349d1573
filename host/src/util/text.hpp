// Small text helpers shared across modules.
#pragma once

#include <string>
#include <vector>

namespace obsctl {

// The whitespace-separated words of s.
std::vector<std::string> splitWords(const std::string& s);

// A number as messages and reports give it: six significant digits.
std::string shortNumber(double v);

}  // namespace obsctl
