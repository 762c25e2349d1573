#include "demo/plots.hpp"

#include "util/atomic_file.hpp"

namespace obsctl::demo {

std::string stateUnit(int i) { return i % 2 == 1 ? "rad" : "rad/s"; }

namespace {

// A gnuplot single-quoted string: '' for a quote, and no line break (which would end the
// string and start a command).
std::string quoted(const std::string& s) {
  std::string out = "'";
  for (char c : s) {
    if (c == '\'') out += "''";
    else if (static_cast<unsigned char>(c) < 0x20 || c == 0x7f) out += ' ';
    else out += c;
  }
  return out + "'";
}

std::string preamble(const Gnuplot& g, const std::string& png, const std::string& what) {
  return "# obsctl demo: " + what + "\n" +
         "# Written by obsctl demo; run in this folder: gnuplot -e \"set output '" + png + "'\" " +
         png.substr(0, png.size() - 4) + ".gp\n" + "set terminal " + g.terminal +
         " size 1000,560 noenhanced\n"
         "set datafile separator ','\n"
         "set grid\n"
         "set key top right box opaque\n"
         "set xlabel 'time t [s]'\n";
}

std::string column(const std::string& name) { return "(column(" + std::string("\"") + name + "\"))"; }

std::string statePlot(const Gnuplot& g, const PlotInput& in, int i) {
  const std::string x = "x" + std::to_string(i), xhat = "xhat" + std::to_string(i);
  std::string s = preamble(g, x + ".png", "scenario " + in.scenario + ", " + x + " and its estimate " + xhat);
  s += "set title " + quoted(in.specName + ", scenario " + in.scenario + ": state " + x + " and observer estimate " + xhat +
                             " (firmware under simavr)") + "\n";
  s += "set ylabel " + quoted(x + ", " + xhat + " [" + stateUnit(i) + "]") + "\n";
  s += "plot 'firmware.csv' using " + column("t") + ":" + column(x) + " with lines lw 2 lc rgb '#1f77b4' title " +
       quoted(x + " (plant)") + ", \\\n";
  s += "     'firmware.csv' using " + column("t") + ":" + column(xhat) + " with lines lw 1.5 dt 2 lc rgb '#d62728' title " +
       quoted(xhat + " (observer)") + "\n";
  return s;
}

std::string pinsPlot(const Gnuplot& g, const PlotInput& in) {
  std::string s = preamble(g, "pwm.png", "scenario " + in.scenario + ", PWM pins through the RC filter");
  s += "set title " + quoted(in.specName + ", scenario " + in.scenario +
                             ": PWM outputs through the RC filter (3.9 kOhm, 33 uF), firmware under simavr") + "\n";
  s += "set ylabel 'RC filter output [V]'\n";
  s += "plot";
  for (std::size_t k = 0; k < in.pins.size(); ++k) {
    const auto& [pin, label] = in.pins[k];
    s += (k == 0 ? " " : ", \\\n     ");
    s += "'pins.csv' using " + column("t") + ":" + column(label + "_v") + " with lines lw 1.5 title " +
         quoted(pin == label ? pin : pin + " (" + label + ")");
  }
  return s + "\n";
}

}  // namespace

std::vector<std::string> writePlots(const Gnuplot& gnuplot, const PlotInput& input) {
  std::vector<std::pair<std::string, std::string>> plots;  // (name, script)
  for (int i = 1; i <= input.n; ++i) plots.emplace_back("x" + std::to_string(i), statePlot(gnuplot, input, i));
  if (!input.pins.empty()) plots.emplace_back("pwm", pinsPlot(gnuplot, input));
  std::vector<std::string> pngs;
  for (const auto& [name, script] : plots) {
    writeFileAtomically(input.dir + "/" + name + ".gp", script);
    runGnuplot(gnuplot, input.dir, name + ".gp", name + ".png");
    pngs.push_back(name + ".png");
  }
  return pngs;
}

}  // namespace obsctl::demo
