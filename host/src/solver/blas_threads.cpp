#include "solver/blas_threads.hpp"

#include <cstdlib>
#include <initializer_list>

// OpenBLAS's own entry point, called directly: the call is also what makes the program
// need libopenblas.so.0, so that CSDP's BLAS and LAPACK calls resolve to OpenBLAS rather
// than to whatever libblas.so.3 the system's alternative names (cmake/Dependencies.cmake).
extern "C" void openblas_set_num_threads(int threads);

namespace obsctl::solver {

void limitBlasThreads() {
  for (const char* name : {"OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "GOTO_NUM_THREADS"}) ::setenv(name, "1", 1);
  openblas_set_num_threads(1);
}

}  // namespace obsctl::solver
