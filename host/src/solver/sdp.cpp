#include "solver/sdp.hpp"

namespace obsctl::solver {

std::string toString(SdpStatus status) {
  switch (status) {
    case SdpStatus::Optimal: return "optimal";
    case SdpStatus::NearOptimal: return "near-optimal";
    case SdpStatus::Infeasible: return "infeasible";
    case SdpStatus::Unbounded: return "unbounded";
    case SdpStatus::MaxIterations: return "max-iterations";
    case SdpStatus::NumericalFailure: return "numerical-failure";
    case SdpStatus::Crashed: return "crashed";
  }
  return "unknown";
}

}  // namespace obsctl::solver
