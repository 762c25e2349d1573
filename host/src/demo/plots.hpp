// The main job's figures for one scenario folder (firmware.csv, pins.csv): each state x_i
// against its estimate xhat_i (the paper's Figs. 1-3 are sine140 -> x1, sine240 -> x3,
// sweep -> x2), and the PWM pins' RC filter voltages. Each PNG has its gnuplot script beside
// it (x1.gp -> x1.png; deterministic, no timestamps, data files named relatively).
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "demo/gnuplot.hpp"

namespace obsctl::demo {

struct PlotInput {
  std::string dir;       // the scenario folder
  std::string specName;  // "flexible_joint"
  std::string scenario;  // "sine140"
  int n = 0;             // states
  std::vector<std::pair<std::string, std::string>> pins;  // (pin, label) as in pins.csv
};

// The PNG file names written in dir, in order. Throws PlotError, std::runtime_error.
std::vector<std::string> writePlots(const Gnuplot& gnuplot, const PlotInput& input);

// The unit of state i (1-based): the robot's states are angles at odd indices and their
// rates at even ones.
std::string stateUnit(int i);

}  // namespace obsctl::demo
