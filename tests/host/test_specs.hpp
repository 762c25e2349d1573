// Small specs for tests, built from the robot's text with one field changed.
#pragma once

#include <string>

namespace obsctl::test {

inline std::string robotSpecText() {
  return R"spec(name = "robot"
[parameters]
gamma = 3.33
[plant]
A = [[-10.0, 1.0, 0.0, 0.0], [-48.6, -1.26, 48.6, 0.0], [0.0, 0.0, -22.0, 1.0], [1.95, 0.0, -19.5, -6.0]]
B = [[0.0], [1.0], [0.0], [0.5]]
f = ["0", "0", "0", "gamma*sin(x3)"]
g = ["x1", "sin(2*x2)"]
[design]
Q = 0.001
R = [[0.01]]
S = [[0.1], [0.1], [0.1], [0.1]]
x0 = [0.5, 0.5, 0.5, 0.5]
xhat0 = [-0.5, -0.5, -0.5, -0.5]
K_max = 100.0
L_max = 200.0
)spec";
}

// Replaces the first occurrence of `from` (which must exist) in the robot spec.
inline std::string robotWith(const std::string& from, const std::string& to) {
  std::string s = robotSpecText();
  const auto at = s.find(from);
  if (at == std::string::npos) return "MISSING PATTERN " + from;
  return s.replace(at, from.size(), to);
}

}  // namespace obsctl::test
