#pragma once

#include "symbolic/expression.hpp"

namespace obsctl::symbolic::test {

// The robot example's shape: four states, one input, one named parameter.
inline SymbolTable robotTable() { return {{"x1", "x2", "x3", "x4", "u1"}, {{"gamma", 3.33}, {"k", -0.25}}}; }

inline Expression parse(const std::string& text) { return Expression::parse(text, robotTable()); }

}  // namespace obsctl::symbolic::test
