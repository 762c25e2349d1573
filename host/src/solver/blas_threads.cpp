#include "solver/blas_threads.hpp"

#include <dlfcn.h>

#include <cstdlib>
#include <filesystem>
#include <system_error>

namespace obsctl::solver {

void limitBlasThreads() {
  for (const char* name : {"OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "GOTO_NUM_THREADS"}) ::setenv(name, "1", 1);
  using SetThreads = void (*)(int);
  for (const char* symbol : {"openblas_set_num_threads", "goto_set_num_threads"})
    if (void* f = ::dlsym(RTLD_DEFAULT, symbol)) reinterpret_cast<SetThreads>(f)(1);
}

std::string blasLibrary() {
  void* f = ::dlsym(RTLD_DEFAULT, "dgemm_");
  Dl_info info{};
  if (f == nullptr || ::dladdr(f, &info) == 0 || info.dli_fname == nullptr) return "unknown";
  std::error_code ec;
  const std::filesystem::path resolved = std::filesystem::canonical(info.dli_fname, ec);
  return ec ? std::string(info.dli_fname) : resolved.string();
}

}  // namespace obsctl::solver
