// Keeps the display from taking CPU time from the pipeline worker: every thread of this
// process except the worker (the GUI thread, Qt's helpers, Mesa's software rasteriser
// threads on machines without a GPU) runs at a lower scheduling priority. Linux only;
// elsewhere a no-op.
#pragma once

namespace reachlab::app {

// The calling thread's kernel id (call it on the worker, from a Runner command).
long currentThreadId();

// Raises the nice value of every thread of the process but `worker_tid` to at least
// `nice_value` (raising is always permitted). Threads created later need another call.
// Returns how many threads were changed.
int deprioritiseAllBut(long worker_tid, int nice_value = 10);

}  // namespace reachlab::app
