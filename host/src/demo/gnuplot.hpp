// gnuplot as a child process: found on PATH, run in the folder of its script so the script
// names its data files relatively. The PNG is written to a temporary name and renamed into
// place only when gnuplot succeeded and wrote something.
#pragma once

#include <optional>
#include <stdexcept>
#include <string>

namespace obsctl::demo {

class PlotError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct Gnuplot {
  std::string program;   // absolute path
  std::string terminal;  // "pngcairo" when this gnuplot has it, else "png"
};

// nullopt when no gnuplot is on PATH.
std::optional<Gnuplot> findGnuplot();

// Runs `gnuplot -e "set output '<tmp>'" <script>` in dir and renames <tmp> to dir/png.
// Throws PlotError when gnuplot fails or writes an empty file.
void runGnuplot(const Gnuplot& gnuplot, const std::string& dir, const std::string& script, const std::string& png);

}  // namespace obsctl::demo
