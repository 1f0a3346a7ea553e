// The per-frame loop on its own thread: pull a stereo frame from the source, run the frame
// processor (vision → IK → collision → reach), publish the result to a latest-value mailbox
// (GUI) and to an every-frame sink (session writer). Commands arrive as values between frames.
// Results are recycled from a small pool, so the loop does not allocate after warm-up.
#pragma once

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <deque>
#include <functional>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "reachlab/pipeline/frame/frame_result.h"
#include "reachlab/pipeline/sources/frame_source.h"

namespace reachlab::pipeline {

// Everything one frame goes through after the source. Implementations own their workspaces
// and are only ever called from the runner's worker thread.
class FrameProcessor {
 public:
  virtual ~FrameProcessor() = default;
  // Fills `result` for `frame` (index, time, images and truth are already copied in; every
  // other field is at its default value, vectors empty, even when the result is recycled).
  // May throw only for programmer errors; the runner then stops and reports it.
  virtual void process(const StereoFrame& frame, FrameResult& result) = 0;
  // Called after the source restarts (loop, seek to start): drop tracking history.
  virtual void reset() {}
};

enum class RunnerState { Idle, Running, Paused, Finished, Failed, Stopped };

struct RunnerEvent {
  enum class Kind { Started, Paused, Resumed, EndOfStream, SourceError, ProcessingError, Stopped };
  Kind kind = Kind::Started;
  std::string message;  // what happened, for the status bar / stderr
};

struct RunnerOptions {
  bool real_time = true;        // pace frames to the source's timestamps (false: as fast as possible)
  bool loop = false;            // restart the source at its end (index and time continue)
  std::int64_t max_frames = 0;  // stop after this many processed frames (0: no limit)
};

struct RunnerStats {
  std::int64_t frames_processed = 0;
  double rate_fps = 0.0;       // processed frames per second, smoothed
  double last_frame_us = 0.0;  // wall time of the last process() call
  RunnerState state = RunnerState::Idle;
  std::string last_message;  // the last error or end-of-stream message
  // Results the runner has allocated: it makes a new one only when every pooled result is
  // still held by a consumer (mailbox, GUI, writer queue), so this settles after warm-up.
  std::int64_t result_pool_growths = 0;
};

class Runner {
 public:
  // A published result is never written again while anyone holds it. Consumers keep it as a
  // shared_ptr (never a weak_ptr: the runner recycles a result once its use count says only
  // the pool holds it, which a weak_ptr could contradict by locking afterwards).
  using ResultPtr = std::shared_ptr<const FrameResult>;
  // Called on the worker thread with every result, in order. Must not block (queue and return).
  using FrameSink = std::function<void(const ResultPtr&)>;
  // Called on the worker thread for state changes and errors. Must not block.
  using EventSink = std::function<void(const RunnerEvent&)>;
  // Applied on the worker thread at the next frame boundary (settings changes, scene edits).
  using Command = std::function<void(FrameSource&, FrameProcessor&)>;

  Runner(std::unique_ptr<FrameSource> source, std::unique_ptr<FrameProcessor> processor,
         RunnerOptions options = {});
  ~Runner();  // stops and joins the worker
  Runner(const Runner&) = delete;
  Runner& operator=(const Runner&) = delete;

  // Sinks are set before start(); each may be empty.
  void setFrameSink(FrameSink sink);
  void setEventSink(EventSink sink);

  void start();  // starts the worker in the Running state (no-op when already started)
  void pause();  // stops pulling frames after the current one
  void resume();
  void step();                 // when paused: process exactly one more frame
  void stop();                 // stops and joins; safe to call twice
  void post(Command command);  // thread-safe; runs between frames, also while paused

  ResultPtr latest() const;   // newest published result (nullptr before the first)
  RunnerStats stats() const;  // thread-safe snapshot
  // Blocks until the worker is no longer Running (finished, failed, stopped, paused) or the
  // timeout passes; returns the state then. For tests and the CLI.
  RunnerState waitUntilNotRunning(double timeout_s) const;

 private:
  // Real-time pacing: frame timestamps are measured from the first paced frame (t0 < 0: the
  // next frame starts the pacing again, after a pause or a loop restart).
  struct Pacing {
    std::chrono::steady_clock::time_point origin;
    double t0 = -1.0;
  };

  void run();
  // The steps of one pass of run()'s loop, in order (see their definitions for what ends it).
  bool waitWhilePaused(bool& was_paused, Pacing& pacing);
  bool readFrame(StereoFrame& frame, Pacing& pacing);
  void stampContinuity(const StereoFrame& frame, FrameResult& result);
  bool processFrame(const StereoFrame& frame, FrameResult& result);
  std::int64_t publishResult(const ResultPtr& published, double elapsed_s);
  bool frameLimitReached(std::int64_t processed);
  void holdUntilDue(const StereoFrame& frame, std::chrono::steady_clock::time_point frame_start,
                    Pacing& pacing);
  bool applyCommands(std::unique_lock<std::mutex>& lock);
  void publishEvent(RunnerEvent::Kind kind, std::string message);
  void setState(RunnerState state, const std::string& message);
  std::shared_ptr<FrameResult> acquireResult();

  std::unique_ptr<FrameSource> m_source;
  std::unique_ptr<FrameProcessor> m_processor;
  RunnerOptions m_options;
  FrameSink m_frame_sink;
  EventSink m_event_sink;

  mutable std::mutex m_mutex;
  mutable std::condition_variable m_wake;
  std::deque<Command> m_commands;
  bool m_paused = false;
  bool m_stop_requested = false;
  int m_steps_requested = 0;
  RunnerStats m_stats;
  ResultPtr m_latest;
  // Worker thread only. Unbounded on purpose: a consumer that holds every result (a stalled
  // writer queue) gets a new one per frame, as before the pool; idle results beyond a few are
  // freed again (acquireResult) so a stall does not pin its memory for the rest of the run.
  std::vector<std::shared_ptr<FrameResult>> m_pool;
  std::thread m_worker;
  // Worker thread only: a looping source's passes continue the previous pass's index and time.
  struct Continuity {
    std::int32_t loop = 0;
    std::int64_t index_offset = 0, last_index = -1;
    double time_offset = 0.0, last_t = 0.0, period = 0.0;
    bool restarted = false;  // the next frame is the first of a new pass
  } m_continuity;
};

}  // namespace reachlab::pipeline
