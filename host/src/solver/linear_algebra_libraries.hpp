// Which BLAS and LAPACK this process runs on. CSDP's last digits depend on them (Debian's
// alternatives switch libblas.so.3 and liblapack.so.3 between the reference libraries and
// OpenBLAS without relinking), so whatever publishes solver figures names them.
#pragma once

#include <string>

namespace obsctl::solver {

struct LinearAlgebraLibraries {
  std::string blas;    // the resolved path of the file that provides dgemm_
  std::string lapack;  // the same for dpotrf_
};

// Throws std::runtime_error when a routine is not loaded (a build that does not link CSDP).
LinearAlgebraLibraries linkedLinearAlgebra();

}  // namespace obsctl::solver
