#include "reference/shared_library.hpp"

#include <dlfcn.h>

#include <stdexcept>

namespace obsctl::reference {

SharedLibrary::SharedLibrary(const std::string& path) : handle_(::dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL)) {
  if (!handle_) {
    const char* e = ::dlerror();
    throw std::runtime_error("cannot load " + path + ": " + (e ? e : "unknown dlopen error"));
  }
}

SharedLibrary::~SharedLibrary() { ::dlclose(handle_); }

void* SharedLibrary::symbol(const std::string& name) const {
  ::dlerror();
  void* s = ::dlsym(handle_, name.c_str());
  if (!s) throw std::runtime_error("the reference library exports no " + name);
  return s;
}

}  // namespace obsctl::reference
