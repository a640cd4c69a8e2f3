// A background worker lowers its own priority and nobody else's.
#include "common/base/thread_priority.h"

#include <gtest/gtest.h>
#include <sys/resource.h>
#include <sys/syscall.h>
#include <unistd.h>

#include <algorithm>
#include <thread>

namespace mimic {
namespace {

int NiceOfThisThread() {
  return getpriority(PRIO_PROCESS, static_cast<id_t>(syscall(SYS_gettid)));
}

TEST(ThreadPriorityTest, AWorkerLowersItsOwnPriorityOnly) {
  const int before = NiceOfThisThread();
  int worker_before = 0, worker_after = 0;
  bool lowered = false;
  std::thread worker([&] {
    worker_before = NiceOfThisThread();
    lowered = LowerThisThreadPriority(10);
    worker_after = NiceOfThisThread();
  });
  worker.join();
  EXPECT_TRUE(lowered);
  EXPECT_EQ(worker_after, std::min(19, worker_before + 10));
  EXPECT_EQ(NiceOfThisThread(), before) << "the caller's thread is left alone";
}

}  // namespace
}  // namespace mimic
