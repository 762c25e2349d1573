// A SweepPoint as bytes, so that `obsctl sweep -j N` can solve each value in a child
// process: the symbolic library under the spec (GiNaC) is not thread-safe, so values run
// in parallel must not share an address space.
#pragma once

#include <string>

#include "sweep/sweep.hpp"

namespace obsctl::sweep {

std::string encodePoint(const SweepPoint& p);
// Throws std::runtime_error on malformed bytes.
SweepPoint decodePoint(const std::string& bytes);

}  // namespace obsctl::sweep
