// Scheduling for the live loop (realtime.hpp).
#include "irbnav/platform/posix/realtime.hpp"

#include <cerrno>
#include <cstring>
#include <sched.h>
#include <sys/mman.h>
#include <sys/prctl.h>

namespace irbnav::platform::posix {

bool tightenTimerSlack() { return prctl(PR_SET_TIMERSLACK, 1000UL, 0UL, 0UL, 0UL) == 0; }

bool enterRealtime(int priority, std::string& error) {
  sched_param p{};
  p.sched_priority = priority;
  if (sched_setscheduler(0, SCHED_FIFO, &p) != 0) {
    error = std::string("SCHED_FIFO priority ") + std::to_string(priority) + " refused (" + std::strerror(errno) +
            "): it needs CAP_SYS_NICE (root, or an rtprio limit in /etc/security/limits.conf)";
    return false;
  }
  if (mlockall(MCL_CURRENT | MCL_FUTURE) != 0) {
    error = std::string("mlockall refused (") + std::strerror(errno) +
            "): it needs CAP_IPC_LOCK or a memlock limit above the process's size; running unlocked";
    return false;
  }
  return true;
}

}  // namespace irbnav::platform::posix
