// The guided calibration flow (a dedicated mode of the workstation): 1 stereo rig, 2 chroma
// key, 3 empty scene (segmentation without a green screen), 4 skin, 5 skeleton, 6 apply. Each step keeps its
// result, can be saved and reloaded, and the last step hands everything to the app, which initialises both
// solvers with it.
#pragma once

#include <QWidget>
#include <optional>

#include "reachlab/ik/skeleton.h"
#include "reachlab/pipeline/calibration/stereo_calibration.h"
#include "reachlab/pipeline/settings/pipeline_settings.h"
#include "reachlab/pipeline/vision/scene_background.h"
#include "reachlab/widgets/calibration_frames.h"

class QLabel;
class QListWidget;
class QPushButton;
class QStackedWidget;

namespace reachlab::widgets {

class BackgroundStep;
class ChromaKeyStep;
class SkeletonCalibrationStep;
class SkinSamplingStep;
class StereoCalibrationStep;

// What the flow produced: the app builds the solvers' FramePipeline from it.
struct CalibrationOutcome {
  pipeline::StereoCalibration calibration;
  pipeline::PipelineSettings settings;  // with the learned chroma key and skin model
  ik::CalibrationJoints joints;
  ik::Skeleton skeleton;
  // The empty scene when one was learned (settings.segmentation.method is then EmptyScene).
  std::optional<pipeline::StereoBackground> background;
};

enum class CalibrationStepId : int { Stereo = 0, ChromaKey, Background, Skin, Skeleton, Apply };
inline constexpr int kCalibrationStepCount = 6;

class CalibrationFlow : public QWidget {
  Q_OBJECT
 public:
  explicit CalibrationFlow(QWidget* parent = nullptr);

  // The frames every step works on; the skeleton step freezes one when it is opened (or on
  // "Use the current frame").
  void setFrameGrabber(FrameGrabber grabber);
  // Starting values (e.g. the source's calibration, the running pipeline's settings).
  void setCalibration(const pipeline::StereoCalibration& calib, const QString& origin);
  void setSettings(const pipeline::PipelineSettings& settings);

  void showStep(CalibrationStepId step);
  CalibrationStepId currentStep() const;
  // Freezes the current frame in the skeleton step. False when no frame is available.
  bool grabSkeletonFrame();
  // Emits calibrationApplied when a calibration and an accepted skeleton exist; otherwise
  // says what is missing (summaryText) and returns false.
  bool apply();

  // Saves/loads the vision settings (PipelineSettings JSON, see pipeline_settings.h).
  bool saveSettings(const QString& path);
  bool loadSettings(const QString& path);

  const std::optional<pipeline::StereoCalibration>& calibration() const { return m_calib; }
  const pipeline::PipelineSettings& settings() const { return m_settings; }
  const std::optional<ik::Skeleton>& skeleton() const { return m_skeleton; }
  const std::optional<pipeline::StereoBackground>& background() const { return m_background; }
  QString summaryText() const;

  StereoCalibrationStep* stereoStep() const { return m_stereo; }
  ChromaKeyStep* chromaKeyStep() const { return m_chroma; }
  BackgroundStep* backgroundStep() const { return m_background_step; }
  SkinSamplingStep* skinStep() const { return m_skin; }
  SkeletonCalibrationStep* skeletonStep() const { return m_skeleton_step; }

 signals:
  void calibrationApplied(const reachlab::widgets::CalibrationOutcome& outcome);
  // The skeleton step now works on this frame (`caption` says which).
  void skeletonFrameTaken(const QString& caption);

 private:
  // The parts of the constructor.
  void addStepPages();
  QWidget* buildApplyPage();
  void connectSteps();
  void refreshSummary();
  void settingsEdited(const pipeline::PipelineSettings& settings);

  FrameGrabber m_grabber;
  std::optional<pipeline::StereoCalibration> m_calib;
  pipeline::PipelineSettings m_settings;
  std::optional<ik::CalibrationJoints> m_joints;
  std::optional<ik::Skeleton> m_skeleton;
  std::optional<pipeline::StereoBackground> m_background;
  bool m_chroma_learned = false, m_skin_trained = false;
  bool m_skeleton_frame_taken = false;  // the skeleton step has its still frame
  QString m_message;

  QListWidget* m_steps;
  QStackedWidget* m_pages;
  StereoCalibrationStep* m_stereo;
  ChromaKeyStep* m_chroma;
  BackgroundStep* m_background_step;
  SkinSamplingStep* m_skin;
  SkeletonCalibrationStep* m_skeleton_step;
  QLabel* m_summary;
  QPushButton* m_apply;
};

}  // namespace reachlab::widgets
