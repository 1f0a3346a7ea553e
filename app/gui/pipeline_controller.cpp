#include "gui/pipeline_controller.h"

#include <QMetaObject>
#include <QTimer>
#include <algorithm>

#include "gui/metatypes.h"
#include "gui/thread_priority.h"

namespace reachlab::app {
PipelineController::PipelineController(QObject* parent) : QObject(parent) {
  registerMetatypes();
  keepStartPriority();  // before the first worker lowers the GUI thread's priority
}

PipelineController::~PipelineController() {
  close();
}

void PipelineController::open(std::unique_ptr<pipeline::FrameSource> source,
                              std::unique_ptr<pipeline::FrameProcessor> processor,
                              pipeline::RunnerOptions options, bool start_now) {
  close();
  auto runner = std::make_unique<pipeline::Runner>(std::move(source), std::move(processor), options);
  const int generation = ++m_generation;
  m_meter.reset();
  m_shown = 0;
  m_last_shown_index = -1;
  m_last_shown.reset();
  m_pending = false;
  m_display_cost_s = 0.0;
  m_paused = !start_now;
  // Worker thread: forward every result (recording), count, and post one delivery unless one
  // is already pending. The forward sink is copied so the GUI can replace it for the next open.
  runner->setFrameSink([this, forward = m_result_sink, tap = m_tap](const ResultPtr& result) {
    if (tap) tap(*result);
    if (forward) forward(result);
    onPublished();
  });
  // Events are rare: each one is queued to the GUI thread as a value.
  runner->setEventSink([this, generation](const pipeline::RunnerEvent& event) {
    QMetaObject::invokeMethod(
        this,
        [this, generation, event] {
          if (generation == m_generation) emit runnerEvent(event);
        },
        Qt::QueuedConnection);
  });
  m_runner = std::move(runner);
  // The worker reports its thread id; from then on the GUI's threads run below it.
  m_worker_tid = 0;
  m_runner->post([this, generation](pipeline::FrameSource&, pipeline::FrameProcessor&) {
    m_worker_tid = currentThreadId();
    QMetaObject::invokeMethod(
        this,
        [this, generation] {
          if (generation == m_generation) lowerDisplayPriority();
        },
        Qt::QueuedConnection);
  });
  if (!start_now) m_runner->pause();
  // Not from this (lowered) thread: the worker would inherit its nice value.
  runAtStartPriority([this] { m_runner->start(); });
}

void PipelineController::close() {
  if (!m_runner) return;
  m_runner->stop();  // joins: no sink call runs after this line
  m_runner.reset();
  ++m_generation;
  m_last_shown.reset();
}

void PipelineController::onPublished() {
  m_meter.onPublished();
  if (!m_pending.exchange(true))
    QMetaObject::invokeMethod(
        this, [this] { deliver(); }, Qt::QueuedConnection);
}

void PipelineController::deliver() {
  if (!m_runner) {
    m_pending = false;
    return;
  }
  const double budget_interval_s =
      m_display_budget > 0.0 && m_display_budget < 1.0 ? m_display_cost_s / m_display_budget : 0.0;
  const double min_interval_s = std::max(m_min_display_interval_s, budget_interval_s);
  if (min_interval_s > 0.0 && m_since_display.isValid()) {
    const double elapsed_s = m_since_display.nsecsElapsed() * 1e-9;
    if (elapsed_s < min_interval_s) {
      // Too soon: keep the flag set (the worker posts nothing more) and come back later.
      const int wait_ms = static_cast<int>((min_interval_s - elapsed_s) * 1000.0) + 1;
      QTimer::singleShot(wait_ms, this, [this] { deliver(); });
      return;
    }
  }
  // Clear the flag before reading, so a result published after the read posts again.
  m_pending = false;
  ResultPtr result = m_runner->latest();
  if (!result || result == m_last_shown) return;  // nothing new: a stale call
  m_last_shown = result;
  m_last_shown_index = result->index;
  ++m_shown;
  m_since_display.start();
  if (m_shown % 64 == 1) lowerDisplayPriority();  // threads created since (a new GL context)
  emit frameReady(result);
  // The cost ends when the event loop gets back here: after the paint events the renders
  // queued (Qt composes the GL widgets into the window then). Smoothed, so one slow frame (a
  // first render, a resize) does not stall the display.
  QTimer::singleShot(0, this, [this, generation = m_generation] {
    if (generation != m_generation) return;
    const double cost_s = m_since_display.nsecsElapsed() * 1e-9;
    m_display_cost_s = m_display_cost_s <= 0.0 ? cost_s : 0.8 * m_display_cost_s + 0.2 * cost_s;
  });
}

void PipelineController::lowerDisplayPriority() {
  if (m_worker_tid.load() != 0) deprioritiseAllBut(m_worker_tid.load());
}

void PipelineController::flush() {
  if (!m_runner) return;
  ResultPtr result = m_runner->latest();
  if (!result || result == m_last_shown) return;
  m_last_shown = result;
  m_last_shown_index = result->index;
  ++m_shown;
  m_since_display.start();
  emit frameReady(result);
}

void PipelineController::start() {
  if (!m_runner) return;
  runAtStartPriority([this] { m_runner->start(); });
  m_runner->resume();
  m_paused = false;
}
void PipelineController::pause() {
  if (!m_runner) return;
  m_runner->pause();
  m_paused = true;
}
void PipelineController::resume() {
  if (!m_runner) return;
  m_runner->resume();
  m_paused = false;
}
void PipelineController::togglePause() {
  m_paused ? resume() : pause();
}
void PipelineController::step() {
  if (!m_runner) return;
  m_runner->step();
  m_paused = true;
}
void PipelineController::stop() {
  if (m_runner) m_runner->stop();
}
bool PipelineController::paused() const {
  return m_paused;
}

bool PipelineController::post(pipeline::Runner::Command command) {
  if (!m_runner) return false;
  m_runner->post(std::move(command));
  return true;
}

pipeline::RunnerStats PipelineController::stats() const {
  return m_runner ? m_runner->stats() : pipeline::RunnerStats{};
}

}  // namespace reachlab::app
