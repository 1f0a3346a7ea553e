#include "gui/thread_priority.h"

#include <atomic>
#include <condition_variable>
#include <mutex>
#include <thread>

#if defined(__linux__)
#include <dirent.h>
#include <sys/resource.h>
#include <sys/syscall.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#endif

namespace reachlab::app {
namespace {

// One long-lived thread at the start priority that runs jobs handed to it, one at a time.
class Launcher {
 public:
  Launcher() : m_thread([this] { loop(); }) {
    std::unique_lock lock(m_mutex);
    m_wake.wait(lock, [this] { return m_tid != 0; });
  }
  ~Launcher() {
    {
      std::lock_guard lock(m_mutex);
      m_quit = true;
    }
    m_wake.notify_all();
    m_thread.join();
  }
  long tid() const { return m_tid; }
  void run(const std::function<void()>& fn) {
    if (std::this_thread::get_id() == m_thread.get_id()) return fn();
    std::unique_lock lock(m_mutex);
    m_wake.wait(lock, [this] { return m_job == nullptr; });  // one job at a time
    m_job = &fn;
    m_wake.notify_all();
    m_wake.wait(lock, [this, &fn] { return m_job != &fn; });
  }

 private:
  void loop() {
    std::unique_lock lock(m_mutex);
    m_tid = currentThreadId();
    m_wake.notify_all();
    while (true) {
      m_wake.wait(lock, [this] { return m_quit || m_job != nullptr; });
      if (m_job) {
        const std::function<void()>* job = m_job;
        lock.unlock();
        (*job)();
        lock.lock();
        m_job = nullptr;
        m_wake.notify_all();
      } else if (m_quit) {
        return;
      }
    }
  }

  std::mutex m_mutex;
  std::condition_variable m_wake;
  const std::function<void()>* m_job = nullptr;
  bool m_quit = false;
  long m_tid = 0;
  std::thread m_thread;  // last: starts after the members it uses
};

std::atomic<long> g_launcher_tid{0};

Launcher& launcher() {
  static Launcher instance;
  g_launcher_tid = instance.tid();
  return instance;
}

}  // namespace

void runAtStartPriority(const std::function<void()>& fn) {
  launcher().run(fn);
}

void keepStartPriority() {
  launcher();
}

#if defined(__linux__)
long currentThreadId() {
  return static_cast<long>(syscall(SYS_gettid));
}

int deprioritiseAllBut(long worker_tid, int nice_value) {
  DIR* tasks = opendir("/proc/self/task");
  if (!tasks) return 0;
  const long launcher_tid = g_launcher_tid.load();
  int changed = 0;
  while (dirent* entry = readdir(tasks)) {
    char* end = nullptr;
    const long tid = std::strtol(entry->d_name, &end, 10);
    if (end == entry->d_name || *end != '\0' || tid == worker_tid || tid == launcher_tid) continue;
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
