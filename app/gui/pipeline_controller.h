// The only code that knows both Qt and the pipeline Runner: owns the Runner, hands the
// newest result to the GUI thread (coalescing: at most one queued delivery pending, stale
// results dropped), forwards runner events, and sends commands to the worker as values.
#pragma once

#include <QElapsedTimer>
#include <QObject>
#include <atomic>
#include <chrono>
#include <cstdint>
#include <memory>

#include "reachlab/pipeline/runner.h"

namespace reachlab::app {

class PipelineController : public QObject {
  Q_OBJECT
 public:
  using ResultPtr = pipeline::Runner::ResultPtr;

  explicit PipelineController(QObject* parent = nullptr);
  ~PipelineController() override;  // stops and joins the worker

  // Replaces the current pipeline: the old worker is stopped and joined first. Throws what
  // the Runner constructor throws (std::invalid_argument for a missing source/processor).
  void open(std::unique_ptr<pipeline::FrameSource> source,
            std::unique_ptr<pipeline::FrameProcessor> processor, pipeline::RunnerOptions options,
            bool start_now = true);
  void close();  // stops and joins; no-op when nothing is open
  bool isOpen() const { return m_runner != nullptr; }

  void start();
  void pause();
  void resume();
  void togglePause();
  void step();
  void stop();
  bool paused() const;
  // Every result also goes to `sink` on the worker thread (the session recorder), so it must
  // not block. Taken by the next open(): the running worker keeps the sink it started with.
  void setResultSink(pipeline::Runner::FrameSink sink) { m_result_sink = std::move(sink); }
  // Runs `command` on the worker at the next frame boundary; false when nothing is open.
  bool post(pipeline::Runner::Command command);

  pipeline::RunnerStats stats() const;
  std::int64_t framesPublished() const { return m_published.load(); }
  std::int64_t framesShown() const { return m_shown; }
  std::int64_t framesDropped() const { return std::max<std::int64_t>(0, m_published.load() - m_shown); }
  // Worker throughput over the frames published so far: (n-1) / (t_last - t_first).
  double publishedRate() const;
  // The display never runs faster than this (seconds between frames; 0: as fast as results come).
  void setMinimumDisplayInterval(double seconds) { m_min_display_interval_s = seconds; }
  // Shows the newest result now if it has not been shown (used before a screenshot).
  void flush();

 signals:
  void frameReady(const reachlab::pipeline::Runner::ResultPtr& result);
  void runnerEvent(const reachlab::pipeline::RunnerEvent& event);

 private:
  void onPublished();           // worker thread: must not block
  void lowerDisplayPriority();  // GUI thread: everything but the worker yields to it
  void deliver();               // GUI thread

  std::unique_ptr<pipeline::Runner> m_runner;
  pipeline::Runner::FrameSink m_result_sink;
  std::atomic<bool> m_pending{false};
  std::atomic<std::int64_t> m_published{0};
  std::atomic<std::int64_t> m_first_publish_ns{0}, m_last_publish_ns{0};
  std::int64_t m_shown = 0;
  std::int64_t m_last_shown_index = -1;
  ResultPtr m_last_shown;  // held, so a new result can never reuse its address
  int m_generation = 0;    // bumps on open(): queued calls from an older runner are ignored
  bool m_paused = false;
  double m_min_display_interval_s = 0.0;
  QElapsedTimer m_since_display;
  std::atomic<long> m_worker_tid{0};
};

}  // namespace reachlab::app
