// Background threads yield to the frame loop. The online learner and the
// teacher blend's observer run dlib for tens of milliseconds at a time; on
// a 2-core machine at the same priority they preempt the frame loop, and
// its long frames (p95) are waits, not work. A worker calls this once as
// it starts: its nice value goes up by `steps` (Linux keeps one per
// thread), so the scheduler prefers the loop without starving the worker.
//
// Thread-safety: acts on the calling thread only.
#pragma once

namespace mimic {

// Lowers the calling thread's priority by `steps` nice levels. False if the
// system refused (the thread then keeps its priority; nothing else changes).
bool LowerThisThreadPriority(int steps = 10);

}  // namespace mimic
