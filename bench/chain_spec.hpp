// A chain of N flexible-joint robots, each link coupled by a spring to the next motor:
// 4N states, N inputs, 2N linear outputs (y = [x1; x2] per robot, as in Table I) and
// N varying Jacobian entries (gamma cos(x3) per robot), so step 2 has 4^N vertices. With
// nonlinear = k < N, only the first k robots have the sin term (q = k at n = 4N), which
// separates the growth in q from the growth in n.
#pragma once

#include <sstream>
#include <string>

namespace obsctl::bench {

inline std::string chainSpec(int robots, double coupling = 0.5, int nonlinear = -1) {
  if (nonlinear < 0) nonlinear = robots;
  const int n = 4 * robots;
  std::ostringstream s;
  s << "name = \"chain" << robots << "\"\n[parameters]\ngamma = 3.33\n[plant]\nA = [";
  const double robot[4][4] = {{-10, 1, 0, 0}, {-48.6, -1.26, 48.6, 0}, {0, 0, -22, 1}, {1.95, 0, -19.5, -6}};
  for (int r = 0; r < n; ++r) {
    s << (r ? ", [" : "[");
    for (int c = 0; c < n; ++c) {
      double v = (r / 4 == c / 4) ? robot[r % 4][c % 4] : 0.0;
      // the link angle of robot k pulls on the motor speed of robot k+1
      if (r % 4 == 1 && c == r - 4 + 2 && r >= 4) v = coupling;
      s << (c ? ", " : "") << v;
    }
    s << "]";
  }
  s << "]\nB = [";
  for (int r = 0; r < n; ++r) {
    s << (r ? ", [" : "[");
    for (int k = 0; k < robots; ++k) s << (k ? ", " : "") << (r / 4 == k ? (r % 4 == 1 ? 1.0 : r % 4 == 3 ? 0.5 : 0.0) : 0.0);
    s << "]";
  }
  s << "]\nf = [";
  for (int r = 0; r < n; ++r) s << (r ? ", " : "") << (r % 4 == 3 && r / 4 < nonlinear ? "\"gamma*sin(x" + std::to_string(r) + ")\"" : std::string("\"0\""));
  s << "]\ng = [";
  for (int k = 0; k < robots; ++k) s << (k ? ", " : "") << "\"x" << 4 * k + 1 << "\", \"x" << 4 * k + 2 << "\"";
  s << "]\n[design]\nQ = 0.001\nR = 0.01\nx0 = [";
  for (int r = 0; r < n; ++r) s << (r ? ", " : "") << 0.5;
  s << "]\nxhat0 = [";
  for (int r = 0; r < n; ++r) s << (r ? ", " : "") << -0.5;
  s << "]\nK_max = 100.0\nL_max = 200.0\n";
  return s.str();
}

}  // namespace obsctl::bench
