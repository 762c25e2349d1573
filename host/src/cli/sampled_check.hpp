// The sampled-data verdict (sampled_check/sampled_check.hpp) on stdout, beside the
// continuous certificate.
#pragma once

#include <ostream>

#include "sampled_check/sampled_check.hpp"

namespace obsctl::cli {

using sampled::checkSampled;
using sampled::sampledSummary;

void printSampled(std::ostream& out, const sampled::SampledVerdict& v, bool verbose);

}  // namespace obsctl::cli
