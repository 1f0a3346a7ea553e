// The main window's status bar: runner state, pipeline rate, display rate, per-stage
// latency, dropped (coalesced) frames, and the last error in red until the next success.
#pragma once

#include <QStatusBar>
#include <cstdint>

#include "reachlab/pipeline/frame_result.h"

class QLabel;

namespace reachlab::widgets {

struct PipelineStatus {
  QString state;              // "running", "paused", ...
  QString source;             // the source's description
  double pipeline_fps = 0.0;  // frames the worker processed per second
  double display_fps = 0.0;   // frames the GUI showed per second
  std::int64_t frames_processed = 0;
  std::int64_t frames_dropped = 0;  // results the GUI never showed (newer ones replaced them)
  pipeline::StageTimings timings;   // of the frame on screen, microseconds
};

class PipelineStatusBar : public QStatusBar {
  Q_OBJECT
 public:
  explicit PipelineStatusBar(QWidget* parent = nullptr);
  void showStatus(const PipelineStatus& status);
  void showError(const QString& message);  // stays until clearError()
  void clearError();
  QString errorText() const;
  QString rateText() const;

 private:
  QLabel* m_state;
  QLabel* m_rate;
  QLabel* m_latency;
  QLabel* m_dropped;
  QLabel* m_error;
};

}  // namespace reachlab::widgets
