#include "common/base/thread_priority.h"

#include <sys/resource.h>
#include <sys/syscall.h>
#include <unistd.h>

#include <cerrno>

namespace mimic {

bool LowerThisThreadPriority(int steps) {
  // On Linux a thread id names one thread to setpriority (PRIO_PROCESS).
  const auto tid = static_cast<id_t>(syscall(SYS_gettid));
  errno = 0;
  const int now = getpriority(PRIO_PROCESS, tid);
  if (now == -1 && errno != 0) return false;
  return setpriority(PRIO_PROCESS, tid, now + steps) == 0;
}

}  // namespace mimic
