#include "reference/hil_halves.hpp"

#include <stdexcept>
#include <string>

namespace obsctl::reference {

HalfState::HalfState(const DiscreteReference& ref, int scenario) {
  using BytesFn = std::uint32_t (*)();
  using StartFn = std::int32_t (*)(void*, std::uint8_t);
  const std::uint32_t bytes = reinterpret_cast<BytesFn>(ref.symbol("obsctl_ref_hil_state_bytes"))();
  words_.assign((bytes + sizeof(double) - 1) / sizeof(double), 0.0);
  const auto start = reinterpret_cast<StartFn>(ref.symbol("obsctl_ref_hil_start"));
  if (scenario < 0 || scenario > 255 || start(data(), static_cast<std::uint8_t>(scenario)) != 0)
    throw std::invalid_argument("HIL: no scenario " + std::to_string(scenario));
}

PlantHalf::PlantHalf(const DiscreteReference& ref, int scenario)
    : state_(ref, scenario),
      measure_(reinterpret_cast<MeasureFn>(ref.symbol("obsctl_ref_hil_measure"))),
      step_(reinterpret_cast<StepFn>(ref.symbol("obsctl_ref_hil_plant_step"))),
      n_(ref.n()),
      p_(ref.p()) {}

std::vector<double> PlantHalf::measure(const std::vector<double>& uHeld, std::vector<double>* x) const {
  std::vector<double> y(static_cast<std::size_t>(p_)), xk(static_cast<std::size_t>(n_));
  measure_(state_.data(), uHeld.data(), xk.data(), y.data());
  if (x != nullptr) *x = std::move(xk);
  return y;
}

void PlantHalf::step(const std::vector<double>& u) { step_(state_.data(), u.data()); }

ControllerHalf::ControllerHalf(const DiscreteReference& ref)
    : state_(ref, 0),
      control_(reinterpret_cast<ControlFn>(ref.symbol("obsctl_ref_hil_control"))),
      observe_(reinterpret_cast<ObserveFn>(ref.symbol("obsctl_ref_hil_observe"))),
      n_(ref.n()),
      m_(ref.m()) {}

std::vector<double> ControllerHalf::control(std::vector<double>* xhat) {
  std::vector<double> u(static_cast<std::size_t>(m_)), xh(static_cast<std::size_t>(n_));
  control_(state_.data(), u.data(), xh.data());
  if (xhat != nullptr) *xhat = std::move(xh);
  return u;
}

void ControllerHalf::observe(const std::vector<double>& y) { observe_(state_.data(), y.data()); }

}  // namespace obsctl::reference
