#include "hil/simulate_hil.hpp"

#include "hil/local_chip.hpp"
#include "codegen/host_reference.hpp"
#include "reference/hil_halves.hpp"

namespace obsctl::hil {

HilRun simulateHil(const Spec& spec, const Eigen::MatrixXd& K, const Eigen::MatrixXd& L, int scenario,
                   std::uint32_t steps, const std::string& compiler, std::vector<std::uint32_t> ySteps) {
  const reference::DiscreteReference plantLibrary =
      codegen::hostReference(spec, K, L, reference::Precision::Double, compiler);
  const reference::DiscreteReference chipLibrary = codegen::hostReference(spec, K, L, reference::Precision::Float, compiler);
  reference::PlantHalf plant(plantLibrary, scenario);
  LocalChip chip(chipLibrary, std::move(ySteps));
  return runHil(plant, chip, spec.n(), spec.m(), spec.p(), steps, spec.firmware.rateHz);
}

}  // namespace obsctl::hil
