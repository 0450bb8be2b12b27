#pragma once
// Real-time set-up of the loop thread from the configuration (DESIGN.md "Threads"): SCHED_FIFO
// at a priority and mlockall(MCL_CURRENT | MCL_FUTURE), each optional. Where the system does not
// permit it (no CAP_SYS_NICE / RLIMIT_RTPRIO, no CAP_IPC_LOCK / RLIMIT_MEMLOCK) the loop runs on
// at normal priority and the message says what is missing.
// \context the loop thread, at start.

#include <string>
#include <vector>

namespace tandem::loop {

struct RealtimeOutcome {
  bool fifo = false;
  bool locked = false;
  std::vector<std::string> messages;  // one a line, for the journal
};

RealtimeOutcome applyRealtime(int fifoPriority, bool lockMemory);

}  // namespace tandem::loop
