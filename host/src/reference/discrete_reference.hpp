// The discrete reference: the firmware's loop (common/loop) compiled with the constants
// given, in float (bit for bit the chip's arithmetic, table sin included) or double,
// and run on the host. Built as a code generator would: the obsctl_gains.h given (codegen
// renders it), the embedded loop sources and driver, the host C compiler into a private
// temporary folder, then dlopen. The folder is gone when the constructor returns.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "trajectory/trajectory.hpp"

namespace obsctl::reference {

// Float and Double run the float step (common/loop/obsctl_loop.c); Fixed runs the
// fixed-point step (obsctl_loop_fixed.c) with the formats its header carries (codegen sizes
// them from a Double run of every scenario), bit for bit the chip's integer arithmetic.
enum class Precision { Float, Double, Fixed };

class SharedLibrary;

// What a library that drives the loop its own way adds to the build (a campaign's run-time
// plant, host/src/campaign): C sources written beside the loop's and compiled with them
// (path relative to the build folder, text), and compiler flags.
struct LoopExtras {
  std::vector<std::pair<std::string, std::string>> sources;
  std::vector<std::string> flags;
};

// The loop's constants as codegen renders them for the host (codegen/host_reference.hpp):
// obsctl_gains.h for the step this reference compiles (the fixed step's formats included),
// and what the compiled library must report back.
struct LoopHeader {
  std::string text;
  int n = 0, m = 0, p = 0;
  double rateHz = 0.0;
};

class DiscreteReference {
 public:
  // header: rendered for this precision's step. compiler: see compilerCommand() (empty:
  // $OBSCTL_CC, else cc). Throws CompileError when the compiler fails, std::runtime_error
  // when the library does not load or does not match the header's dimensions.
  DiscreteReference(const LoopHeader& header, Precision precision, const LoopExtras& extras = {},
                    const std::string& compiler = {});
  ~DiscreteReference();
  // Moved with its library: the entry points stay valid.
  DiscreteReference(DiscreteReference&&) noexcept;
  DiscreteReference& operator=(DiscreteReference&&) noexcept;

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
  std::unique_ptr<SharedLibrary> library_;
  RunFn run_ = nullptr;
  std::uint32_t (*saturations_)() = nullptr;
  int n_, m_, p_;
  double rate_;
};

}  // namespace obsctl::reference
