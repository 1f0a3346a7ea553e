#include "gui/thread_priority.h"

#if defined(__linux__)
#include <dirent.h>
#include <sys/resource.h>
#include <sys/syscall.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#endif

namespace reachlab::app {

#if defined(__linux__)
long currentThreadId() {
  return static_cast<long>(syscall(SYS_gettid));
}

int deprioritiseAllBut(long worker_tid, int nice_value) {
  DIR* tasks = opendir("/proc/self/task");
  if (!tasks) return 0;
  int changed = 0;
  while (dirent* entry = readdir(tasks)) {
    char* end = nullptr;
    const long tid = std::strtol(entry->d_name, &end, 10);
    if (end == entry->d_name || *end != '\0' || tid == worker_tid) continue;
    errno = 0;
    const int current = getpriority(PRIO_PROCESS, static_cast<id_t>(tid));
    if (errno != 0 || current >= nice_value) continue;
    if (setpriority(PRIO_PROCESS, static_cast<id_t>(tid), nice_value) == 0) ++changed;
  }
  closedir(tasks);
  return changed;
}
#else
long currentThreadId() {
  return 0;
}
int deprioritiseAllBut(long, int) {
  return 0;
}
#endif

}  // namespace reachlab::app
