#include "serial/poll_wait.hpp"

#include <poll.h>

#include <cerrno>
#include <ctime>
#include <string>

#include "serial/serial_error.hpp"

namespace obsctl::serial {

WaitResult waitFor(int fd, short events, std::chrono::microseconds timeout, short& revents, const char* path) {
  using namespace std::chrono;
  const microseconds t = timeout.count() < 0 ? microseconds(0) : timeout;
  timespec ts{};
  ts.tv_sec = static_cast<time_t>(duration_cast<seconds>(t).count());
  ts.tv_nsec = static_cast<long>((t - duration_cast<seconds>(t)).count() * 1000);
  pollfd p{fd, events, 0};
  const int rc = ::ppoll(&p, 1, &ts, nullptr);
  revents = p.revents;
  if (rc > 0) return WaitResult::Ready;
  if (rc == 0) return WaitResult::TimedOut;
  if (errno == EINTR) return WaitResult::Interrupted;
  throwSystemError(ErrorKind::Io, path, "poll", errno);
}

}  // namespace obsctl::serial
