#include "sweep/progress.hpp"

#include <iomanip>
#include <sstream>
#include <utility>

namespace obsctl::sweep {

ProgressBar::ProgressBar(std::ostream& out, std::string parameter, bool interactive)
    : out_(out), parameter_(std::move(parameter)), interactive_(interactive) {}

ProgressBar::~ProgressBar() {
  if (interactive_ && drawn_) out_ << "\n" << std::flush;
}

void ProgressBar::update(std::size_t done, std::size_t total, double value, double elapsed) {
  constexpr std::size_t width = 24;
  const std::size_t filled = total == 0 ? width : done * width / total;
  std::ostringstream line;
  line << "[" << std::string(filled, '#') << std::string(width - filled, '.') << "] " << done << "/" << total;
  if (done < total) line << "  " << parameter_ << " = " << value;
  else line << "  done";
  line << "  " << std::fixed << std::setprecision(1) << elapsed << " s";
  out_ << (interactive_ ? "\r" : "") << line.str() << (interactive_ ? "\033[K" : "\n") << std::flush;
  drawn_ = true;
}

}  // namespace obsctl::sweep
