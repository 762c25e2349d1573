// The loop of common/ cut where hardware in the loop cuts it (obsctl_loop_halves.h):
// the plant with its sensor, and the observer with the control law, each stepped on
// its own through a compiled DiscreteReference (driver/obsctl_ref_driver.c). The HIL
// host runs the plant in a double library; `obsctl simulate --hil` also runs the
// controller in a float library, as the chip does.
#pragma once

#include <cstdint>
#include <vector>

#include "reference/discrete_reference.hpp"

namespace obsctl::reference {

// One loop's state, in memory the driver fills (its obsctl_loop_t).
class HalfState {
 public:
  HalfState(const DiscreteReference& ref, int scenario);
  void* data() { return words_.data(); }
  const void* data() const { return words_.data(); }

 private:
  std::vector<double> words_;  // doubles, for the struct's alignment
};

class PlantHalf {
 public:
  // x0 and the scenario's noise at step 0. Throws std::invalid_argument for a scenario
  // the spec's header does not have.
  PlantHalf(const DiscreteReference& ref, int scenario);
  // y_k = g(x_k, uHeld) with step k's noise on it (and x_k in *x).
  std::vector<double> measure(const std::vector<double>& uHeld, std::vector<double>* x) const;
  // x_k -> x_k+1 with u_k held over the period and step k's noise on f.
  void step(const std::vector<double>& u);

 private:
  using MeasureFn = void (*)(const void*, const double*, double*, double*);
  using StepFn = void (*)(void*, const double*);
  HalfState state_;
  MeasureFn measure_;
  StepFn step_;
  int n_, p_;
};

class ControllerHalf {
 public:
  explicit ControllerHalf(const DiscreteReference& ref);
  // u_k = -K xhat_k (and xhat_k in *xhat).
  std::vector<double> control(std::vector<double>* xhat);
  // xhat_k -> xhat_k+1 from the last control()'s u_k and y_k.
  void observe(const std::vector<double>& y);

 private:
  using ControlFn = void (*)(void*, double*, double*);
  using ObserveFn = void (*)(void*, const double*);
  HalfState state_;
  ControlFn control_;
  ObserveFn observe_;
  int n_, m_;
};

}  // namespace obsctl::reference
