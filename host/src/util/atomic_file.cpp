#include "util/atomic_file.hpp"

#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <vector>

namespace obsctl {

namespace {

// The content in a new temporary file beside path (0666 less the umask), synced; its name.
std::string writeTemporary(const std::string& path, const std::string& content) {
  std::string pattern = path + ".tmp.XXXXXX";
  std::vector<char> name(pattern.begin(), pattern.end());
  name.push_back('\0');
  const int fd = ::mkstemp(name.data());
  if (fd < 0) throw std::runtime_error(path + ": cannot create a temporary file: " + std::strerror(errno));
  const std::string tmp(name.data());
  // mkstemp creates the file 0600; the result should have the permissions of any file
  // the user creates.
  const mode_t mask = ::umask(0);
  ::umask(mask);
  ::fchmod(fd, 0666 & ~mask);
  std::size_t written = 0;
  bool ok = true;
  while (written < content.size()) {
    const ssize_t n = ::write(fd, content.data() + written, content.size() - written);
    if (n < 0) {
      if (errno == EINTR) continue;
      ok = false;
      break;
    }
    written += static_cast<std::size_t>(n);
  }
  ok = ok && ::fsync(fd) == 0;
  const int saved = errno;
  ok = (::close(fd) == 0) && ok;
  if (!ok) {
    const std::string why = std::strerror(saved != 0 ? saved : errno);
    ::unlink(tmp.c_str());
    throw std::runtime_error(path + ": cannot write: " + why);
  }
  return tmp;
}

}  // namespace

void writeFileAtomically(const std::string& path, const std::string& content) {
  const std::string tmp = writeTemporary(path, content);
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    const std::string why = std::strerror(errno);
    ::unlink(tmp.c_str());
    throw std::runtime_error(path + ": cannot write: " + why);
  }
}

void writeFilesTogether(const std::vector<std::pair<std::string, std::string>>& pathsAndContents) {
  std::vector<std::string> temporaries;
  const auto removeAll = [&](std::size_t renamed) {
    for (std::size_t i = 0; i < temporaries.size(); ++i)
      ::unlink(i < renamed ? pathsAndContents[i].first.c_str() : temporaries[i].c_str());
  };
  try {
    for (const auto& [path, content] : pathsAndContents) temporaries.push_back(writeTemporary(path, content));
  } catch (...) {
    removeAll(0);
    throw;
  }
  for (std::size_t i = 0; i < temporaries.size(); ++i) {
    if (std::rename(temporaries[i].c_str(), pathsAndContents[i].first.c_str()) != 0) {
      const std::string why = std::strerror(errno);
      removeAll(i);
      throw std::runtime_error(pathsAndContents[i].first + ": cannot write: " + why + " (nothing written)");
    }
  }
}

std::string readFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error(path + ": cannot open: " + std::strerror(errno));
  std::ostringstream content;
  content << in.rdbuf();
  return content.str();
}

std::string readFile(const std::string& path, std::size_t maxBytes) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error(path + ": cannot open: " + std::strerror(errno));
  std::string content;
  char buffer[65536];
  while (in) {
    in.read(buffer, sizeof buffer);
    const auto got = static_cast<std::size_t>(in.gcount());
    if (content.size() + got > maxBytes)
      throw FileTooLarge("larger than the limit of " + std::to_string(maxBytes) + " bytes");
    content.append(buffer, got);
  }
  if (in.bad()) throw std::runtime_error(path + ": cannot read: " + std::strerror(errno));
  return content;
}

}  // namespace obsctl
