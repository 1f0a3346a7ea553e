#include "reachlab/pipeline/frame/runner.h"

#include <atomic>
#include <chrono>
#include <exception>
#include <utility>

namespace reachlab::pipeline {
namespace {
using Clock = std::chrono::steady_clock;

// Idle pooled results kept beyond the one reused; enough for the GUI's and writer's usual
// hold times, small enough that a long writer stall does not pin hundreds of frames.
constexpr std::size_t kIdleResultsKept = 4;
// Initial pool capacity, so the vector itself does not reallocate while the pool warms up.
constexpr std::size_t kPoolReserve = 16;

// The result owns its image buffers: copyTo reuses them once the size matches (no allocation)
// and the source may render its next frame into its own buffer while consumers still read
// this one.
void copyImage(const cv::Mat& from, cv::Mat& to) {
  if (from.empty())
    to.release();
  else
    from.copyTo(to);
}
}  // namespace

Runner::Runner(std::unique_ptr<FrameSource> source, std::unique_ptr<FrameProcessor> processor,
               RunnerOptions options)
    : m_source(std::move(source)), m_processor(std::move(processor)), m_options(options) {
  if (!m_source || !m_processor)
    throw std::invalid_argument("Runner needs a frame source and a frame processor");
  m_pool.reserve(kPoolReserve);
}

Runner::~Runner() {
  stop();
}

void Runner::setFrameSink(FrameSink sink) {
  m_frame_sink = std::move(sink);
}
void Runner::setEventSink(EventSink sink) {
  m_event_sink = std::move(sink);
}

void Runner::start() {
  std::lock_guard lock(m_mutex);
  if (m_worker.joinable()) return;
  m_stop_requested = false;
  m_stats.state = m_paused ? RunnerState::Paused : RunnerState::Running;
  m_worker = std::thread([this] { run(); });
}

void Runner::pause() {
  std::lock_guard lock(m_mutex);
  m_paused = true;
  m_wake.notify_all();
}

void Runner::resume() {
  std::lock_guard lock(m_mutex);
  m_paused = false;
  m_steps_requested = 0;
  m_wake.notify_all();
}

void Runner::step() {
  std::lock_guard lock(m_mutex);
  m_paused = true;
  ++m_steps_requested;
  m_wake.notify_all();
}

void Runner::stop() {
  {
    std::lock_guard lock(m_mutex);
    m_stop_requested = true;
    m_wake.notify_all();
  }
  if (m_worker.joinable()) m_worker.join();
}

void Runner::post(Command command) {
  std::lock_guard lock(m_mutex);
  m_commands.push_back(std::move(command));
  m_wake.notify_all();
}

Runner::ResultPtr Runner::latest() const {
  std::lock_guard lock(m_mutex);
  return m_latest;
}

RunnerStats Runner::stats() const {
  std::lock_guard lock(m_mutex);
  return m_stats;
}

RunnerState Runner::waitUntilNotRunning(double timeout_s) const {
  std::unique_lock lock(m_mutex);
  m_wake.wait_for(lock, std::chrono::duration<double>(timeout_s), [this] {
    const RunnerState state = m_stats.state;
    if (state == RunnerState::Paused) return m_steps_requested == 0;
    return state != RunnerState::Running;
  });
  return m_stats.state;
}

void Runner::publishEvent(RunnerEvent::Kind kind, std::string message) {
  if (m_event_sink) m_event_sink(RunnerEvent{kind, std::move(message)});
}

void Runner::setState(RunnerState state, const std::string& message) {
  std::lock_guard lock(m_mutex);
  m_stats.state = state;
  if (!message.empty()) m_stats.last_message = message;
  m_wake.notify_all();
}

// Runs queued commands with the lock released, so a command may take time without blocking
// callers of post(). Returns false when a stop was requested meanwhile.
bool Runner::applyCommands(std::unique_lock<std::mutex>& lock) {
  while (!m_commands.empty()) {
    Command command = std::move(m_commands.front());
    m_commands.pop_front();
    lock.unlock();
    command(*m_source, *m_processor);
    lock.lock();
  }
  return !m_stop_requested;
}

// A pooled result nobody else holds (use_count() == 1: only the pool), reset for the next
// frame; a new one when all are held. Only the worker hands results out, so once the count
// is 1 no other thread can take a reference to it again. The acquire fence pairs with the
// releasing decrement of the consumer that dropped it last: its reads happen before our writes.
std::shared_ptr<FrameResult> Runner::acquireResult() {
  constexpr std::size_t kNone = static_cast<std::size_t>(-1);
  std::size_t chosen = kNone;
  std::size_t idle = 0;
  for (std::size_t i = 0; i < m_pool.size();) {
    if (m_pool[i].use_count() != 1) {
      ++i;
    } else if (chosen == kNone) {
      chosen = i++;
    } else if (++idle > kIdleResultsKept) {
      // Freed after a stall, never per frame in steady state (nothing is idle then).
      std::swap(m_pool[i], m_pool.back());
      m_pool.pop_back();
    } else {
      ++i;
    }
  }
  if (chosen != kNone) {
#if defined(__SANITIZE_THREAD__)
    // ThreadSanitizer does not model standalone fences (GCC refuses them under -Werror=tsan).
    // A copy of the pointer is an acq_rel increment of the same use count the consumer
    // decremented (libstdc++), which TSan does see as the synchronisation.
    { const std::shared_ptr<FrameResult> sync = m_pool[chosen]; }
#else
    std::atomic_thread_fence(std::memory_order_acquire);
#endif
    m_pool[chosen]->resetForReuse();
    return m_pool[chosen];
  }
  m_pool.push_back(std::make_shared<FrameResult>());
  {
    std::lock_guard lock(m_mutex);
    ++m_stats.result_pool_growths;
  }
  return m_pool.back();
}

// Waits while paused (and no step is asked for), running commands as they arrive; publishes
// the Paused and Resumed events. Returns false when a stop was requested.
bool Runner::waitWhilePaused(bool& was_paused, Pacing& pacing) {
  std::unique_lock lock(m_mutex);
  while (true) {
    if (!applyCommands(lock)) break;
    if (!m_paused || m_steps_requested > 0) break;
    if (!was_paused) {
      was_paused = true;
      m_stats.state = RunnerState::Paused;
      m_wake.notify_all();
      lock.unlock();
      publishEvent(RunnerEvent::Kind::Paused, {});
      lock.lock();
      continue;
    }
    m_wake.wait(lock);
  }
  if (m_stop_requested) return false;
  if (was_paused && !m_paused) {
    was_paused = false;
    pacing.t0 = -1.0;  // restart pacing from now
    lock.unlock();
    publishEvent(RunnerEvent::Kind::Resumed, {});
    lock.lock();
  }
  if (!m_paused) m_stats.state = RunnerState::Running;
  return true;
}

// The source's next frame, restarting a looping source at its end. At the end of the stream or
// on a source failure, sets the state, publishes the event and returns false.
bool Runner::readFrame(StereoFrame& frame, Pacing& pacing) {
  SourceStatus status = m_source->next(frame);
  if (status.state == SourceState::EndOfStream && m_options.loop) {
    status = m_source->restart();
    m_processor->reset();
    pacing.t0 = -1.0;
    m_continuity.restarted = true;
    if (status.state == SourceState::Ok) status = m_source->next(frame);
  }
  if (status.state != SourceState::Ok) {
    const bool end = status.state == SourceState::EndOfStream;
    std::string message = status.message.empty() ? (end ? "end of stream" : "source failed") : status.message;
    setState(end ? RunnerState::Finished : RunnerState::Failed, message);
    publishEvent(end ? RunnerEvent::Kind::EndOfStream : RunnerEvent::Kind::SourceError, message);
    return false;
  }
  return true;
}

// The result's index, time and pass: a looping source's passes continue the previous pass's.
void Runner::stampContinuity(const StereoFrame& frame, FrameResult& result) {
  Continuity& c = m_continuity;
  if (c.restarted) {  // the new pass starts one frame period after the last one ended
    c.restarted = false;
    ++c.loop;
    c.index_offset = c.last_index + 1 - frame.index;
    c.time_offset = c.last_t + c.period - frame.t_s;
  }
  result.index = frame.index + c.index_offset;
  result.t_s = frame.t_s + c.time_offset;
  result.loop = c.loop;
  if (c.last_index >= 0 && result.t_s > c.last_t) c.period = result.t_s - c.last_t;
  if (c.period <= 0.0 && m_source->frameRate() > 0.0) c.period = 1.0 / m_source->frameRate();
  c.last_index = result.index;
  c.last_t = result.t_s;
}

// Runs the processor on the frame. When it throws, sets the state, publishes the event and
// returns false.
bool Runner::processFrame(const StereoFrame& frame, FrameResult& result) {
  try {
    m_processor->process(frame, result);
  } catch (const std::exception& e) {
    const std::string message =
        std::string("processing frame ") + std::to_string(frame.index) + " failed: " + e.what();
    setState(RunnerState::Failed, message);
    publishEvent(RunnerEvent::Kind::ProcessingError, message);
    return false;
  }
  return true;
}

// Puts the result in the mailbox, updates the stats and hands it to the frame sink. Returns the
// number of frames processed so far.
std::int64_t Runner::publishResult(const ResultPtr& published, double elapsed_s) {
  std::int64_t processed = 0;
  {
    std::lock_guard lock(m_mutex);
    m_latest = published;
    if (m_paused && m_steps_requested > 0) --m_steps_requested;  // after the frame, so waiters see it done
    m_wake.notify_all();
    processed = ++m_stats.frames_processed;
    m_stats.last_frame_us = published->timings.total_us;
    // Smoothed rate: exponential average of the instantaneous rate after a short warm-up.
    static constexpr double kSmoothing = 0.1;
    const double instant = 1e6 / std::max(1.0, published->timings.total_us);
    m_stats.rate_fps = processed < 5 ? processed / std::max(elapsed_s, 1e-9)
                                     : (1.0 - kSmoothing) * m_stats.rate_fps + kSmoothing * instant;
  }
  if (m_frame_sink) m_frame_sink(published);
  return processed;
}

// At the frame limit, sets the state, publishes the event and returns true.
bool Runner::frameLimitReached(std::int64_t processed) {
  if (m_options.max_frames > 0 && processed >= m_options.max_frames) {
    setState(RunnerState::Finished, "processed " + std::to_string(processed) + " frames");
    publishEvent(RunnerEvent::Kind::EndOfStream, "frame limit reached");
    return true;
  }
  return false;
}

// Real-time pacing: hold each frame until its timestamp, measured from the first frame.
void Runner::holdUntilDue(const StereoFrame& frame, Clock::time_point frame_start, Pacing& pacing) {
  if (pacing.t0 < 0.0) {
    pacing.t0 = frame.t_s;
    pacing.origin = frame_start;
  }
  const auto due = pacing.origin + std::chrono::duration_cast<Clock::duration>(
                                       std::chrono::duration<double>(frame.t_s - pacing.t0));
  std::unique_lock lock(m_mutex);
  m_wake.wait_until(lock, due, [this] { return m_stop_requested || !m_commands.empty(); });
}

void Runner::run() {
  publishEvent(RunnerEvent::Kind::Started, m_source->describe());
  const Clock::time_point started = Clock::now();
  Pacing pacing{started, -1.0};
  StereoFrame frame;
  bool was_paused = false;
  while (true) {
    if (!waitWhilePaused(was_paused, pacing)) break;

    const Clock::time_point frame_start = Clock::now();
    if (!readFrame(frame, pacing)) break;
    const Clock::time_point after_source = Clock::now();

    std::shared_ptr<FrameResult> result = acquireResult();
    stampContinuity(frame, *result);
    copyImage(frame.left, result->left);
    copyImage(frame.right, result->right);
    result->truth = frame.truth;
    if (!processFrame(frame, *result)) break;
    const Clock::time_point frame_end = Clock::now();
    result->timings.source_us = std::chrono::duration<double, std::micro>(after_source - frame_start).count();
    result->timings.total_us = std::chrono::duration<double, std::micro>(frame_end - frame_start).count();

    ResultPtr published = std::move(result);
    const std::int64_t processed =
        publishResult(published, std::chrono::duration<double>(frame_end - started).count());
    if (frameLimitReached(processed)) break;

    if (m_options.real_time) holdUntilDue(frame, frame_start, pacing);
  }
  {
    std::lock_guard lock(m_mutex);
    if (m_stats.state == RunnerState::Running || m_stats.state == RunnerState::Paused)
      m_stats.state = RunnerState::Stopped;
    m_wake.notify_all();
  }
  publishEvent(RunnerEvent::Kind::Stopped, {});
}

}  // namespace reachlab::pipeline
