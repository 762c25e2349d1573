// A progress bar on stderr: redrawn in place on a terminal, one line per update otherwise
// (so logs stay readable).
#pragma once

#include <cstddef>
#include <ostream>
#include <string>

namespace obsctl::sweep {

class ProgressBar {
 public:
  ProgressBar(std::ostream& out, std::string parameter, bool interactive);
  ProgressBar(const ProgressBar&) = delete;
  ProgressBar& operator=(const ProgressBar&) = delete;
  ~ProgressBar();  // ends a redrawn line

  void update(std::size_t done, std::size_t total, double value, double elapsedSeconds);

 private:
  std::ostream& out_;
  std::string parameter_;
  bool interactive_;
  bool drawn_ = false;
};

}  // namespace obsctl::sweep
