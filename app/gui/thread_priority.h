// Keeps the display from taking CPU time from the pipeline worker: every thread of this
// process except the worker (the GUI thread, Qt's helpers, Mesa's software rasteriser
// threads on machines without a GPU) runs at a lower scheduling priority. Linux only;
// elsewhere a no-op.
#pragma once

#include <functional>

namespace reachlab::app {

// The calling thread's kernel id (call it on the worker, from a Runner command).
long currentThreadId();

// Raises the nice value of every thread of the process but `worker_tid` (and the launcher
// thread of runAtStartPriority) to at least `nice_value` (raising is always permitted).
// Threads created later need another call. Returns how many threads were changed.
int deprioritiseAllBut(long worker_tid, int nice_value = 10);

// Runs `fn` on a thread that keeps the priority the process started with, and waits for it.
// A thread inherits its creator's nice value and an unprivileged process can never lower it
// again, so a pipeline worker started from the (lowered) GUI thread would run at the
// display's priority: Runner::start() goes through here instead. The launcher thread is
// created by the first call (or by keepStartPriority()), before anything is lowered.
void runAtStartPriority(const std::function<void()>& fn);
void keepStartPriority();

}  // namespace reachlab::app
