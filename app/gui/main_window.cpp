#include "gui/main_window.h"

#include <QAction>
#include <QApplication>
#include <QCloseEvent>
#include <QDockWidget>
#include <QFileDialog>
#include <QFileInfo>
#include <QScrollArea>
#include <QSettings>
#include <QSplitter>
#include <QTabWidget>
#include <QTimer>
#include <QVBoxLayout>

#include "gui/calibration_window.h"
#include "gui/frame_presenter.h"
#include "gui/live_ergonomics.h"
#include "gui/pipeline_factory.h"
#include "gui/reach_display.h"
#include "gui/rendering.h"
#include "gui/session_ergonomics.h"
#include "gui/session_window.h"
#include "reachlab/pipeline/frame/collision_stage.h"
#include "reachlab/pipeline/frame/frame_pipeline.h"
#include "reachlab/pipeline/scene/scene_file.h"
#include "reachlab/pipeline/settings/solver_settings_json.h"
#include "reachlab/sessions/session_exports.h"
#include "reachlab/widgets/calibration_flow.h"
#include "reachlab/widgets/ergonomics_panel.h"
#include "reachlab/widgets/error_banner.h"
#include "reachlab/widgets/obstacle_panel.h"
#include "reachlab/widgets/palette.h"
#include "reachlab/widgets/pipeline_status_bar.h"
#include "reachlab/widgets/prediction_panel.h"
#include "reachlab/widgets/reach_panel.h"
#include "reachlab/widgets/recording_panel.h"
#include "reachlab/widgets/rolling_chart.h"
#include "reachlab/widgets/scene_view.h"
#include "reachlab/widgets/segmentation_panel.h"
#include "reachlab/widgets/session_player.h"
#include "reachlab/widgets/solver_stats_panel.h"
#include "reachlab/widgets/stereo_view.h"

namespace reachlab::app {
namespace {

constexpr qint64 kStatusIntervalMs = 1000;

QDockWidget* dockOf(QWidget* widget, const QString& title, const QString& name, bool closable,
                    QMainWindow* window) {
  auto* dock = new QDockWidget(title, window);
  dock->setObjectName(name);
  dock->setWidget(widget);
  QDockWidget::DockWidgetFeatures features =
      QDockWidget::DockWidgetMovable | QDockWidget::DockWidgetFloatable;
  if (closable) features |= QDockWidget::DockWidgetClosable;
  dock->setFeatures(features);
  return dock;
}

}  // namespace

MainWindow::MainWindow(const MainWindowOptions& options, QWidget* parent)
    : QMainWindow(parent), m_options(options), m_controller(this) {
  configureRenderingForThisMachine();  // before the first VTK view
  setWindowTitle("ReachLab");
  setObjectName("MainWindow");
  m_controller.setMinimumDisplayInterval(options.max_display_fps > 0 ? 1.0 / options.max_display_fps : 0.0);
  buildCentre();
  buildDocks();
  m_status = new widgets::PipelineStatusBar(this);
  setStatusBar(m_status);
  m_session_window = new SessionWindow(this);
  m_calibration_window = new CalibrationWindow([this] { return m_shown; }, this);
  m_presenter = std::make_unique<FramePresenter>(LiveViews{{m_stereo[0], m_stereo[1]},
                                                           {m_scene[0], m_scene[1]},
                                                           m_error_chart,
                                                           m_time_chart,
                                                           m_stats,
                                                           m_obstacles});
  m_reach_display = std::make_unique<ReachDisplay>(*m_reach, std::array{m_scene[0], m_scene[1]});
  m_live_ergonomics = new LiveErgonomics(*m_prediction,
                                         {[this]() -> std::optional<ik::Skeleton> {
                                            if (!m_analytic_solver && !m_numeric_solver) return std::nullopt;
                                            return m_skeleton;  // of the pipeline open
                                          },
                                          [this] { return m_world_scene; },
                                          m_reach_display.get(),
                                          {m_scene[0], m_scene[1]}},
                                         this);
  m_ergonomics = new widgets::ErgonomicsPanel;
  m_session_window->addTab(m_ergonomics, "Ergonomics");
  m_session_ergonomics = new SessionErgonomics(*m_session_window, *m_ergonomics, this);
  buildMenus();
  connectPanels();

  // Once a second: each status change repaints the window, and with GL views in it Qt
  // composes the whole window again (a software rasteriser's full-window redraw).
  m_status_timer = new QTimer(this);
  m_status_timer->setInterval(kStatusIntervalMs);
  // Only when no shown frame has updated it lately: a frame updates it in its own repaint.
  // While frames stream the status follows the shown frames (a display that backs off
  // under load updates it less often); the timer covers pauses, ends and a stalled display.
  connect(m_status_timer, &QTimer::timeout, this, [this] {
    const qint64 due = streaming() ? 4 * kStatusIntervalMs : kStatusIntervalMs - 50;
    if (!m_since_status.isValid() || m_since_status.elapsed() >= due) updateStatus();
    drainResults();
  });
  m_status_timer->start();

  resize(1600, 1000);
  if (m_options.use_settings) restoreSettings();
  refreshReopenSession();
  m_panel->setViewOptions(m_remembered.view);
  setViewOptions(m_remembered.view);
}

MainWindow::~MainWindow() {
  // Shutdown order: join the worker before the views it feeds go away.
  m_controller.close();
}

void MainWindow::buildCentre() {
  // Banner, the stereo pair on top, the 3D view(s) below.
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
}

void MainWindow::buildDocks() {
  // Left: the controls (pipeline, scene, reach) and below them the recording.
  m_panel = new widgets::ControlPanel;
  m_panel->setSourceKinds(availableSourceKinds(), builtinMotions());
  m_panel->setTuningEnabled(false, false);  // enabled once a pipeline with solvers is open
  m_segmentation = new widgets::SegmentationPanel;
  auto* pipeline_page = new QWidget;
  auto* pipeline_layout = new QVBoxLayout(pipeline_page);
  pipeline_layout->setContentsMargins(0, 0, 0, 0);
  pipeline_layout->addWidget(m_panel);
  pipeline_layout->addWidget(m_segmentation);
  auto* scroll = new QScrollArea;
  scroll->setWidget(pipeline_page);
  scroll->setWidgetResizable(true);
  scroll->setFrameShape(QFrame::NoFrame);
  m_obstacles = new widgets::ObstaclePanel;
  m_reach = new widgets::ReachPanel;
  m_prediction = new widgets::PredictionPanel;
  auto* tabs = new QTabWidget;
  tabs->setObjectName("ControlTabs");
  tabs->addTab(scroll, "Pipeline");
  tabs->addTab(m_obstacles, "Scene");
  tabs->addTab(m_reach, "Reach");
  tabs->addTab(m_prediction, "Ergonomics");
  m_control_tabs = tabs;
  QDockWidget* controls = dockOf(tabs, "Controls", "ControlsDock", false, this);
  addDockWidget(Qt::LeftDockWidgetArea, controls);
  resizeDocks({controls}, {300}, Qt::Horizontal);

  // Right: the side-by-side comparison numbers.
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
  QDockWidget* comparison_dock = dockOf(comparison, "Comparison", "ComparisonDock", true, this);
  addDockWidget(Qt::RightDockWidgetArea, comparison_dock);
  resizeDocks({comparison_dock}, {380}, Qt::Horizontal);

  // The controller forwards every result to the recording panel's sink on the worker; the
  // sink only queues, the session writer's thread writes.
  m_recording = new widgets::RecordingPanel;
  m_recording->setMetadataProvider([this] { return recordingMetadata(); });
  m_controller.setResultSink(m_recording->sink());
  addDockWidget(Qt::LeftDockWidgetArea, dockOf(m_recording, "Session", "SessionDock", true, this));
}

void MainWindow::connectPanels() {
  connect(&m_controller, &PipelineController::frameReady, this, &MainWindow::showFrame);
  connect(&m_controller, &PipelineController::runnerEvent, this, &MainWindow::onRunnerEvent);
  connect(m_panel, &widgets::ControlPanel::sourceRequested, this,
          [this](const widgets::SourceRequest& r) { openSource(r); });
  connect(m_panel, &widgets::ControlPanel::tuningChanged, this, &MainWindow::onTuning);
  connect(m_panel, &widgets::ControlPanel::viewOptionsChanged, this, &MainWindow::setViewOptions);
  for (int side = 0; side < 2; ++side) {
    connect(m_stereo[side], &widgets::StereoView::cursorMoved, this,
            [this, side](double u, double v) { m_presenter->showCursor(side, u, v); });
    connect(m_stereo[side], &widgets::StereoView::cursorLeft, this, [this] { m_presenter->clearCursor(); });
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
  connect(m_reach, &widgets::ReachPanel::displayChanged, this, [this] { m_reach_display->refresh(); });
  connect(m_reach, &widgets::ReachPanel::clearRequested, this, &MainWindow::clearReach);
  connect(m_reach, &widgets::ReachPanel::exportRequested, this, &MainWindow::exportReach);
  connect(&m_calibration_window->flow(), &widgets::CalibrationFlow::calibrationApplied, this,
          &MainWindow::applyCalibration);
  connectSegmentation();
  connect(m_calibration_window, &CalibrationWindow::pauseToggled, this,
          [this] { m_controller.togglePause(); });
  connect(m_calibration_window, &CalibrationWindow::stepRequested, this, [this] { m_controller.step(); });
  connect(m_calibration_window, &CalibrationWindow::goToFrameRequested, this, &MainWindow::goToFrame);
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
    adoptPipeline(opened);
    // The synthetic room starts empty: its first second is the empty scene (before the runner
    // starts, so no frame of it is missed).
    if (opened.capture_background_frames > 0)
      if (auto* chain = dynamic_cast<pipeline::FramePipeline*>(opened.processor.get()))
        chain->vision().startBackgroundCapture(opened.capture_background_frames, emptySceneDone());
    // A fresh tap per open: the old worker, joined by open(), wrote into its own.
    m_tap = std::make_shared<ResultTap>();
    m_controller.setResultTap([tap = m_tap](const pipeline::FrameResult& r) { tap->record(r); });
    m_controller.open(std::move(opened.source), std::move(opened.processor),
                      runnerOptionsFor(request, max_frames));
    m_banner->hide();
    m_status->clearError();
    m_last_index = -1;
    if (m_options.use_settings) m_remembered.source = request;
    return true;
  } catch (const std::exception& e) {
    // What was running is not what the user asked for any more: stop it and clear the views,
    // so the old source's last frame does not stay on screen as if it were the new one's.
    closePipeline("no source: it could not be opened (see the message above)");
    showError("Cannot open the source:", QString::fromStdString(e.what()));
    return false;
  }
}

void MainWindow::closePipeline(const QString& why) {
  m_controller.close();
  m_tap.reset();
  m_shown.reset();
  m_last_index = -1;
  m_analytic_solver = m_numeric_solver = nullptr;
  m_collision = nullptr;
  m_calibration.reset();
  m_panel->setTuningEnabled(false, false);
  m_reach_display->clear();
  m_presenter->showNoFrame(why);
  updateStatus();
}

void MainWindow::adoptPipeline(OpenedPipeline& opened) {
  m_calibration = opened.calibration;
  m_skeleton = opened.skeleton;
  m_truth_skeleton = opened.truth_skeleton;
  m_settings = opened.settings;
  m_description = opened.description;
  m_analytic_solver = opened.analytic;
  m_numeric_solver = opened.numeric;
  m_collision = opened.collision;
  m_reach_display->clear();
  m_live_ergonomics->invalidate();  // the skeleton may have changed
  m_panel->setTuning(opened.tuning);
  m_panel->setTuningEnabled(opened.analytic != nullptr, opened.numeric != nullptr);
  m_presenter->setCalibration(m_calibration);
  m_presenter->setViewOptions(m_presenter->viewOptions());  // the skeletons a closed source hid
  m_background = opened.background;
  m_segmentation->setMethod(m_settings.segmentation.method);
  m_segmentation->setBackground(m_background, m_background ? "calibration" : "");
  m_segmentation->setCaptureMessage(opened.background_problem.empty()
                                        ? QString()
                                        : "The captured empty scene does not fit this source: " +
                                              QString::fromStdString(opened.background_problem),
                                    !opened.background_problem.empty());
}

bool MainWindow::openSession(const QString& path) {
  const bool opened = m_session_window->open(path);
  if (!opened) showError("Cannot open the session " + path + ":", m_session_window->errorText());
  if (opened && m_options.use_settings) m_remembered.session = path;
  refreshReopenSession();
  return opened;
}

widgets::SessionPlayer& MainWindow::sessionPlayer() {
  return m_session_window->player();
}
widgets::ReanalysisPanel& MainWindow::reanalysisPanel() {
  return m_session_window->reanalysis();
}
QWidget& MainWindow::sessionWindow() {
  return *m_session_window;
}
widgets::CalibrationFlow& MainWindow::calibrationFlow() {
  return m_calibration_window->flow();
}
QWidget& MainWindow::calibrationWindow() {
  return *m_calibration_window;
}

void MainWindow::showCalibration() {
  m_calibration_window->setSeekable(m_request.kind != widgets::SourceKind::Cameras);
  m_calibration_window->open(m_calibration, QString::fromStdString(m_description), m_settings);
}

void MainWindow::goToFrame(int frame) {
  // The source again from its start, as fast as it goes, up to `frame`; the user's own request
  // (pacing, loop) stays what Start reopens.
  const widgets::SourceRequest asked = m_request;
  const std::int64_t asked_max = m_max_frames;
  widgets::SourceRequest run = asked;
  run.real_time = false;
  run.loop = false;
  const bool opened = openSource(run, frame + 1);
  m_request = asked;
  m_max_frames = asked_max;
  m_panel->setSourceRequest(asked);
  if (!opened) return;
  auto once = std::make_shared<QMetaObject::Connection>();
  *once = connect(
      &m_controller, &PipelineController::runnerEvent, this,
      [this, frame, once](const pipeline::RunnerEvent& event) {
        using Kind = pipeline::RunnerEvent::Kind;
        if (event.kind != Kind::EndOfStream && event.kind != Kind::SourceError &&
            event.kind != Kind::ProcessingError && event.kind != Kind::Stopped)
          return;
        disconnect(*once);
        m_controller.flush();
        if (m_shown && m_shown->index != frame)
          m_status->showMessage(
              QString("the source ends at frame %1, before frame %2").arg(m_shown->index).arg(frame), 8000);
        m_calibration_window->useShownFrame();
      });
}

void MainWindow::applyCalibration(const widgets::CalibrationOutcome& outcome) {
  m_calibrated.skeleton = outcome.skeleton;
  m_calibrated.calibration = outcome.calibration;
  m_calibrated.settings = outcome.settings;
  m_calibrated.background = outcome.background;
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
  meta.truth_skeleton = m_truth_skeleton;
  // The vision settings and the empty scene they segment against: what a reanalysis reruns.
  meta.settings_json["pipeline"] = pipeline::settingsToJson(m_settings);
  // The solvers as the panel has them now (the worker applies the panel's values between frames),
  // so a reanalysis reruns the recorded PIK body, hierarchy and budget.
  const widgets::SolverTuning tuning = m_panel->tuning();
  meta.settings_json["analytic"] = pipeline::analyticSettingsToJson(analyticSettingsFor(tuning));
  meta.settings_json["pik"] = pipeline::pikSettingsToJson(pikSettingsFor(tuning));
  if (m_settings.segmentation.method == pipeline::SegmentationMethod::EmptyScene)
    meta.background = m_background;
  // The scene the recording starts with, as a scene file would hold it.
  if (!m_world_scene.obstacles.empty() || !m_world_scene.targets.empty())
    sessions::setScene(meta, m_world_scene);  // JSON and a copy of every mesh
  return meta;
}

void MainWindow::showFrame(const PipelineController::ResultPtr& result) {
  m_shown = result;
  drainResults();
  m_presenter->show(*result, streaming());
  m_segmentation->showFrame(result->left, result->vision);
  m_last_index = result->index;
  if (!m_since_status.isValid() || m_since_status.elapsed() >= kStatusIntervalMs) updateStatus();
  emit frameShown(result->index);
}

bool MainWindow::showFrameAgain() {
  if (!m_shown) return false;
  m_presenter->chartsDue();
  showFrame(m_shown);
  return true;
}

void MainWindow::drainResults() {
  if (!m_tap) return;
  m_tap->drain(m_digests);
  if (m_digests.empty()) return;
  m_presenter->appendChartSamples(m_digests);
  m_reach_display->add(m_digests, streaming());
}

void MainWindow::setViewOptions(const widgets::ViewOptions& options) {
  if (m_side_by_side_action->isChecked() != options.side_by_side) {
    const bool was = m_side_by_side_action->blockSignals(true);
    m_side_by_side_action->setChecked(options.side_by_side);
    m_side_by_side_action->blockSignals(was);
  }
  m_presenter->setViewOptions(options);
  m_reach_display->setSideBySide(options.side_by_side);
  if (m_shown) showFrame(m_shown);  // redraw now, also while paused
}

void MainWindow::onRunnerEvent(const pipeline::RunnerEvent& event) {
  using Kind = pipeline::RunnerEvent::Kind;
  if (event.kind == Kind::SourceError) showError("Source error:", QString::fromStdString(event.message));
  if (event.kind == Kind::ProcessingError)
    showError("Processing error:", QString::fromStdString(event.message));
  if (event.kind == Kind::EndOfStream) {
    m_controller.flush();         // the last frame on screen, whatever the display rate
    drainResults();               // every frame's chart values and reach samples
    m_presenter->renderCharts();  // up to it (while streaming they are drawn a few times a second)
    m_reach_display->refresh();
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

void MainWindow::updateStatus() {
  m_since_status.start();
  const QString source = QString::fromStdString(
      m_request.kind == widgets::SourceKind::Synthetic ? "synthetic: " + m_request.motion : m_request.path_a);
  m_status->showStatus(m_status_tracker.tick(m_controller, source, m_tap ? m_tap->sourceFramesMissing() : 0,
                                             m_recording->status(), m_shown ? &m_shown->timings : nullptr));
}

void MainWindow::showControlTab(QWidget* page) {
  const int i = m_control_tabs->indexOf(page);
  if (i >= 0) m_control_tabs->setCurrentIndex(i);
}

void MainWindow::clearReach() {
  drainResults();  // what the worker recorded before the click is cleared too
  m_reach_display->clear();
  if (pipeline::CollisionStage* stage = m_collision)
    m_controller.post([stage](pipeline::FrameSource&, pipeline::FrameProcessor&) { stage->clearClouds(); });
}

void MainWindow::exportReach(const QString& path) {
  try {
    sessions::writeReachCloud(path.toStdString(), m_reach_display->shownCloud().samples());
    m_status->showMessage("wrote " + path, 5000);
  } catch (const std::exception& e) {
    showError("Cannot export the reach cloud:", QString::fromStdString(e.what()));
  }
}

bool MainWindow::streaming() const {
  return m_controller.isOpen() && m_controller.stats().state == pipeline::RunnerState::Running;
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
  QSettings settings;
  m_remembered = readRememberedState(settings, m_panel->viewOptions(), m_panel->tuning());
  restoreGeometry(m_remembered.geometry);
  restoreState(m_remembered.dock_state);
  m_vertical->restoreState(m_remembered.vertical_split);
  m_stereo_split->restoreState(m_remembered.stereo_split);
  m_obstacles->setFileDirectory(m_remembered.scene_directory);
  m_panel->setTuning(m_remembered.tuning);
}

void MainWindow::saveSettings() const {
  RememberedState state = m_remembered;
  state.geometry = saveGeometry();
  state.dock_state = saveState();
  state.vertical_split = m_vertical->saveState();
  state.stereo_split = m_stereo_split->saveState();
  state.scene_directory = m_obstacles->fileDirectory();
  state.view = m_presenter->viewOptions();
  state.tuning = m_panel->tuning();
  QSettings settings;
  writeRememberedState(settings, state);
}

void MainWindow::closeEvent(QCloseEvent* event) {
  if (m_options.use_settings) saveSettings();
  m_controller.close();  // join the worker before the window goes away
  QMainWindow::closeEvent(event);
}

}  // namespace reachlab::app
