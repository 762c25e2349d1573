#include "solver/linear_algebra_libraries.hpp"

#include <dlfcn.h>

#include <filesystem>
#include <stdexcept>

namespace obsctl::solver {
namespace {

// Looked up at run time rather than linked: the libraries are CSDP's dependencies, loaded
// with the program, and the point is to name the files the loader actually chose.
std::string fileProviding(const char* routine) {
  void* const address = dlsym(RTLD_DEFAULT, routine);
  Dl_info info{};
  if (address == nullptr || dladdr(address, &info) == 0 || info.dli_fname == nullptr)
    throw std::runtime_error(std::string("cannot tell which library provides ") + routine);
  std::error_code ec;
  const std::filesystem::path resolved = std::filesystem::canonical(info.dli_fname, ec);
  return ec ? std::string(info.dli_fname) : resolved.string();
}

}  // namespace

LinearAlgebraLibraries linkedLinearAlgebra() { return {fileProviding("dgemm_"), fileProviding("dpotrf_")}; }

}  // namespace obsctl::solver
