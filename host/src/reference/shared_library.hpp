// A shared library loaded with dlopen (RTLD_NOW | RTLD_LOCAL: nothing it defines is seen
// by other libraries) and closed when the object goes.
#pragma once

#include <string>

namespace obsctl::reference {

class SharedLibrary {
 public:
  // Throws std::runtime_error with dlerror()'s text.
  explicit SharedLibrary(const std::string& path);
  ~SharedLibrary();
  SharedLibrary(const SharedLibrary&) = delete;
  SharedLibrary& operator=(const SharedLibrary&) = delete;

  // The address of an exported symbol; throws std::runtime_error when it is missing.
  void* symbol(const std::string& name) const;

 private:
  void* handle_ = nullptr;
};

}  // namespace obsctl::reference
