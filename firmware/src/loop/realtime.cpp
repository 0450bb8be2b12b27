#include "loop/realtime.hpp"

#include <sched.h>
#include <sys/mman.h>

#include <cerrno>
#include <cstring>

namespace tandem::loop {

RealtimeOutcome applyRealtime(int fifoPriority, bool lockMemory) {
  RealtimeOutcome out;
  if (fifoPriority > 0) {
    sched_param p{};
    p.sched_priority = fifoPriority;
    if (sched_setscheduler(0, SCHED_FIFO, &p) == 0) {
      out.fifo = true;
      out.messages.push_back("frame loop: SCHED_FIFO priority " + std::to_string(fifoPriority));
    } else {
      const int e = errno;
      out.messages.push_back("frame loop: SCHED_FIFO priority " + std::to_string(fifoPriority) +
                             " not permitted (" + std::strerror(e) +
                             "): it needs CAP_SYS_NICE (AmbientCapabilities= in the unit) or an "
                             "RLIMIT_RTPRIO of at least the priority; running at normal priority");
    }
  }
  if (lockMemory) {
    if (mlockall(MCL_CURRENT | MCL_FUTURE) == 0) {
      out.locked = true;
      out.messages.push_back("frame loop: memory locked (mlockall)");
    } else {
      const int e = errno;
      out.messages.push_back(std::string("frame loop: mlockall not permitted (") +
                             std::strerror(e) +
                             "): it needs CAP_IPC_LOCK or a large enough RLIMIT_MEMLOCK "
                             "(LimitMEMLOCK= in the unit); memory may be paged");
    }
  }
  return out;
}

}  // namespace tandem::loop
