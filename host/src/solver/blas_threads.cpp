#include "solver/blas_threads.hpp"

#include <dlfcn.h>

#include <cstdlib>
#include <initializer_list>

namespace obsctl::solver {

void limitBlasThreads() {
  for (const char* name : {"OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "GOTO_NUM_THREADS"}) ::setenv(name, "1", 1);
  using SetThreads = void (*)(int);
  for (const char* symbol : {"openblas_set_num_threads", "goto_set_num_threads"})
    if (void* f = ::dlsym(RTLD_DEFAULT, symbol)) reinterpret_cast<SetThreads>(f)(1);
}

}  // namespace obsctl::solver
