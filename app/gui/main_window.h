// The workstation's main window: lays out the views and panels of reachlab::widgets, builds the
// menus and wires both to the PipelineController. What a frame looks like on screen lives in
// FramePresenter, the reach clouds in ReachDisplay, remembered state in window_settings, the
// per-frame work on the worker.
#pragma once

#include <QElapsedTimer>
#include <QMainWindow>
#include <array>
#include <cstdint>
#include <memory>
#include <optional>
#include <vector>

#include "gui/pipeline_controller.h"
#include "gui/pipeline_factory.h"
#include "gui/result_tap.h"
#include "gui/status_tracker.h"
#include "gui/window_settings.h"
#include "reachlab/ik/scene.h"
#include "reachlab/pipeline/calibration/stereo_calibration.h"
#include "reachlab/sessions/session_types.h"
#include "reachlab/widgets/control_panel.h"

class QAction;
class QMenu;
class QSplitter;
class QTabWidget;
class QTimer;

namespace reachlab::pipeline {
class CollisionStage;
}  // namespace reachlab::pipeline

namespace reachlab::widgets {
class CalibrationFlow;
struct CalibrationOutcome;
class ErgonomicsPanel;
class ErrorBanner;
class ReanalysisPanel;
class RecordingPanel;
class SegmentationPanel;
class SessionPlayer;
class ObstaclePanel;
class ReachPanel;
class RollingChart;
class SolverStatsPanel;
class PipelineStatusBar;
class PredictionPanel;
class SceneView;
class StereoView;
}  // namespace reachlab::widgets

namespace reachlab::app {

class CalibrationWindow;
class FramePresenter;
class LiveErgonomics;
class SessionErgonomics;
class ReachDisplay;
class RetunableSolver;
class SessionWindow;

struct MainWindowOptions {
  bool use_settings = true;  // read and write QSettings (off for tests and screenshots)
  double max_display_fps = 30.0;
};

class MainWindow : public QMainWindow {
  Q_OBJECT
 public:
  explicit MainWindow(const MainWindowOptions& options = {}, QWidget* parent = nullptr);
  ~MainWindow() override;

  // Opens the source and starts it; errors go to the banner and the status bar (false).
  bool openSource(const widgets::SourceRequest& request, std::int64_t max_frames = 0);
  void setViewOptions(const widgets::ViewOptions& options);
  // The obstacles and targets: shown, listed, and sent to the worker as one value.
  void setScene(const ik::Scene& scene);
  const ik::Scene& scene() const { return m_world_scene; }
  // Scene ▸ / the Scene panel's buttons. Each shows what went wrong in the window (the banner
  // names the file, the field and what was expected) and then changes nothing: the current
  // scene, the reach clouds and a running recording stay as they were. False on error.
  // A built-in scene name (behind-cube, side-box, workbench) or a scene file.
  bool loadScene(const QString& name_or_file);
  bool saveScene(const QString& path);
  // The scene the next run starts with (with settings on): a scene file or a built-in name.
  void rememberScene(const QString& name_or_file);
  // Adds an STL/OBJ file as a mesh obstacle; its coordinates × scale are metres in the world.
  bool loadMesh(const QString& path, double scale = 1.0);
  // The error banner over the views plus the status bar's error field.
  void showError(const QString& title, const QString& detail);
  // Takes the chart values and reach samples of every frame the worker processed since the
  // last call (also done with every shown frame and on a timer).
  void drainResults();
  // Shows the frame on screen once more, every layer (display measurements). False when no
  // frame has been shown.
  bool showFrameAgain();
  // What was remembered from the last run (QSettings); empty without settings.
  const RememberedState& remembered() const { return m_remembered; }

  PipelineController& controller() { return m_controller; }
  widgets::ControlPanel& controlPanel() { return *m_panel; }
  widgets::ObstaclePanel& obstaclePanel() { return *m_obstacles; }
  widgets::ReachPanel& reachPanel() { return *m_reach; }
  widgets::StereoView& stereoView(int side) { return *m_stereo[side]; }
  widgets::SceneView& sceneView(int index) { return *m_scene[index]; }
  widgets::PipelineStatusBar& pipelineStatusBar() { return *m_status; }
  widgets::ErrorBanner& errorBanner() { return *m_banner; }
  widgets::RollingChart& errorChart() { return *m_error_chart; }
  widgets::SolverStatsPanel& statsPanel() { return *m_stats; }
  std::int64_t lastShownIndex() const { return m_last_index; }
  // The open pipeline's solvers. They live on the worker: read or change them only inside
  // a Runner command (controller().post). Null when not in the chain.
  RetunableSolver* workerSolver(bool numeric) const { return numeric ? m_numeric_solver : m_analytic_solver; }

  // Session dock: the record toggle, fed with every result of the running pipeline.
  widgets::RecordingPanel& recordingPanel() { return *m_recording; }
  // The Pipeline tab's segmentation: method, empty scene, mask preview (main_window_segmentation.cpp).
  widgets::SegmentationPanel& segmentationPanel() { return *m_segmentation; }
  // The empty scene the open pipeline segments against (a capture or the calibration's).
  const std::optional<pipeline::StereoBackground>& emptyScene() const { return m_background; }
  // Learns the next `frames` pairs as the empty scene (the subject out of view); the outcome
  // comes back to the panel and the status bar.
  void captureEmptyScene(int frames);
  // Session ▸ Open session…: the player with reanalysis and the report, in their own window.
  bool openSession(const QString& path);
  widgets::SessionPlayer& sessionPlayer();
  widgets::ReanalysisPanel& reanalysisPanel();
  QWidget& sessionWindow();
  SessionWindow& sessionWindowPanel() { return *m_session_window; }
  // Ergonomics (issue 18): the control dock's tab (live prediction for a body) and the session
  // window's tab (the ergonomic report), each driven by its controller.
  widgets::PredictionPanel& predictionPanel() { return *m_prediction; }
  widgets::ErgonomicsPanel& ergonomicsPanel() { return *m_ergonomics; }
  LiveErgonomics& liveErgonomics() { return *m_live_ergonomics; }
  SessionErgonomics& sessionErgonomics() { return *m_session_ergonomics; }
  // Brings the control dock's tab holding `page` to the front.
  void showControlTab(QWidget* page);
  // Pipeline ▸ Calibrate…: the guided calibration on the newest frame shown.
  void showCalibration();
  // Runs the source from its start to `frame` (as fast as it goes) and hands that frame to the
  // calibration's skeleton step (the calibration window's frame bar).
  void goToFrame(int frame);
  widgets::CalibrationFlow& calibrationFlow();
  QWidget& calibrationWindow();
  // Reopens the current source with the calibration's skeleton, rig and vision settings.
  void applyCalibration(const widgets::CalibrationOutcome& outcome);
  // What the open pipeline's solvers use.
  const ik::Skeleton& pipelineSkeleton() const { return m_skeleton; }
  // What a recording started now stores (the recording panel asks when it starts).
  sessions::SessionMetadata recordingMetadata() const;

 signals:
  void frameShown(std::int64_t index);

 protected:
  void closeEvent(QCloseEvent* event) override;

 private:
  void buildCentre();
  void buildDocks();
  void connectPanels();
  void buildMenus();
  void buildPipelineMenu(QMenu& menu);
  void buildSceneMenu(QMenu& menu);
  void buildViewMenu(QMenu& menu);
  void buildToolBar();
  void refreshReopenSession();  // Session ▸ Reopen: the remembered session's name, or disabled
  void adoptPipeline(OpenedPipeline& opened);
  // Stops and forgets the open pipeline; the live views say `why` instead of a frame.
  void closePipeline(const QString& why);
  void connectSegmentation();
  void setSegmentationMethod(pipeline::SegmentationMethod method);
  void forgetEmptyScene();
  void onEmptySceneCaptured(const pipeline::ModelFitResult& fit,
                            const pipeline::StereoBackground& background);
  pipeline::StereoSceneModel::CaptureDone emptySceneDone();
  void showFrame(const PipelineController::ResultPtr& result);
  void onRunnerEvent(const pipeline::RunnerEvent& event);
  void onTuning(const widgets::SolverTuning& tuning);
  void updateStatus();
  void onSceneEdited(const ik::Scene& scene);
  void clearReach();
  void exportReach(const QString& path);
  // The worker is running (not paused, finished or stopped): slow layers may wait.
  bool streaming() const;
  void saveScreenshot();
  void restoreSettings();
  void saveSettings() const;

  MainWindowOptions m_options;
  PipelineController m_controller;
  RememberedState m_remembered;
  widgets::SourceRequest m_request;
  std::int64_t m_max_frames = 0;
  // Worker-owned solvers of the open pipeline, only ever touched inside Runner commands.
  RetunableSolver* m_analytic_solver = nullptr;
  RetunableSolver* m_numeric_solver = nullptr;
  pipeline::CollisionStage* m_collision = nullptr;
  PipelineCalibration m_calibrated;  // set by the calibration flow, used by every open
  std::optional<pipeline::StereoCalibration> m_calibration;
  ik::Skeleton m_skeleton;
  std::optional<ik::Skeleton> m_truth_skeleton;  // the source's, for the recording's truth body
  pipeline::PipelineSettings m_settings;
  std::string m_description;
  ik::Scene m_world_scene;
  PipelineController::ResultPtr m_shown;
  std::int64_t m_last_index = -1;
  // The open pipeline's tap (a fresh one per open) and the GUI's buffer it is drained into.
  std::shared_ptr<ResultTap> m_tap;
  std::vector<FrameDigest> m_digests;

  widgets::StereoView* m_stereo[2] = {nullptr, nullptr};
  widgets::SceneView* m_scene[2] = {nullptr, nullptr};
  widgets::ControlPanel* m_panel = nullptr;
  widgets::PipelineStatusBar* m_status = nullptr;
  widgets::ErrorBanner* m_banner = nullptr;
  widgets::RollingChart* m_error_chart = nullptr;
  widgets::RollingChart* m_time_chart = nullptr;
  widgets::SolverStatsPanel* m_stats = nullptr;
  widgets::ObstaclePanel* m_obstacles = nullptr;
  widgets::ReachPanel* m_reach = nullptr;
  widgets::RecordingPanel* m_recording = nullptr;
  widgets::SegmentationPanel* m_segmentation = nullptr;
  std::optional<pipeline::StereoBackground> m_background;
  widgets::PredictionPanel* m_prediction = nullptr;
  widgets::ErgonomicsPanel* m_ergonomics = nullptr;
  QTabWidget* m_control_tabs = nullptr;
  LiveErgonomics* m_live_ergonomics = nullptr;
  SessionErgonomics* m_session_ergonomics = nullptr;
  SessionWindow* m_session_window = nullptr;
  CalibrationWindow* m_calibration_window = nullptr;
  QSplitter* m_vertical = nullptr;
  QSplitter* m_stereo_split = nullptr;
  QSplitter* m_scene_split = nullptr;
  QAction* m_start_action = nullptr;
  QAction* m_pause_action = nullptr;
  QAction* m_step_action = nullptr;
  QAction* m_stop_action = nullptr;
  QAction* m_side_by_side_action = nullptr;
  QAction* m_reset_camera_action = nullptr;
  QAction* m_reopen_session_action = nullptr;
  QTimer* m_status_timer = nullptr;
  std::unique_ptr<FramePresenter> m_presenter;
  std::unique_ptr<ReachDisplay> m_reach_display;

  QElapsedTimer m_since_status;
  StatusTracker m_status_tracker;
};

}  // namespace reachlab::app
