// The sampled-data verdict (sampled_check/sampled_check.hpp) as synth and verify print it,
// beside the continuous certificate.
#pragma once

#include <ostream>

#include "sampled_check/sampled_check.hpp"

namespace obsctl::sampled {

void printSampled(std::ostream& out, const SampledVerdict& v, bool verbose);

}  // namespace obsctl::sampled
