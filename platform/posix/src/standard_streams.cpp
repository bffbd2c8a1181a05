#include "irbnav/platform/posix/standard_streams.hpp"

#include <signal.h>

#include <cerrno>
#include <cstdio>
#include <cstring>

namespace irbnav::platform::posix {

void ignoreBrokenPipe() {
  struct sigaction sa {};
  sa.sa_handler = SIG_IGN;
  sigemptyset(&sa.sa_mask);
  sigaction(SIGPIPE, &sa, nullptr);
}

bool flushStandardOutput(std::string& error) {
  errno = 0;
  const bool flushed = std::fflush(stdout) == 0;
  const int e = errno;
  if (flushed && std::ferror(stdout) == 0) return true;
  error = std::string("standard output: writing failed: ") +
          (e != 0 ? std::strerror(e) : "an earlier write failed (disk full or output closed)");
  return false;
}

}  // namespace irbnav::platform::posix
