// A private temporary folder (mkdtemp, mode 0700), removed with everything in it when the
// object goes, whatever the exit path.
#pragma once

#include <filesystem>
#include <string>

namespace obsctl::reference {

class TempDir {
 public:
  // Under $TMPDIR (else /tmp), named prefix-XXXXXX. Throws std::runtime_error.
  explicit TempDir(const std::string& prefix);
  ~TempDir();
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;

  const std::filesystem::path& path() const { return path_; }
  // Writes a file under the folder (creating subfolders). Throws std::runtime_error.
  void write(const std::string& relative, const std::string& text) const;

 private:
  std::filesystem::path path_;
};

}  // namespace obsctl::reference
