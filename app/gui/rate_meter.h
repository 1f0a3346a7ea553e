// The pipeline rate as the worker sees it, measured the same way with and without the GUI:
// wall time and the worker thread's own CPU time between its first and last published frame.
// The CPU time separates "the GUI took the worker's CPU share" (wall rate falls, CPU per
// frame stays) from "the GUI made each frame more expensive" (locks, copies, cache).
#pragma once

#include <atomic>
#include <cstdint>

#include "reachlab/ik/scene.h"
#include "reachlab/widgets/control_panel.h"

namespace reachlab::app {

class RateMeter {
 public:
  void reset() noexcept;
  // Worker thread, once per published frame: two clock reads and a few atomic stores.
  void onPublished() noexcept;

  std::int64_t frames() const noexcept { return m_frames.load(); }
  // (n - 1) / (t_last - t_first): frames per second of wall time.
  double wallRate() const noexcept;
  // Worker CPU milliseconds per frame over the same span (0 where the platform has no
  // per-thread clock).
  double cpuMsPerFrame() const noexcept;
  double cpuMs() const noexcept;  // over the same span
  // CPU milliseconds every other thread of the process (the display: GUI thread, rasteriser,
  // Qt's helpers) spent over the same span.
  double othersCpuMs() const noexcept;

  // CPU time of the whole process so far (all threads), for "what did everything but the
  // worker cost".
  static double processCpuMs() noexcept;

 private:
  std::atomic<std::int64_t> m_frames{0};
  std::atomic<std::int64_t> m_first_wall_ns{0}, m_last_wall_ns{0};
  std::atomic<std::int64_t> m_first_cpu_ns{0}, m_last_cpu_ns{0};
  std::atomic<std::int64_t> m_first_process_ns{0}, m_last_process_ns{0};
};

struct HeadlessRun {
  std::int64_t frames = 0;
  double fps = 0.0;
  double cpu_ms_per_frame = 0.0;
  std::string message;  // the runner's last message (end of stream, an error)
};

// `frames` frames of `request` through openPipeline() on a Runner with no window at all (not
// paced: as fast as the pipeline goes). Throws what openPipeline throws.
HeadlessRun runHeadless(const widgets::SourceRequest& request, const ik::Scene& scene, std::int64_t frames);

}  // namespace reachlab::app
