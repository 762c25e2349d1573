// The discrete reference: the firmware's loop (common/loop) compiled for the spec and
// gains given, in float (bit for bit the chip's arithmetic, table sin included) or double,
// and run on the host. Built as a code generator would: obsctl_gains.h from
// codegen::gainsHeader, the embedded loop sources and driver, the host C compiler into a
// private temporary folder, then dlopen. The folder is gone when the constructor returns.
#pragma once

#include <Eigen/Dense>
#include <cstdint>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "spec/spec.hpp"
#include "trajectory/trajectory.hpp"

namespace obsctl::reference {

// Float and Double run the float step (common/loop/obsctl_loop.c); Fixed runs the
// fixed-point step (obsctl_loop_fixed.c) with formats sized from a Double run of every
// scenario (loopPeaks), bit for bit the chip's integer arithmetic.
enum class Precision { Float, Double, Fixed };

class SharedLibrary;

// What a library that drives the loop its own way adds to the build (a campaign's run-time
// plant, host/src/campaign): C sources written beside the loop's and compiled with them
// (path relative to the build folder, text), and compiler flags.
struct LoopExtras {
  std::vector<std::pair<std::string, std::string>> sources;
  std::vector<std::string> flags;
};

// The peaks of the Double reference over every noise scenario, for steps steps from x0,
// xhat0: n entries, the largest |x_i| or |xhat_i|, then m, the largest |u_j|, then p, the
// largest |e_j| (the innovation y_j - g_j(xhat, u), noise included). What the
// fixed-point state formats are sized from and what decides which products may read a
// signal's top 16 bits (codegen/fixed_point_writer.hpp). Empirical, not a proof: the fixed
// step saturates.
Eigen::VectorXd loopPeaks(const Spec& spec, const Eigen::MatrixXd& K, const Eigen::MatrixXd& L, std::uint32_t steps,
                          const std::string& compiler = {});

// Steps loopPeaks simulates by default: 10 s at the spec's rate.
std::uint32_t defaultPeakSteps(const Spec& spec);

class DiscreteReference {
 public:
  // compiler: see compilerCommand() (empty: $OBSCTL_CC, else cc). Throws CompileError
  // when the compiler fails, std::runtime_error when the library does not load.
  DiscreteReference(const Spec& spec, const Eigen::MatrixXd& K, const Eigen::MatrixXd& L, Precision precision,
                    const std::string& compiler = {});
  // The fixed step with the peaks given (not measured here): as loopPeaks returns them,
  // or the n state peaks alone.
  DiscreteReference(const Spec& spec, const Eigen::MatrixXd& K, const Eigen::MatrixXd& L,
                    const Eigen::VectorXd& peaks, const std::string& compiler = {});
  // Any precision with extras added to the build; peaks as above, required for Fixed.
  DiscreteReference(const Spec& spec, const Eigen::MatrixXd& K, const Eigen::MatrixXd& L, Precision precision,
                    const Eigen::VectorXd* peaks, const LoopExtras& extras, const std::string& compiler = {});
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
  // Saturations of the fixed-point step in the last run (0 for Float and Double).
  std::uint32_t saturations() const;

 private:
  using RowFn = void (*)(void*, std::uint32_t, const double*);
  using RunFn = std::int32_t (*)(std::uint8_t, std::uint32_t, std::uint32_t, RowFn, void*);
  void build(const Spec& spec, const Eigen::MatrixXd& K, const Eigen::MatrixXd& L, Precision precision,
             const Eigen::VectorXd* peaks, const std::string& compiler, const LoopExtras& extras = {});
  std::unique_ptr<SharedLibrary> library_;
  RunFn run_ = nullptr;
  std::uint32_t (*saturations_)() = nullptr;
  int n_, m_, p_;
  double rate_;
};

}  // namespace obsctl::reference
