#include "campaign/threads.hpp"

#include <dlfcn.h>

#include <cstdlib>
#include <initializer_list>

namespace obsctl::campaign {

void useOneBlasThread() {
  for (const char* name : {"OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS"}) ::setenv(name, "1", 1);
  // OpenBLAS reads its variable when it loads, before main: a loaded one is told directly.
  using SetThreads = void (*)(int);
  if (void* f = ::dlsym(RTLD_DEFAULT, "openblas_set_num_threads")) reinterpret_cast<SetThreads>(f)(1);
}

}  // namespace obsctl::campaign
