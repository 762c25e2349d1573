#include "serial/unique_fd.hpp"

#include <unistd.h>

#include <utility>

namespace obsctl::serial {

UniqueFd& UniqueFd::operator=(UniqueFd&& other) noexcept {
  if (this != &other) reset(other.release());
  return *this;
}

int UniqueFd::release() { return std::exchange(fd_, -1); }

void UniqueFd::reset(int fd) {
  // close() may report EINTR on Linux, but the descriptor is gone either way: never retry.
  if (fd_ >= 0) ::close(fd_);
  fd_ = fd;
}

}  // namespace obsctl::serial
