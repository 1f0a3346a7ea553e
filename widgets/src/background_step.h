// The calibration flow's empty-scene step (issue 21): segmentation without a green screen. The
// subject steps out of view, a second of frames is captured and learned into the empty-scene
// model; the step shows what was learned (each camera's mean image and its noise) and the
// silhouette the model gives on the current frame, so the operator judges it before going on.
#pragma once

#include <QString>
#include <QWidget>
#include <array>
#include <opencv2/core.hpp>
#include <optional>
#include <utility>

#include "reachlab/pipeline/settings/pipeline_settings.h"
#include "reachlab/pipeline/vision/scene_background.h"
#include "reachlab/widgets/calibration_frames.h"

class QLabel;
class QPushButton;
class QTimer;

namespace reachlab::widgets {

class StereoView;

class BackgroundStep : public QWidget {
  Q_OBJECT
 public:
  explicit BackgroundStep(QWidget* parent = nullptr);

  void setFrameGrabber(FrameGrabber grabber) { m_grabber = std::move(grabber); }
  void setSettings(const pipeline::PipelineSettings& settings);  // thresholds of the preview

  // Collects `frames` distinct pairs from the grabber (on a timer at ~30 Hz; tests call
  // captureFrame() themselves), then learns them. False (reason shown) without a frame source.
  bool startCapture(int frames = 30);
  // Takes the grabber's current pair into the capture (a repeat of the last one is skipped);
  // learns after the last. False when no frame is available or no capture runs.
  bool captureFrame();
  bool capturing() const { return m_target > 0; }
  void clear();
  // The current frame's silhouette with the learned model (both views).
  void refreshPreview();

  const std::optional<pipeline::StereoBackground>& background() const { return m_background; }
  double subjectFraction(int view) const { return m_fraction[view]; }
  QString statusText() const;

 signals:
  void backgroundLearned(const reachlab::pipeline::StereoBackground& background);
  void backgroundCleared();

 private:
  void finishCapture();
  void showModel();
  void showStatus();

  FrameGrabber m_grabber;
  pipeline::PipelineSettings m_settings;
  pipeline::BackgroundLearner m_learner;
  std::optional<pipeline::StereoBackground> m_background;
  int m_target = 0;  // pairs the running capture wants (0: none)
  int m_misses = 0;  // timer ticks without a new pair
  QString m_last_caption, m_message;
  double m_fraction[2] = {0.0, 0.0};

  QTimer* m_timer;
  std::array<StereoView*, 2> m_views{};
  QLabel* m_status;
  QPushButton* m_capture;
  QPushButton* m_clear;
};

}  // namespace reachlab::widgets
