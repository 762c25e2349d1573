// Helpers shared by the solver tests: LMI blocks from dense matrices, capturing a file
// descriptor, a scratch directory.
#pragma once

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include <unistd.h>

#include "solver/sdp.hpp"

namespace obsctl::solver::test {

// The block constant + sum of y[var] * coefficient, its size the constant's.
inline LmiBlock makeBlock(const Eigen::MatrixXd& constant,
                          const std::vector<std::pair<int, Eigen::MatrixXd>>& coefficients) {
  LmiBlock block;
  block.size = static_cast<int>(constant.rows());
  block.constant = constant;
  for (const auto& [var, m] : coefficients) block.coefficients.emplace_back(var, m.sparseView());
  return block;
}

inline Eigen::MatrixXd scalar(double v) { return Eigen::MatrixXd::Constant(1, 1, v); }

// Redirects fd (1 or 2) into a temporary file until text() is called; output written at the
// descriptor level (by a child process too) is caught, not only std::cout.
class FdCapture {
 public:
  explicit FdCapture(int fd) : fd_(fd) {
    std::fflush(nullptr);
    char name[] = "/tmp/obsctl-capture-XXXXXX";
    file_ = ::mkstemp(name);
    if (file_ < 0) throw std::runtime_error("mkstemp");
    path_ = name;
    saved_ = ::dup(fd_);
    ::dup2(file_, fd_);
  }
  FdCapture(const FdCapture&) = delete;
  FdCapture& operator=(const FdCapture&) = delete;
  ~FdCapture() {
    restore();
    std::remove(path_.c_str());
  }

  std::string text() {
    restore();
    std::ifstream in(path_, std::ios::binary);
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
  }

 private:
  void restore() {
    if (saved_ < 0) return;
    std::fflush(nullptr);
    ::dup2(saved_, fd_);
    ::close(saved_);
    ::close(file_);
    saved_ = -1;
  }
  int fd_;
  int file_ = -1;
  int saved_ = -1;
  std::string path_;
};

class ScratchDir {
 public:
  ScratchDir() {
    char name[] = "/tmp/obsctl-solver-test-XXXXXX";
    if (::mkdtemp(name) == nullptr) throw std::runtime_error("mkdtemp");
    path_ = name;
  }
  ScratchDir(const ScratchDir&) = delete;
  ScratchDir& operator=(const ScratchDir&) = delete;
  ~ScratchDir() {
    std::error_code ignored;
    std::filesystem::remove_all(path_, ignored);
  }
  const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path path_;
};

}  // namespace obsctl::solver::test
