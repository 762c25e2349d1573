#pragma once

#include <cstddef>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace obsctl {

// Writes the whole content to a temporary file beside the target, then renames it over
// the target, so a failure never leaves a half-written file. Throws std::runtime_error.
void writeFileAtomically(const std::string& path, const std::string& content);

// Files that only make sense together (gains.json and the header generated from the same
// gains): every one is written to a temporary beside its target first, then all are
// renamed. A failure at any point removes the temporaries and any target already renamed,
// so either all land or none is there. Throws std::runtime_error.
void writeFilesTogether(const std::vector<std::pair<std::string, std::string>>& pathsAndContents);

std::string readFile(const std::string& path);  // throws std::runtime_error

// A file larger than a reader's limit: bad input, not an environment failure.
class FileTooLarge : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Reads at most maxBytes; a larger file (or an endless one, /dev/zero) throws FileTooLarge
// without being read further.
std::string readFile(const std::string& path, std::size_t maxBytes);

}  // namespace obsctl
