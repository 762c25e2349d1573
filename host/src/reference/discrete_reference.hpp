// The discrete reference: the firmware's loop (common/loop) compiled for the spec and
// gains given, in float (bit for bit the chip's arithmetic, table sin included) or double,
// and run on the host. Built as a code generator would: obsctl_gains.h from
// io::gainsHeader, the embedded loop sources and driver, the host C compiler into a
// private temporary folder, then dlopen. The folder is gone when the constructor returns.
#pragma once

#include <Eigen/Dense>
#include <cstdint>
#include <memory>
#include <string>

#include "spec/spec.hpp"
#include "trajectory/trajectory.hpp"

namespace obsctl::reference {

enum class Precision { Float, Double };

class SharedLibrary;

class DiscreteReference {
 public:
  // compiler: see compilerCommand() (empty: $OBSCTL_CC, else cc). Throws CompileError
  // when the compiler fails, std::runtime_error when the library does not load.
  DiscreteReference(const Spec& spec, const Eigen::MatrixXd& K, const Eigen::MatrixXd& L, Precision precision,
                    const std::string& compiler = {});
  ~DiscreteReference();
  DiscreteReference(const DiscreteReference&) = delete;
  DiscreteReference& operator=(const DiscreteReference&) = delete;

  // Steps 0 .. steps-1 of scenario s (OBSCTL_SCENARIO_* index) from x0, xhat0, every step
  // k with k % decimation == 0 as a row (seq = row index, t = k / rate, counters 0).
  trajectory::Trajectory run(int scenario, std::uint32_t steps, std::uint32_t decimation) const;

  int n() const { return n_; }
  int m() const { return m_; }
  int p() const { return p_; }
  double rateHz() const { return rate_; }
  // An entry point of the compiled driver (hil_halves.hpp uses the HIL ones); throws
  // std::runtime_error when it is missing.
  void* symbol(const char* name) const;

 private:
  using RowFn = void (*)(void*, std::uint32_t, const double*);
  using RunFn = std::int32_t (*)(std::uint8_t, std::uint32_t, std::uint32_t, RowFn, void*);
  std::unique_ptr<SharedLibrary> library_;
  RunFn run_ = nullptr;
  int n_, m_, p_;
  double rate_;
};

}  // namespace obsctl::reference
