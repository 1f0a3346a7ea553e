// The workstation's main window: wires the views and panels of reachlab::widgets to the
// PipelineController. Layout, menus, shortcuts and remembered state live here; drawing
// lives in the widgets, the per-frame work on the worker.
#pragma once

#include <QElapsedTimer>
#include <QMainWindow>
#include <array>
#include <atomic>
#include <cstdint>
#include <memory>
#include <mutex>
#include <optional>
#include <vector>

#include "reachlab/ik/reach.h"
#include "reachlab/ik/scene.h"

#include "gui/pipeline_controller.h"
#include "gui/pipeline_factory.h"
#include "reachlab/pipeline/stereo_calibration.h"
#include "reachlab/sessions/session_types.h"
#include "reachlab/widgets/control_panel.h"
#include "reachlab/widgets/image_overlay.h"

class QAction;
class QSplitter;
class QTimer;

namespace reachlab::pipeline {
class CollisionStage;
}  // namespace reachlab::pipeline

namespace reachlab::widgets {
class CalibrationFlow;
struct CalibrationOutcome;
class ErrorBanner;
class ReanalysisPanel;
class RecordingPanel;
class SessionPlayer;
class ObstaclePanel;
class ReachPanel;
class RollingChart;
class SolverStatsPanel;
class PipelineStatusBar;
class SceneView;
class StereoView;
}  // namespace reachlab::widgets

namespace reachlab::app {

class RetunableSolver;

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
  // Adds an STL/OBJ file as a mesh obstacle; its coordinates × scale are metres in the world.
  bool loadMesh(const QString& path, double scale = 1.0);
  // The error banner over the views plus the status bar's error field.
  void showError(const QString& title, const QString& detail);
  widgets::ObstaclePanel& obstaclePanel() { return *m_obstacles; }
  widgets::ReachPanel& reachPanel() { return *m_reach; }
  // Asks the worker for the reach samples added since the last call (also on a timer).
  void pullReachCloud();

  PipelineController& controller() { return m_controller; }
  widgets::ControlPanel& controlPanel() { return *m_panel; }
  widgets::StereoView& stereoView(int side) { return *m_stereo[side]; }
  widgets::SceneView& sceneView(int index) { return *m_scene[index]; }
  widgets::PipelineStatusBar& pipelineStatusBar() { return *m_status; }
  widgets::ErrorBanner& errorBanner() { return *m_banner; }
  widgets::RollingChart& errorChart() { return *m_error_chart; }
  widgets::SolverStatsPanel& statsPanel() { return *m_stats; }
  std::int64_t lastShownIndex() const { return m_last_index; }
  // Shows the frame on screen `repeats` more times, each up to the window's composed image,
  // and returns the CPU milliseconds per showing that every thread of the process spent (run
  // it with the worker idle: its share then is zero). What one displayed frame costs the
  // machine; -1 when no frame has been shown yet.
  double measureDisplayCpuMs(int repeats);
  // The same per view: {"stereo", "3d", "charts", "compose"} -> CPU ms per render of one
  // view (its VTK render plus the window composition it causes); "compose" is a repaint of the
  // window with no VTK render.
  std::vector<std::pair<std::string, double>> measureDisplayBreakdownMs(int repeats);
  // The open pipeline's solvers. They live on the worker: read or change them only inside
  // a Runner command (controller().post). Null when not in the chain.
  RetunableSolver* workerSolver(bool numeric) const { return numeric ? m_numeric_solver : m_analytic_solver; }

  // Session dock: the record toggle, fed with every result of the running pipeline.
  widgets::RecordingPanel& recordingPanel() { return *m_recording; }
  // Session ▸ Open session…: the player with reanalysis and the report, in their own window.
  bool openSession(const QString& path);
  widgets::SessionPlayer& sessionPlayer() { return *m_player; }
  widgets::ReanalysisPanel& reanalysisPanel() { return *m_reanalysis; }
  QWidget& sessionWindow() { return *m_session_window; }
  // Pipeline ▸ Calibrate…: the guided calibration on the newest frame shown.
  void showCalibration();
  widgets::CalibrationFlow& calibrationFlow() { return *m_calibration_flow; }
  QWidget& calibrationWindow() { return *m_calibration_window; }
  // Reopens the current source with the calibration's skeleton, rig and vision settings.
  void applyCalibration(const widgets::CalibrationOutcome& outcome);
  // What the open pipeline's solvers use.
  const ik::Skeleton& pipelineSkeleton() const { return m_skeleton; }

 signals:
  void frameShown(std::int64_t index);

 protected:
  void closeEvent(QCloseEvent* event) override;

 private:
  void buildMenus();
  void buildSessionWindows();
  sessions::SessionMetadata recordingMetadata() const;
  void showFrame(const PipelineController::ResultPtr& result);
  void onRunnerEvent(const pipeline::RunnerEvent& event);
  void onTuning(const widgets::SolverTuning& tuning);
  void onCursor(int side, double u_px, double v_px);
  void clearCursor();
  void updateStatus();
  void applyLayout();
  void onSceneEdited(const ik::Scene& scene);
  // Null when `scene` can be checked against (the same test the worker's stage makes), else why not.
  static std::optional<std::string> unusableScene(const ik::Scene& scene);
  void addReachSamples(int generation, const std::vector<ik::ReachSample>& analytic,
                       const std::vector<ik::ReachSample>& numeric);
  void showReach();
  // The worker is running (not paused, finished or stopped): slow layers may wait.
  bool streaming() const;
  void saveScreenshot();
  void restoreSettings();
  void saveSettings() const;

  MainWindowOptions m_options;
  PipelineController m_controller;
  widgets::SourceRequest m_request;
  std::int64_t m_max_frames = 0;
  std::optional<pipeline::StereoCalibration> m_calibration;
  // Worker-owned solvers of the open pipeline, only ever touched inside Runner commands.
  RetunableSolver* m_analytic_solver = nullptr;
  RetunableSolver* m_numeric_solver = nullptr;
  pipeline::CollisionStage* m_collision = nullptr;
  PipelineCalibration m_calibrated;  // set by the calibration flow, used by every open
  ik::Skeleton m_skeleton;
  pipeline::PipelineSettings m_settings;
  std::string m_description;
  ik::Scene m_world_scene;
  // Per-frame obstacle contact flags (kept to reuse their storage): either solver, each solver.
  std::vector<bool> m_colliding_any, m_colliding_analytic, m_colliding_numeric;
  std::array<std::unique_ptr<ik::ReachCloud>, 2> m_clouds;  // GUI copies, per SolverKind
  int m_cloud_generation = 0;  // bumps when the clouds are cleared or the pipeline changes
  widgets::ViewOptions m_view;
  PipelineController::ResultPtr m_shown;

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
  QWidget* m_session_window = nullptr;
  widgets::SessionPlayer* m_player = nullptr;
  widgets::ReanalysisPanel* m_reanalysis = nullptr;
  QWidget* m_calibration_window = nullptr;
  widgets::CalibrationFlow* m_calibration_flow = nullptr;
  QSplitter* m_vertical = nullptr;
  QSplitter* m_stereo_split = nullptr;
  QSplitter* m_scene_split = nullptr;
  QAction* m_pause_action = nullptr;
  QAction* m_side_by_side_action = nullptr;
  QTimer* m_status_timer = nullptr;
  widgets::ImageOverlay m_overlay;  // reused per frame
  std::int64_t m_last_index = -1;
  // The charts and the reach envelope change slowly and cost a full VTK render (a contour)
  // each: redrawn at a few Hz while frames stream, and always once the stream stops.
  QElapsedTimer m_since_charts;
  // Chart samples of every processed frame, written by the worker (controller tap), drained by
  // showFrame: a fixed ring, so the worker neither allocates nor waits for the display.
  struct ChartSample {
    std::int64_t index = 0;
    double error_mm[2] = {0.0, 0.0};  // analytic, numeric (NaN: nothing to compare with)
    double time_us[2] = {0.0, 0.0};
  };
  static constexpr std::size_t kChartRing = 512;
  std::mutex m_chart_mutex;
  std::array<ChartSample, kChartRing> m_chart_ring;
  std::uint64_t m_chart_written = 0, m_chart_read = 0;  // guarded by m_chart_mutex
  void drainChartSamples();
  // Installs the worker's per-frame tap (chart samples, source frame gaps) for the next open.
  void installResultTap();
  struct SourceGaps {
    std::atomic<std::int64_t> missing{0};
    std::int64_t last_index = -1;  // worker thread only
  };
  std::shared_ptr<SourceGaps> m_source_gaps;
  QElapsedTimer m_since_envelope;
  QElapsedTimer m_since_status;
  // For the rates in the status bar: counts at the previous status tick.
  std::int64_t m_prev_processed = 0, m_prev_shown = 0;
  double m_pipeline_fps = 0.0, m_display_fps = 0.0;
  qint64 m_prev_tick_ms = 0;
};

}  // namespace reachlab::app
