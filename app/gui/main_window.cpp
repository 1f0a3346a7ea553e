#include "gui/main_window.h"

#include <QAction>
#include <QApplication>
#include <QCloseEvent>
#include <QDateTime>
#include <QDir>
#include <QDockWidget>
#include <QFileDialog>
#include <QFileInfo>
#include <QKeySequence>
#include <QMenuBar>
#include <QMessageBox>
#include <QScrollArea>
#include <QSettings>
#include <QSplitter>
#include <QTabWidget>
#include <QTimer>
#include <QToolBar>
#include <QVBoxLayout>
#include <functional>
#include <limits>
#include <vector>

#include "gui/pipeline_factory.h"
#include "gui/rate_meter.h"
#include "gui/rendering.h"
#include "reachlab/ik/collision.h"
#include "reachlab/pipeline/collision_stage.h"
#include "reachlab/pipeline/scene_file.h"
#include "reachlab/sessions/session_exports.h"
#include "reachlab/widgets/calibration_flow.h"
#include "reachlab/widgets/epipolar.h"
#include "reachlab/widgets/error_banner.h"
#include "reachlab/widgets/obstacle_panel.h"
#include "reachlab/widgets/overlay_builder.h"
#include "reachlab/widgets/pipeline_status_bar.h"
#include "reachlab/widgets/posture_comparison.h"
#include "reachlab/widgets/reach_panel.h"
#include "reachlab/widgets/reanalysis_panel.h"
#include "reachlab/widgets/recording_panel.h"
#include "reachlab/widgets/rolling_chart.h"
#include "reachlab/widgets/scene_view.h"
#include "reachlab/widgets/session_player.h"
#include "reachlab/widgets/skeleton_bones.h"
#include "reachlab/widgets/solver_stats_panel.h"
#include "reachlab/widgets/stereo_view.h"

namespace reachlab::app {
namespace {

// How often the charts and the reach envelope are redrawn while frames stream.
constexpr qint64 kSlowLayerIntervalMs = 250;
constexpr qint64 kEnvelopeIntervalMs = 1000;
constexpr qint64 kStatusIntervalMs = 1000;

QString stateName(pipeline::RunnerState state) {
  switch (state) {
    case pipeline::RunnerState::Idle:
      return "idle";
    case pipeline::RunnerState::Running:
      return "running";
    case pipeline::RunnerState::Paused:
      return "paused";
    case pipeline::RunnerState::Finished:
      return "finished";
    case pipeline::RunnerState::Failed:
      return "failed";
    case pipeline::RunnerState::Stopped:
      return "stopped";
  }
  return {};
}

}  // namespace

MainWindow::MainWindow(const MainWindowOptions& options, QWidget* parent)
    : QMainWindow(parent), m_options(options), m_controller(this) {
  configureRenderingForThisMachine();  // before the first VTK view
  setWindowTitle("ReachLab");
  setObjectName("MainWindow");
  m_controller.setMinimumDisplayInterval(options.max_display_fps > 0 ? 1.0 / options.max_display_fps : 0.0);

  // Centre: banner, the stereo pair on top, the 3D view(s) below.
  auto* central = new QWidget(this);
  auto* central_layout = new QVBoxLayout(central);
  central_layout->setContentsMargins(4, 4, 4, 0);
  central_layout->setSpacing(4);
  m_banner = new widgets::ErrorBanner(central);
  central_layout->addWidget(m_banner);
  m_vertical = new QSplitter(Qt::Vertical, central);
  m_stereo_split = new QSplitter(Qt::Horizontal, m_vertical);
  m_stereo[0] = new widgets::StereoView("Left camera", m_stereo_split);
  m_stereo[1] = new widgets::StereoView("Right camera", m_stereo_split);
  m_scene_split = new QSplitter(Qt::Horizontal, m_vertical);
  m_scene[0] = new widgets::SceneView("3D · analytic (orange) + numeric (cyan)", m_scene_split);
  m_scene[1] = new widgets::SceneView("3D · numeric", m_scene_split);
  m_scene[1]->shareCameraWith(*m_scene[0]);
  m_vertical->setStretchFactor(0, 4);
  m_vertical->setStretchFactor(1, 5);
  central_layout->addWidget(m_vertical, 1);
  setCentralWidget(central);

  // Left dock: the control panel.
  m_panel = new widgets::ControlPanel;
  m_panel->setSourceKinds(availableSourceKinds(), builtinMotions());
  m_panel->setTuningEnabled(false, false);  // enabled once a pipeline with solvers is open
  auto* scroll = new QScrollArea;
  scroll->setWidget(m_panel);
  scroll->setWidgetResizable(true);
  scroll->setFrameShape(QFrame::NoFrame);
  m_obstacles = new widgets::ObstaclePanel;
  m_reach = new widgets::ReachPanel;
  auto* tabs = new QTabWidget;
  tabs->addTab(scroll, "Pipeline");
  tabs->addTab(m_obstacles, "Scene");
  tabs->addTab(m_reach, "Reach");
  auto* dock = new QDockWidget("Controls", this);
  dock->setObjectName("ControlsDock");
  dock->setWidget(tabs);
  dock->setFeatures(QDockWidget::DockWidgetMovable | QDockWidget::DockWidgetFloatable);
  addDockWidget(Qt::LeftDockWidgetArea, dock);
  resizeDocks({dock}, {300}, Qt::Horizontal);

  // Right dock: the side-by-side comparison numbers.
  auto* comparison = new QWidget;
  auto* comparison_layout = new QVBoxLayout(comparison);
  comparison_layout->setContentsMargins(2, 2, 2, 2);
  const std::vector<widgets::ChartSeries> series = {{"analytic", widgets::colours::kAnalytic},
                                                    {"numeric", widgets::colours::kNumeric}};
  m_error_chart =
      new widgets::RollingChart("Wrist error (worse hand)", "frame", "mm", series, 300, comparison);
  m_time_chart = new widgets::RollingChart("Solve time per frame", "frame", "µs", series, 300, comparison);
  m_stats = new widgets::SolverStatsPanel(comparison);
  comparison_layout->addWidget(m_error_chart, 1);
  comparison_layout->addWidget(m_time_chart, 1);
  comparison_layout->addWidget(m_stats);
  auto* comparison_dock = new QDockWidget("Comparison", this);
  comparison_dock->setObjectName("ComparisonDock");
  comparison_dock->setWidget(comparison);
  comparison_dock->setFeatures(QDockWidget::DockWidgetMovable | QDockWidget::DockWidgetFloatable |
                               QDockWidget::DockWidgetClosable);
  addDockWidget(Qt::RightDockWidgetArea, comparison_dock);
  resizeDocks({comparison_dock}, {380}, Qt::Horizontal);

  // Left dock, below the controls: recording. The controller forwards every result to the
  // panel's sink on the worker; the sink only queues, the session writer's thread writes.
  m_recording = new widgets::RecordingPanel;
  m_recording->setMetadataProvider([this] { return recordingMetadata(); });
  m_controller.setResultSink(m_recording->sink());
  // Worker thread, every frame: the chart values into the ring (the lock is held for a copy).
  installResultTap();
  auto* session_dock = new QDockWidget("Session", this);
  session_dock->setObjectName("SessionDock");
  session_dock->setWidget(m_recording);
  session_dock->setFeatures(QDockWidget::DockWidgetMovable | QDockWidget::DockWidgetFloatable |
                            QDockWidget::DockWidgetClosable);
  addDockWidget(Qt::LeftDockWidgetArea, session_dock);

  m_status = new widgets::PipelineStatusBar(this);
  setStatusBar(m_status);

  buildSessionWindows();
  buildMenus();

  connect(&m_controller, &PipelineController::frameReady, this, &MainWindow::showFrame);
  connect(&m_controller, &PipelineController::runnerEvent, this, &MainWindow::onRunnerEvent);
  connect(m_panel, &widgets::ControlPanel::sourceRequested, this,
          [this](const widgets::SourceRequest& r) { openSource(r); });
  connect(m_panel, &widgets::ControlPanel::tuningChanged, this, &MainWindow::onTuning);
  connect(m_panel, &widgets::ControlPanel::viewOptionsChanged, this, &MainWindow::setViewOptions);
  for (int side = 0; side < 2; ++side) {
    connect(m_stereo[side], &widgets::StereoView::cursorMoved, this,
            [this, side](double u, double v) { onCursor(side, u, v); });
    connect(m_stereo[side], &widgets::StereoView::cursorLeft, this, &MainWindow::clearCursor);
  }

  connect(m_obstacles, &widgets::ObstaclePanel::sceneEdited, this, &MainWindow::onSceneEdited);
  connect(m_obstacles, &widgets::ObstaclePanel::selectionChanged, this, [this](int index) {
    m_scene[0]->setEditedObstacle(index);
    m_scene[0]->render();
  });
  connect(m_scene[0], &widgets::SceneView::obstacleEdited, m_obstacles,
          &widgets::ObstaclePanel::updateObstacle);
  connect(m_obstacles, &widgets::ObstaclePanel::loadSceneRequested, this,
          [this](const QString& path) { loadScene(path); });
  connect(m_obstacles, &widgets::ObstaclePanel::saveSceneRequested, this,
          [this](const QString& path) { saveScene(path); });
  connect(m_obstacles, &widgets::ObstaclePanel::loadMeshRequested, this,
          [this](const QString& path, double scale) { loadMesh(path, scale); });
  connect(m_reach, &widgets::ReachPanel::displayChanged, this, &MainWindow::showReach);
  connect(m_reach, &widgets::ReachPanel::clearRequested, this, [this] {
    ++m_cloud_generation;
    for (auto& cloud : m_clouds) cloud->clear();
    if (pipeline::CollisionStage* stage = m_collision)
      m_controller.post([stage](pipeline::FrameSource&, pipeline::FrameProcessor&) { stage->clearClouds(); });
    showReach();
  });
  connect(m_reach, &widgets::ReachPanel::exportRequested, this, [this](const QString& path) {
    try {
      sessions::writeReachCloud(path.toStdString(),
                                m_clouds[static_cast<int>(m_reach->shownSolver())]->samples());
      m_status->showMessage("wrote " + path, 5000);
    } catch (const std::exception& e) {
      showError("Cannot export the reach cloud:", QString::fromStdString(e.what()));
    }
  });
  for (auto& cloud : m_clouds) cloud = std::make_unique<ik::ReachCloud>();

  m_status_timer = new QTimer(this);
  // Once a second: each status change repaints the window, and with GL views in it Qt
  // composes the whole window again (a software rasteriser's full-window redraw).
  m_status_timer->setInterval(kStatusIntervalMs);
  // Only when no shown frame has updated it lately: a frame updates it in its own repaint.
  // While frames stream the status follows the shown frames (a display that backs off
  // under load updates it less often); the timer covers pauses, ends and a stalled display.
  connect(m_status_timer, &QTimer::timeout, this, [this] {
    const qint64 due = streaming() ? 4 * kStatusIntervalMs : kStatusIntervalMs - 50;
    if (!m_since_status.isValid() || m_since_status.elapsed() >= due) updateStatus();
  });
  connect(m_status_timer, &QTimer::timeout, this, &MainWindow::pullReachCloud);
  m_status_timer->start();

  resize(1600, 1000);
  if (m_options.use_settings) restoreSettings();
  m_panel->setViewOptions(m_view);
  applyLayout();
}

void MainWindow::installResultTap() {
  // A fresh counter per opened pipeline: the previous worker (joined by the next open) keeps
  // writing into its own.
  auto gaps = std::make_shared<SourceGaps>();
  m_source_gaps = gaps;
  // Worker thread, every frame: the chart values into the ring (the lock is held for a copy),
  // and gaps in the source's frame numbers (frames the pipeline never received).
  m_controller.setResultTap([this, gaps](const pipeline::FrameResult& r) {
    // A smaller index is a restart (loop): not a gap.
    if (gaps->last_index >= 0 && r.index > gaps->last_index + 1)
      gaps->missing.fetch_add(r.index - gaps->last_index - 1, std::memory_order_relaxed);
    gaps->last_index = r.index;
    const double nan = std::numeric_limits<double>::quiet_NaN();
    const auto analytic_error = widgets::wristError(r.analytic, r.goals, r.truth);
    const auto numeric_error = widgets::wristError(r.numeric, r.goals, r.truth);
    ChartSample c;
    c.index = r.index;
    c.error_mm[0] = analytic_error ? *analytic_error * 1000.0 : nan;
    c.error_mm[1] = numeric_error ? *numeric_error * 1000.0 : nan;
    c.time_us[0] = r.analytic.valid ? r.timings.analytic_us : nan;
    c.time_us[1] = r.numeric.valid ? r.timings.numeric_us : nan;
    std::lock_guard lock(m_chart_mutex);
    m_chart_ring[m_chart_written++ % kChartRing] = c;
  });
}

MainWindow::~MainWindow() {
  // Shutdown order: join the worker before the views it feeds go away.
  m_controller.close();
}

void MainWindow::buildMenus() {
  QMenu* file = menuBar()->addMenu("&File");
  QAction* open = file->addAction("&Open source", this, [this] { openSource(m_panel->sourceRequest()); });
  open->setShortcut(QKeySequence::Open);
  open->setToolTip("Open the source chosen in the Controls panel");
  QAction* shot = file->addAction("Save &screenshot…", this, &MainWindow::saveScreenshot);
  shot->setShortcut(QKeySequence("Ctrl+Shift+S"));
  file->addSeparator();
  QAction* quit = file->addAction("&Quit", this, &QWidget::close);
  quit->setShortcut(QKeySequence::Quit);

  QMenu* run = menuBar()->addMenu("&Pipeline");
  QAction* start = run->addAction("&Start", this, [this] {
    // From a stopped or finished state, start the current source again from its beginning.
    const auto state = m_controller.stats().state;
    if (m_controller.isOpen() &&
        (state == pipeline::RunnerState::Paused || state == pipeline::RunnerState::Running))
      m_controller.resume();
    else
      openSource(m_request, m_max_frames);
  });
  start->setShortcut(QKeySequence(Qt::Key_F5));
  m_pause_action = run->addAction("&Pause / resume", this, [this] { m_controller.togglePause(); });
  m_pause_action->setShortcut(QKeySequence(Qt::Key_Space));
  QAction* step = run->addAction("Step &one frame", this, [this] { m_controller.step(); });
  step->setShortcut(QKeySequence(Qt::Key_Period));
  QAction* stop = run->addAction("S&top", this, [this] { m_controller.stop(); });
  stop->setShortcut(QKeySequence(Qt::SHIFT | Qt::Key_F5));

  run->addSeparator();
  QAction* calibrate = run->addAction("&Calibrate…", this, &MainWindow::showCalibration);
  calibrate->setObjectName("CalibrateAction");
  calibrate->setToolTip("Guided calibration (rig, chroma key, skin, skeleton) on the current frames");

  QMenu* scene = menuBar()->addMenu("S&cene");
  QAction* load_scene = scene->addAction("&Load scene…", m_obstacles, &widgets::ObstaclePanel::askLoadScene);
  load_scene->setObjectName("LoadSceneAction");
  load_scene->setShortcut(QKeySequence("Ctrl+L"));
  QAction* save_scene = scene->addAction("&Save scene…", m_obstacles, &widgets::ObstaclePanel::askSaveScene);
  save_scene->setObjectName("SaveSceneAction");
  QAction* load_mesh =
      scene->addAction("Load &mesh obstacle…", m_obstacles, &widgets::ObstaclePanel::askLoadMesh);
  load_mesh->setObjectName("LoadMeshAction");
  QMenu* builtin = scene->addMenu("&Built-in scene");
  for (const std::string& name : pipeline::builtinSceneNames()) {
    const QString qname = QString::fromStdString(name);
    builtin->addAction(qname, this, [this, qname] { loadScene(qname); });
  }
  scene->addSeparator();
  scene->addAction("&Clear obstacles and targets", this, [this] { setScene(ik::Scene{}); });

  QMenu* session = menuBar()->addMenu("&Session");
  QAction* open_session = session->addAction("&Open session…", this, [this] {
    const QString path = QFileDialog::getOpenFileName(this, "Open session", {}, "Sessions (*.h5 *.hdf5)");
    if (!path.isEmpty()) openSession(path);
  });
  open_session->setObjectName("OpenSessionAction");

  QMenu* view = menuBar()->addMenu("&View");
  m_side_by_side_action = view->addAction("&Side-by-side comparison");
  m_side_by_side_action->setCheckable(true);
  m_side_by_side_action->setShortcut(QKeySequence("Ctrl+2"));
  connect(m_side_by_side_action, &QAction::toggled, this, [this](bool on) {
    if (on == m_view.side_by_side) return;
    widgets::ViewOptions v = m_view;
    v.side_by_side = on;
    m_panel->setViewOptions(v);
    setViewOptions(v);
  });
  QAction* reset = view->addAction("&Reset 3D camera", this, [this] {
    m_scene[0]->resetCamera();
    m_scene[0]->render();
    m_scene[1]->render();
  });
  reset->setShortcut(QKeySequence("Ctrl+0"));
  QAction* full =
      view->addAction("&Full screen", this, [this] { isFullScreen() ? showNormal() : showFullScreen(); });
  full->setShortcut(QKeySequence::FullScreen);
  view->addSeparator();
  for (QDockWidget* dock : findChildren<QDockWidget*>()) view->addAction(dock->toggleViewAction());

  QMenu* help = menuBar()->addMenu("&Help");
  help->addAction("&About ReachLab", this, [this] {
    QMessageBox::about(this, "About ReachLab",
                       "ReachLab " REACHLAB_VERSION
                       "\nStereo tracking, analytic and numeric IK side by side, collisions and reach.");
  });

  QToolBar* bar = addToolBar("Pipeline");
  bar->setObjectName("PipelineToolBar");
  bar->setMovable(false);
  bar->addAction(start);
  bar->addAction(m_pause_action);
  bar->addAction(step);
  bar->addAction(stop);
  bar->addSeparator();
  bar->addAction(m_side_by_side_action);
  bar->addAction(reset);
}

bool MainWindow::openSource(const widgets::SourceRequest& request, std::int64_t max_frames) {
  m_request = request;
  m_max_frames = max_frames;
  m_panel->setSourceRequest(request);
  // A session describes one source and one skeleton: a reopened pipeline ends the recording.
  if (m_recording->recording()) {
    m_recording->stop();
    m_status->showMessage("recording stopped: the pipeline was reopened", 5000);
  }
  try {
    OpenedPipeline opened = openPipeline(request, m_panel->tuning(), m_world_scene, m_calibrated);
    m_calibration = opened.calibration;
    m_skeleton = opened.skeleton;
    m_settings = opened.settings;
    m_description = opened.description;
    m_analytic_solver = opened.analytic;
    m_numeric_solver = opened.numeric;
    m_collision = opened.collision;
    ++m_cloud_generation;
    for (auto& cloud : m_clouds) cloud->clear();
    m_scene[0]->clearReachCloud();
    m_panel->setTuning(opened.tuning);
    m_panel->setTuningEnabled(opened.analytic != nullptr, opened.numeric != nullptr);
    if (m_calibration)
      for (auto* scene : m_scene) scene->setCalibration(*m_calibration);
    {
      std::lock_guard lock(m_chart_mutex);
      m_chart_read = m_chart_written;  // the old source's samples are not this one's
    }
    installResultTap();
    m_controller.open(std::move(opened.source), std::move(opened.processor),
                      runnerOptionsFor(request, max_frames));
    m_banner->hide();
    m_status->clearError();
    m_last_index = -1;
    return true;
  } catch (const std::exception& e) {
    showError("Cannot open the source:", QString::fromStdString(e.what()));
    return false;
  }
}

void MainWindow::buildSessionWindows() {
  // Playback, reanalysis and the report (inside the reanalysis panel) in a window of their
  // own: the live views keep their room.
  m_session_window = new QWidget(this, Qt::Window);
  m_session_window->setObjectName("SessionWindow");
  m_session_window->setWindowTitle("ReachLab · session");
  // Tabs, not a splitter: the report's tables are wide and would squeeze the player's views.
  auto* tabs = new QTabWidget(m_session_window);
  m_player = new widgets::SessionPlayer;
  m_reanalysis = new widgets::ReanalysisPanel;
  tabs->addTab(m_player, "Playback");
  tabs->addTab(m_reanalysis, "Reanalysis and report");
  auto* layout = new QVBoxLayout(m_session_window);
  layout->setContentsMargins(4, 4, 4, 4);
  layout->addWidget(tabs);
  m_session_window->resize(1500, 900);
  // HDF5 cannot write a file this process has open: the player lets go before the write
  // (direct: before the writer starts) and reopens the file afterwards.
  connect(m_reanalysis, &widgets::ReanalysisPanel::releaseSession, m_player,
          &widgets::SessionPlayer::releaseFile, Qt::DirectConnection);
  connect(m_reanalysis, &widgets::ReanalysisPanel::analysisWritten, m_player,
          [this](const QString&, const QString& name) {
            m_player->reloadAnalyses();
            if (!name.isEmpty()) m_player->showAnalysis(name);
          });

  m_calibration_window = new QWidget(this, Qt::Window);
  m_calibration_window->setObjectName("CalibrationWindow");
  m_calibration_window->setWindowTitle("ReachLab · calibration");
  m_calibration_flow = new widgets::CalibrationFlow(m_calibration_window);
  auto* calib_layout = new QVBoxLayout(m_calibration_window);
  calib_layout->setContentsMargins(4, 4, 4, 4);
  calib_layout->addWidget(m_calibration_flow);
  m_calibration_window->resize(1500, 900);
  // The steps work on the newest frame on screen (what the controller last delivered).
  m_calibration_flow->setFrameGrabber([this](cv::Mat& left, cv::Mat& right, QString& caption) {
    if (!m_shown || m_shown->left.empty() || m_shown->right.empty()) {
      caption = "no frame yet: open and run a source first";
      return false;
    }
    m_shown->left.copyTo(left);
    m_shown->right.copyTo(right);
    caption = QString("frame %1 · %2 s").arg(m_shown->index).arg(m_shown->t_s, 0, 'f', 2);
    return true;
  });
  connect(m_calibration_flow, &widgets::CalibrationFlow::calibrationApplied, this,
          &MainWindow::applyCalibration);
}

bool MainWindow::openSession(const QString& path) {
  const bool opened = m_player->open(path);
  if (opened) m_reanalysis->setSession(path);
  m_session_window->show();
  m_session_window->raise();
  if (!opened) showError("Cannot open the session:", m_player->statusText());
  return opened;
}

void MainWindow::showCalibration() {
  if (m_calibration)
    m_calibration_flow->setCalibration(*m_calibration, QString::fromStdString(m_description));
  m_calibration_flow->setSettings(m_settings);
  m_calibration_window->show();
  m_calibration_window->raise();
}

void MainWindow::applyCalibration(const widgets::CalibrationOutcome& outcome) {
  m_calibrated.skeleton = outcome.skeleton;
  m_calibrated.calibration = outcome.calibration;
  m_calibrated.settings = outcome.settings;
  if (!openSource(m_request, m_max_frames)) return;
  m_status->showMessage(
      QString("both solvers now use the calibrated skeleton (upper arms %1 / %2 m, forearms %3 / %4 m)")
          .arg(m_skeleton.upper_arm_length[0], 0, 'f', 3)
          .arg(m_skeleton.upper_arm_length[1], 0, 'f', 3)
          .arg(m_skeleton.forearm_length[0], 0, 'f', 3)
          .arg(m_skeleton.forearm_length[1], 0, 'f', 3),
      10000);
}

sessions::SessionMetadata MainWindow::recordingMetadata() const {
  sessions::SessionMetadata meta;
  meta.source = m_description;
  meta.calibration = m_calibration;
  meta.skeleton = m_skeleton;
  // The scene the recording starts with, as a scene file would hold it.
  if (!m_world_scene.obstacles.empty() || !m_world_scene.targets.empty())
    meta.scene_json = pipeline::sceneToJson(m_world_scene);
  return meta;
}

void MainWindow::showFrame(const PipelineController::ResultPtr& result) {
  m_shown = result;
  const pipeline::FrameResult& r = *result;
  const pipeline::StereoCalibration* calib = m_calibration ? &*m_calibration : nullptr;
  const cv::Mat* images[2] = {&r.left, &r.right};
  for (int side = 0; side < 2; ++side) {
    widgets::StereoView& view = *m_stereo[side];
    view.setImage(*images[side]);
    widgets::buildOverlay(r, calib, static_cast<widgets::StereoSide>(side), m_view.overlay, m_overlay);
    view.setOverlay(m_overlay);
    view.setCaption(QString("frame %1 · %2 s").arg(r.index).arg(r.t_s, 0, 'f', 2));
    view.render();
  }
  // 3D: overlaid in one view, or each solver in its own view with a shared camera.
  widgets::SceneView& a = *m_scene[0];
  widgets::SceneView& b = *m_scene[1];
  using widgets::SkeletonSlot;
  if (r.analytic.valid)
    a.setSkeleton(SkeletonSlot::Analytic, r.analytic.p_W);
  else
    a.setSkeletonVisible(SkeletonSlot::Analytic, false);
  widgets::SceneView& numeric_view = m_view.side_by_side ? b : a;
  if (r.numeric.valid) numeric_view.setSkeleton(SkeletonSlot::Numeric, r.numeric.p_W);
  for (auto* scene : m_scene) {
    if (m_view.truth_3d && r.truth) scene->setSkeleton(SkeletonSlot::Truth, r.truth->p_W);
    scene->setGoals(r.goals);
  }
  // Collisions of this frame: the obstacle and the body segment turn red (the solvers'
  // postures, and the true body when it is shown).
  // Side by side, each view's obstacles show its own solver's contacts (the numeric view's
  // stayed grey while its body was red); overlaid, either solver's.
  const std::size_t obstacle_count = m_world_scene.obstacles.size();
  m_colliding_any.assign(obstacle_count, false);
  m_colliding_analytic.assign(obstacle_count, false);
  m_colliding_numeric.assign(obstacle_count, false);
  for (std::size_t i = 0; i < obstacle_count; ++i) {
    const bool truth = m_view.truth_3d && r.truth && r.collision_truth.obstacleColliding(i);
    m_colliding_analytic[i] = r.collision_analytic.obstacleColliding(i) || truth;
    m_colliding_numeric[i] = r.collision_numeric.obstacleColliding(i) || truth;
    m_colliding_any[i] = m_colliding_analytic[i] || m_colliding_numeric[i];
  }
  a.setObstaclesColliding(m_view.side_by_side ? m_colliding_analytic : m_colliding_any);
  if (m_view.side_by_side) b.setObstaclesColliding(m_colliding_numeric);
  m_obstacles->setColliding(m_colliding_any);
  a.setSkeletonHighlight(SkeletonSlot::Analytic, widgets::collidingBones(r.collision_analytic));
  numeric_view.setSkeletonHighlight(SkeletonSlot::Numeric, widgets::collidingBones(r.collision_numeric));
  // The true body (synthetic performer), when shown: where the solvers miss a contact.
  if (m_view.truth_3d && r.truth)
    for (auto* scene : m_scene)
      scene->setSkeletonHighlight(SkeletonSlot::Truth, widgets::collidingBones(r.collision_truth));
  a.setCaption(r.truth ? QString("frame %1").arg(r.index) : QString());
  a.render();
  if (m_view.side_by_side) b.render();

  // Comparison: errors to the truth when the source has it, else to the goals.
  const auto analytic_error = widgets::wristError(r.analytic, r.goals, r.truth);
  const auto numeric_error = widgets::wristError(r.numeric, r.goals, r.truth);
  drainChartSamples();
  m_stats->showPostures(r.analytic, r.numeric, analytic_error, numeric_error);
  if (m_error_chart->isVisible() &&
      (!m_since_charts.isValid() || m_since_charts.elapsed() >= kSlowLayerIntervalMs || !streaming())) {
    m_error_chart->render();
    m_time_chart->render();
    m_since_charts.start();
  }
  m_last_index = r.index;
  if (!m_since_status.isValid() || m_since_status.elapsed() >= kStatusIntervalMs) updateStatus();
  emit frameShown(r.index);
}

void MainWindow::drainChartSamples() {
  std::lock_guard lock(m_chart_mutex);
  // The newest kChartRing at most: older ones were overwritten by a worker far ahead.
  if (m_chart_written - m_chart_read > kChartRing) m_chart_read = m_chart_written - kChartRing;
  for (; m_chart_read < m_chart_written; ++m_chart_read) {
    const ChartSample& c = m_chart_ring[m_chart_read % kChartRing];
    m_error_chart->append(static_cast<double>(c.index), {c.error_mm[0], c.error_mm[1]});
    m_time_chart->append(static_cast<double>(c.index), {c.time_us[0], c.time_us[1]});
  }
}

double MainWindow::measureDisplayCpuMs(int repeats) {
  if (!m_shown || repeats <= 0) return -1.0;
  const PipelineController::ResultPtr frame = m_shown;
  QApplication::processEvents();
  const double before = RateMeter::processCpuMs();
  for (int i = 0; i < repeats; ++i) {
    m_since_charts.invalidate();  // every layer, as in a frame where the charts are due
    showFrame(frame);
    // The window is composed (and, with a software rasteriser, rasterised) when its update
    // request is processed.
    QApplication::processEvents();
  }
  return (RateMeter::processCpuMs() - before) / repeats;
}

std::vector<std::pair<std::string, double>> MainWindow::measureDisplayBreakdownMs(int repeats) {
  std::vector<std::pair<std::string, double>> out;
  if (!m_shown || repeats <= 0) return out;
  auto measure = [&](const std::string& name, const std::function<void()>& render) {
    QApplication::processEvents();
    const double before = RateMeter::processCpuMs();
    for (int i = 0; i < repeats; ++i) {
      render();
      QApplication::processEvents();
    }
    out.emplace_back(name, (RateMeter::processCpuMs() - before) / repeats);
  };
  measure("stereo", [this] { m_stereo[0]->render(); });
  measure("3d", [this] { m_scene[0]->render(); });
  measure("charts", [this] { m_error_chart->render(); });
  measure("compose", [this] { m_status->update(); });
  return out;
}

void MainWindow::setViewOptions(const widgets::ViewOptions& options) {
  m_view = options;
  if (m_side_by_side_action->isChecked() != options.side_by_side) {
    const bool was = m_side_by_side_action->blockSignals(true);
    m_side_by_side_action->setChecked(options.side_by_side);
    m_side_by_side_action->blockSignals(was);
  }
  applyLayout();
  if (m_shown) showFrame(m_shown);  // redraw now, also while paused
}

void MainWindow::applyLayout() {
  using widgets::SkeletonSlot;
  const bool split = m_view.side_by_side;
  m_scene[1]->setVisible(split);
  // The left view's title says which postures it shows: both overlaid, or the analytic one.
  m_scene[0]->setTitle(split ? "3D · analytic (orange)" : "3D · analytic (orange) + numeric (cyan)");
  m_scene[0]->setCaption({});
  // Overlaid: both solvers in view 0. Side by side: analytic left, numeric right.
  m_scene[0]->setSkeletonVisible(SkeletonSlot::Analytic, true);
  m_scene[0]->setSkeletonVisible(SkeletonSlot::Numeric, !split);
  m_scene[1]->setSkeletonVisible(SkeletonSlot::Analytic, false);
  m_scene[1]->setSkeletonVisible(SkeletonSlot::Numeric, split);
  for (auto* scene : m_scene) {
    scene->setSkeletonVisible(SkeletonSlot::Truth, m_view.truth_3d);
    scene->setElbowCueVisible(m_view.overlay.elbow_cue);
  }
}

void MainWindow::onRunnerEvent(const pipeline::RunnerEvent& event) {
  using Kind = pipeline::RunnerEvent::Kind;
  if (event.kind == Kind::SourceError) showError("Source error:", QString::fromStdString(event.message));
  if (event.kind == Kind::ProcessingError)
    showError("Processing error:", QString::fromStdString(event.message));
  if (event.kind == Kind::EndOfStream) {
    m_controller.flush();  // the last frame on screen, whatever the display rate
    // And the charts up to it (while streaming they are drawn a few times a second).
    if (m_error_chart->isVisible()) {
      m_error_chart->render();
      m_time_chart->render();
    }
    pullReachCloud();
    m_status->showMessage(QString::fromStdString(event.message), 5000);
  }
  updateStatus();
}

void MainWindow::onTuning(const widgets::SolverTuning& tuning) {
  OpenedPipeline handles;
  handles.analytic = m_analytic_solver;
  handles.numeric = m_numeric_solver;
  // Sent as a value; the worker applies it between frames. A rejected value comes back as
  // an error in the window.
  m_controller.post(tuningCommand(handles, tuning, [this](const std::string& message) {
    QMetaObject::invokeMethod(
        this, [this, message] { showError("Solver setting rejected:", QString::fromStdString(message)); },
        Qt::QueuedConnection);
  }));
}

void MainWindow::onCursor(int side, double u_px, double v_px) {
  if (!m_calibration) return;
  const int other = 1 - side;
  std::vector<cv::Point2d> curve;
  widgets::epipolarCurve(*m_calibration, static_cast<widgets::StereoSide>(side), {u_px, v_px}, curve);
  m_stereo[side]->setEpipolarCurve({});
  m_stereo[side]->setCursorMarker(true, {u_px, v_px});
  m_stereo[other]->setEpipolarCurve(curve);
  m_stereo[other]->setCursorMarker(false);
  m_stereo[side]->render();
  m_stereo[other]->render();
}

void MainWindow::clearCursor() {
  for (auto* view : m_stereo) {
    view->setEpipolarCurve({});
    view->setCursorMarker(false);
    view->render();
  }
}

void MainWindow::updateStatus() {
  m_since_status.start();
  const pipeline::RunnerStats stats = m_controller.stats();
  const qint64 now = QDateTime::currentMSecsSinceEpoch();
  const double dt = m_prev_tick_ms > 0 ? (now - m_prev_tick_ms) / 1000.0 : 0.0;
  if (dt > 0.0) {
    m_pipeline_fps = (stats.frames_processed - m_prev_processed) / dt;
    m_display_fps = (m_controller.framesShown() - m_prev_shown) / dt;
  }
  m_prev_tick_ms = now;
  m_prev_processed = stats.frames_processed;
  m_prev_shown = m_controller.framesShown();
  widgets::PipelineStatus s;
  s.state = m_controller.isOpen() ? stateName(stats.state) : QString("no source");
  s.source = QString::fromStdString(
      m_request.kind == widgets::SourceKind::Synthetic ? "synthetic: " + m_request.motion : m_request.path_a);
  // While running: the rate over the last status tick. Afterwards: the average of the run.
  const bool live = stats.state == pipeline::RunnerState::Running;
  s.live = live;
  s.pipeline_fps = live ? m_pipeline_fps : m_controller.publishedRate();
  s.display_fps = live ? m_display_fps : 0.0;
  s.frames_processed = stats.frames_processed;
  s.frames_not_shown = m_controller.framesDropped();
  s.source_frames_missing = m_source_gaps ? m_source_gaps->missing.load(std::memory_order_relaxed) : 0;
  const widgets::RecordingStatusView recording = m_recording->status();
  s.recording = recording.recording;
  s.recording_frames_dropped = recording.frames_dropped;
  s.recording_images_dropped = recording.images_dropped;
  if (m_shown) s.timings = m_shown->timings;
  m_status->showStatus(s);
}

void MainWindow::setScene(const ik::Scene& scene) {
  m_obstacles->setScene(scene);
  onSceneEdited(scene);
}

void MainWindow::onSceneEdited(const ik::Scene& scene) {
  m_world_scene = scene;
  const int edited = m_scene[0]->editedObstacle();
  m_scene[0]->setObstacles(scene.obstacles);
  m_scene[0]->setEditedObstacle(edited < static_cast<int>(scene.obstacles.size()) ? edited : -1);
  m_scene[0]->setTargets(scene.targets);
  // The right view too, shown or not: switching to side by side later must find them there
  // (it showed no obstacles when the scene came first).
  m_scene[1]->setObstacles(scene.obstacles);
  m_scene[1]->setTargets(scene.targets);
  m_scene[0]->render();
  // The whole scene goes to the worker as one value; it swaps it in between frames.
  if (pipeline::CollisionStage* stage = m_collision) {
    m_controller.post([this, stage, scene](pipeline::FrameSource&, pipeline::FrameProcessor&) {
      try {
        stage->setScene(scene);
      } catch (const std::exception& e) {
        const QString message = QString::fromStdString(e.what());
        QMetaObject::invokeMethod(
            this, [this, message] { showError("Obstacle rejected:", message); }, Qt::QueuedConnection);
      }
    });
  }
}

std::optional<std::string> MainWindow::unusableScene(const ik::Scene& scene) {
  try {
    const ik::CollisionWorld world(scene);  // what the worker's CollisionStage builds
    return std::nullopt;
  } catch (const std::exception& e) {
    return std::string(e.what());
  }
}

bool MainWindow::loadScene(const QString& name_or_file) {
  ik::Scene scene;
  try {
    scene = pipeline::loadScene(name_or_file.toStdString());
  } catch (const std::exception& e) {
    showError("Cannot load the scene:", QString::fromStdString(e.what()));
    return false;
  }
  if (const auto problem = unusableScene(scene)) {
    showError("Cannot load the scene:", name_or_file + ": " + QString::fromStdString(*problem));
    return false;
  }
  // Mesh paths as absolute files: the scene may be saved elsewhere later.
  const QFileInfo file(name_or_file);
  for (ik::Obstacle& o : scene.obstacles)
    if (o.shape == ik::ObstacleShape::Mesh && QFileInfo(QString::fromStdString(o.mesh_file)).isRelative())
      o.mesh_file =
          QDir(file.absolutePath()).absoluteFilePath(QString::fromStdString(o.mesh_file)).toStdString();
  setScene(scene);
  m_banner->hide();
  m_status->clearError();
  m_status->showMessage(QString("scene %1: %2 obstacles, %3 targets")
                            .arg(QString::fromStdString(scene.name))
                            .arg(scene.obstacles.size())
                            .arg(scene.targets.size()),
                        5000);
  return true;
}

bool MainWindow::saveScene(const QString& path) {
  const QFileInfo file(path);
  ik::Scene scene = m_world_scene;
  if (scene.name.empty()) scene.name = file.completeBaseName().toStdString();
  // Meshes next to (or below) the scene file are referred to relatively, so the folder can move.
  const QDir dir(file.absolutePath());
  for (ik::Obstacle& o : scene.obstacles) {
    if (o.shape != ik::ObstacleShape::Mesh) continue;
    const QString relative = dir.relativeFilePath(QString::fromStdString(o.mesh_file));
    if (!relative.startsWith("..")) o.mesh_file = relative.toStdString();
  }
  try {
    // Read the text back first: a scene the loader would reject (two obstacles of one name)
    // is reported now, not when someone opens the file.
    pipeline::parseScene(pipeline::sceneToJson(scene), path.toStdString(), dir.absolutePath().toStdString());
    pipeline::writeSceneFile(scene, path.toStdString());
  } catch (const std::exception& e) {
    showError("Cannot save the scene:", QString::fromStdString(e.what()));
    return false;
  }
  if (m_world_scene.name.empty()) {
    m_world_scene.name = scene.name;
    ik::Scene named = m_obstacles->scene();
    named.name = scene.name;
    m_obstacles->setScene(named);
  }
  m_status->showMessage("wrote " + path, 5000);
  return true;
}

bool MainWindow::loadMesh(const QString& path, double scale) {
  ik::Obstacle o;
  o.shape = ik::ObstacleShape::Mesh;
  try {
    o.mesh = std::make_shared<ik::TriangleMesh>(pipeline::readMeshFile(path.toStdString(), scale));
  } catch (const std::exception& e) {
    showError("Cannot load the mesh:", QString::fromStdString(e.what()));
    return false;
  }
  ik::Scene scene = m_obstacles->scene();
  const QFileInfo file(path);
  o.name = widgets::ObstaclePanel::uniqueObstacleName(scene, file.completeBaseName().toStdString());
  o.mesh_file = file.absoluteFilePath().toStdString();
  o.mesh_scale = scale;
  scene.obstacles.push_back(o);
  if (const auto problem = unusableScene(scene)) {
    showError("Cannot add the mesh:", path + ": " + QString::fromStdString(*problem));
    return false;
  }
  setScene(scene);
  m_obstacles->selectObstacle(static_cast<int>(scene.obstacles.size()) - 1);
  m_status->showMessage(
      QString("mesh %1: %2 triangles").arg(QString::fromStdString(o.name)).arg(o.mesh->triangles.size()),
      5000);
  return true;
}

void MainWindow::pullReachCloud() {
  pipeline::CollisionStage* stage = m_collision;
  if (!stage || !m_controller.isOpen()) return;
  const std::size_t have_a = m_clouds[0]->samples().size(), have_n = m_clouds[1]->samples().size();
  const int generation = m_cloud_generation;
  const pipeline::RunnerState state = m_controller.stats().state;
  if (state == pipeline::RunnerState::Finished || state == pipeline::RunnerState::Failed ||
      state == pipeline::RunnerState::Stopped) {
    // The worker has left its loop and runs no more commands: join it, then the stage is
    // this thread's to read.
    m_controller.stop();
    const auto& a = stage->cloud(ik::SolverKind::Analytic).samples();
    const auto& n = stage->cloud(ik::SolverKind::Numeric).samples();
    if (a.size() == have_a && n.size() == have_n) return;
    addReachSamples(generation,
                    std::vector<ik::ReachSample>(
                        a.begin() + static_cast<std::ptrdiff_t>(std::min(have_a, a.size())), a.end()),
                    std::vector<ik::ReachSample>(
                        n.begin() + static_cast<std::ptrdiff_t>(std::min(have_n, n.size())), n.end()));
    return;
  }
  // Copies only the samples the GUI does not have yet, on the worker, between frames.
  m_controller.post(
      [this, stage, have_a, have_n, generation](pipeline::FrameSource&, pipeline::FrameProcessor&) {
        const auto& a = stage->cloud(ik::SolverKind::Analytic).samples();
        const auto& n = stage->cloud(ik::SolverKind::Numeric).samples();
        std::vector<ik::ReachSample> new_a(
            a.begin() + static_cast<std::ptrdiff_t>(std::min(have_a, a.size())), a.end());
        std::vector<ik::ReachSample> new_n(
            n.begin() + static_cast<std::ptrdiff_t>(std::min(have_n, n.size())), n.end());
        QMetaObject::invokeMethod(
            this,
            [this, generation, new_a = std::move(new_a), new_n = std::move(new_n)] {
              addReachSamples(generation, new_a, new_n);
            },
            Qt::QueuedConnection);
      });
}

void MainWindow::addReachSamples(int generation, const std::vector<ik::ReachSample>& analytic,
                                 const std::vector<ik::ReachSample>& numeric) {
  if (generation != m_cloud_generation || (analytic.empty() && numeric.empty())) return;
  for (const auto& s : analytic) m_clouds[0]->add(s);
  for (const auto& s : numeric) m_clouds[1]->add(s);
  const auto& shown = m_reach->shownSolver() == ik::SolverKind::Analytic ? analytic : numeric;
  m_scene[0]->addReachSamples(shown);
  const ik::ReachCloud& cloud = *m_clouds[static_cast<int>(m_reach->shownSolver())];
  const bool stream = streaming();
  if (!stream || !m_since_envelope.isValid() || m_since_envelope.elapsed() >= kEnvelopeIntervalMs) {
    m_scene[0]->setEnvelope(cloud.envelope());
    m_since_envelope.start();
  }
  const ik::ReachSummary summary = ik::summarizeReach(cloud, m_world_scene.targets);
  m_reach->showSummary(summary);
  std::vector<bool> reached;
  for (const auto& t : summary.targets) reached.push_back(t.reached);
  m_scene[0]->setTargetsReached(reached);
  // While frames stream, the next shown frame renders the 3D view anyway.
  if (!stream) m_scene[0]->render();
}

bool MainWindow::streaming() const {
  return m_controller.isOpen() && m_controller.stats().state == pipeline::RunnerState::Running;
}

void MainWindow::showReach() {
  const ik::ReachCloud& cloud = *m_clouds[static_cast<int>(m_reach->shownSolver())];
  m_scene[0]->clearReachCloud();
  m_scene[0]->addReachSamples(cloud.samples());
  m_scene[0]->setEnvelope(cloud.envelope());
  m_scene[0]->setReachCloudVisible(m_reach->cloudVisible());
  m_scene[0]->setEnvelopeVisible(m_reach->envelopeVisible());
  m_reach->showSummary(ik::summarizeReach(cloud, m_world_scene.targets));
  m_scene[0]->render();
}

void MainWindow::showError(const QString& title, const QString& detail) {
  m_banner->showMessage(title, detail);
  m_status->showError(title + " " + detail);
}

void MainWindow::saveScreenshot() {
  const QString path =
      QFileDialog::getSaveFileName(this, "Save screenshot", "reachlab.png", "PNG image (*.png)");
  if (path.isEmpty()) return;
  if (!grab().save(path)) showError("Cannot write the screenshot:", path);
}

void MainWindow::restoreSettings() {
  QSettings s;
  restoreGeometry(s.value("window/geometry").toByteArray());
  restoreState(s.value("window/state").toByteArray());
  m_vertical->restoreState(s.value("window/vertical").toByteArray());
  m_stereo_split->restoreState(s.value("window/stereo").toByteArray());
  m_obstacles->setFileDirectory(s.value("scene/directory").toString());
  m_view.side_by_side = s.value("view/side_by_side", false).toBool();
  m_view.truth_3d = s.value("view/truth_3d", false).toBool();
  m_view.overlay.vision = s.value("view/overlay_vision", true).toBool();
  m_view.overlay.goals = s.value("view/overlay_goals", true).toBool();
  m_view.overlay.elbow_cue = s.value("view/overlay_elbow_cue", true).toBool();
  m_view.overlay.analytic_skeleton = s.value("view/overlay_analytic", true).toBool();
  m_view.overlay.numeric_skeleton = s.value("view/overlay_numeric", true).toBool();
  m_view.overlay.truth = s.value("view/overlay_truth", false).toBool();
  widgets::SolverTuning t = m_panel->tuning();
  t.pik_steps = s.value("solvers/pik_steps", t.pik_steps).toInt();
  t.pik_damping = s.value("solvers/pik_damping", t.pik_damping).toDouble();
  t.trunk_weight = s.value("solvers/trunk_weight", t.trunk_weight).toDouble();
  // By name, as the CLI spells them; an unknown name keeps the default.
  const QString hierarchy = s.value("solvers/pik_hierarchy").toString();
  if (hierarchy == "paper") t.pik_hierarchy = ik::PikHierarchy::Paper;
  if (hierarchy == "reachlab") t.pik_hierarchy = ik::PikHierarchy::ReachLab;
  const QString trunk = s.value("solvers/analytic_trunk").toString();
  if (trunk == "paper") t.trunk_model = ik::AnalyticTrunkModel::Paper;
  if (trunk == "balanced") t.trunk_model = ik::AnalyticTrunkModel::Balanced;
  m_panel->setTuning(t);
}

void MainWindow::saveSettings() const {
  QSettings s;
  s.setValue("window/geometry", saveGeometry());
  s.setValue("window/state", saveState());
  s.setValue("window/vertical", m_vertical->saveState());
  s.setValue("window/stereo", m_stereo_split->saveState());
  s.setValue("scene/directory", m_obstacles->fileDirectory());
  s.setValue("view/side_by_side", m_view.side_by_side);
  s.setValue("view/truth_3d", m_view.truth_3d);
  s.setValue("view/overlay_vision", m_view.overlay.vision);
  s.setValue("view/overlay_goals", m_view.overlay.goals);
  s.setValue("view/overlay_elbow_cue", m_view.overlay.elbow_cue);
  s.setValue("view/overlay_analytic", m_view.overlay.analytic_skeleton);
  s.setValue("view/overlay_numeric", m_view.overlay.numeric_skeleton);
  s.setValue("view/overlay_truth", m_view.overlay.truth);
  const widgets::SolverTuning t = m_panel->tuning();
  s.setValue("solvers/pik_steps", t.pik_steps);
  s.setValue("solvers/pik_damping", t.pik_damping);
  s.setValue("solvers/trunk_weight", t.trunk_weight);
  s.setValue("solvers/pik_hierarchy",
             QString::fromUtf8(ik::hierarchyName(t.pik_hierarchy).data(),
                               static_cast<int>(ik::hierarchyName(t.pik_hierarchy).size())));
  s.setValue("solvers/analytic_trunk", ik::kAnalyticTrunkModelNames[static_cast<std::size_t>(t.trunk_model)]);
}

void MainWindow::closeEvent(QCloseEvent* event) {
  if (m_options.use_settings) saveSettings();
  m_controller.close();  // join the worker before the window goes away
  QMainWindow::closeEvent(event);
}

}  // namespace reachlab::app
