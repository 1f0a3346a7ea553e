// The workstation end to end under xvfb: the real MainWindow on the synthetic performer.
#include <gtest/gtest.h>

#include <sys/resource.h>
#include <QApplication>
#include <QComboBox>
#include <QDoubleSpinBox>
#include <QFile>
#include <QSpinBox>
#include <QTemporaryDir>
#include <QTest>

#include <cerrno>
#include <future>

#include "gui/main_window.h"
#include "gui/retunable_solver.h"
#include "gui/thread_priority.h"
#include "reachlab/pipeline/settings/solver_settings_json.h"
#include "reachlab/widgets/error_banner.h"
#include "reachlab/widgets/obstacle_panel.h"
#include "reachlab/widgets/pipeline_status_bar.h"
#include "reachlab/widgets/rolling_chart.h"
#include "reachlab/widgets/scene_view.h"
#include "reachlab/widgets/solver_stats_panel.h"
#include "reachlab/widgets/stereo_view.h"
#include "scene_view_access.h"
#include "support/qt_wait.h"

namespace reachlab::app {
namespace {

using namespace std::chrono_literals;

widgets::SourceRequest demo(const std::string& motion, bool real_time) {
  widgets::SourceRequest r;
  r.kind = widgets::SourceKind::Synthetic;
  r.motion = motion;
  r.real_time = real_time;
  r.loop = true;
  return r;
}

MainWindowOptions testOptions() {
  MainWindowOptions o;
  o.use_settings = false;
  return o;
}

// Waits until the window shows a frame the worker processed after `frames` frames in all. Not
// by frame index: a looping source starts its index again.
void waitForAFrameProcessedAfter(MainWindow& window, std::int64_t frames) {
  RL_WAIT_FOR(window.controller().stats().frames_processed > frames, 30000);
  // The frame a delivery shows is the newest at the time of the delivery.
  const std::int64_t shown = window.controller().framesShown();
  RL_WAIT_FOR(window.controller().framesShown() > shown + 1, 30000);
}

TEST(Workstation, TheDemoProcessesFramesAndTheViewsUpdate) {
  MainWindow window(testOptions());
  window.show();
  ASSERT_TRUE(QTest::qWaitForWindowExposed(&window));
  ASSERT_TRUE(window.openSource(demo("arm-flex", false), 40));
  RL_WAIT_FOR(window.controller().stats().state == pipeline::RunnerState::Finished, 60000);
  window.controller().flush();
  RL_WAIT_FOR(window.lastShownIndex() == 39, 5000);
  EXPECT_EQ(window.controller().framesPublished(), 40);
  EXPECT_EQ(window.controller().framesShown() + window.controller().framesDropped(), 40);
  for (int side = 0; side < 2; ++side) {
    EXPECT_EQ(window.stereoView(side).imageSize(), cv::Size(640, 480));
    EXPECT_GT(window.stereoView(side).overlayLineCount(), 50);  // silhouette, blobs, two skeletons
    EXPECT_GE(window.stereoView(side).labelCount(), 1);         // at least the head label
  }
  EXPECT_TRUE(
      widgets::SceneViewAccess::skeletonVisible(window.sceneView(0), widgets::SkeletonSlot::Analytic));
  EXPECT_TRUE(widgets::SceneViewAccess::skeletonVisible(window.sceneView(0), widgets::SkeletonSlot::Numeric));
  EXPECT_EQ(widgets::SceneViewAccess::cameraFrustumCount(window.sceneView(0)), 2);
  EXPECT_GT(window.errorChart().sampleCount(), 0);
  EXPECT_NE(window.statsPanel().cellText("status", 0), "–");
  EXPECT_NE(window.statsPanel().cellText("iterations", 1), "–");
  EXPECT_TRUE(window.pipelineStatusBar().errorText().isEmpty());
  // The display's skipped frames are not reported as lost.
  RL_WAIT_FOR(window.pipelineStatusBar().rateText().contains("of 40 frames"), 5000);
  EXPECT_FALSE(window.pipelineStatusBar().lossIsAlarm())
      << window.pipelineStatusBar().lossText().toStdString();
}

TEST(Workstation, SideBySidePutsEachSolverInItsOwnView) {
  MainWindow window(testOptions());
  window.show();
  ASSERT_TRUE(QTest::qWaitForWindowExposed(&window));
  widgets::ViewOptions view = window.controlPanel().viewOptions();
  view.side_by_side = true;
  window.setViewOptions(view);
  ASSERT_TRUE(window.openSource(demo("imaginary-box", false), 10));
  RL_WAIT_FOR(window.controller().stats().state == pipeline::RunnerState::Finished, 60000);
  window.controller().flush();
  RL_WAIT_FOR(window.lastShownIndex() == 9, 5000);
  EXPECT_TRUE(window.sceneView(1).isVisible());
  EXPECT_TRUE(
      widgets::SceneViewAccess::skeletonVisible(window.sceneView(0), widgets::SkeletonSlot::Analytic));
  EXPECT_FALSE(
      widgets::SceneViewAccess::skeletonVisible(window.sceneView(0), widgets::SkeletonSlot::Numeric));
  EXPECT_TRUE(widgets::SceneViewAccess::skeletonVisible(window.sceneView(1), widgets::SkeletonSlot::Numeric));
  EXPECT_FALSE(
      widgets::SceneViewAccess::skeletonVisible(window.sceneView(1), widgets::SkeletonSlot::Analytic));
  // Each half is framed on the body: the chest near the middle of both views.
  QTest::qWait(100);  // the split's layout settles
  window.controller().flush();
  const ik::Skeleton& skeleton = window.pipelineSkeleton();
  const Eigen::Vector3d chest = (skeleton.rest(ik::Joint::Neck) + skeleton.rest(ik::Joint::Back)) / 2.0;
  for (int v = 0; v < 2; ++v) {
    const Eigen::Vector2d p = widgets::SceneViewAccess::viewportPosition(window.sceneView(v), chest);
    EXPECT_NEAR(p.x(), 0.5, 0.12) << "view " << v;
    EXPECT_NEAR(p.y(), 0.5, 0.2) << "view " << v;
  }
}

// Reads the numeric and analytic solvers' settings on the worker, where they live.
std::pair<ik::PikSettings, ik::AnalyticSettings> solverSettingsOnWorker(MainWindow& window) {
  auto promise = std::make_shared<std::promise<std::pair<ik::PikSettings, ik::AnalyticSettings>>>();
  auto future = promise->get_future();
  RetunableSolver* numeric = window.workerSolver(true);
  RetunableSolver* analytic = window.workerSolver(false);
  window.controller().post([promise, numeric, analytic](pipeline::FrameSource&, pipeline::FrameProcessor&) {
    promise->set_value({numeric->pikSettings(), analytic->analyticSettings()});
  });
  EXPECT_EQ(future.wait_for(20s), std::future_status::ready);
  return future.get();
}

TEST(Workstation, ASettingChangedInThePanelReachesTheWorker) {
  MainWindow window(testOptions());
  window.show();
  ASSERT_TRUE(QTest::qWaitForWindowExposed(&window));
  ASSERT_TRUE(window.openSource(demo("lateral-reach", true)));
  RL_WAIT_FOR(window.lastShownIndex() >= 0, 30000);
  ASSERT_NE(window.workerSolver(true), nullptr);
  const auto before = solverSettingsOnWorker(window);
  EXPECT_EQ(before.first.steps, 5);
  window.controlPanel().pikStepsBox()->setValue(1);
  window.controlPanel().dampingBox()->setValue(0.042);
  window.controlPanel().trunkWeightBox()->setValue(0.8);
  EXPECT_EQ(before.first.hierarchy, ik::PikHierarchy::ReachLab);
  EXPECT_EQ(before.second.trunk_model, ik::AnalyticTrunkModel::Balanced);
  EXPECT_EQ(before.first.body.layout, ik::BodyLayout::Pelvis);  // legs, the default
  QComboBox* body = window.controlPanel().pikBodyBox();
  body->setCurrentIndex(body->findData(static_cast<int>(ik::BodyLayout::VirtualFoot)));
  EXPECT_EQ(solverSettingsOnWorker(window).first.body.layout, ik::BodyLayout::VirtualFoot);
  // A recording started now stores the solvers as the panel has them, for its reanalysis.
  const sessions::SessionMetadata meta = window.recordingMetadata();
  EXPECT_EQ(pipeline::pikSettingsFromJson(meta.settings_json.at("pik")).body.layout,
            ik::BodyLayout::VirtualFoot);
  EXPECT_EQ(pipeline::pikSettingsFromJson(meta.settings_json.at("pik")).steps, 1);
  EXPECT_DOUBLE_EQ(pipeline::analyticSettingsFromJson(meta.settings_json.at("analytic")).trunk_hand_weight,
                   0.8);
  QComboBox* hierarchy = window.controlPanel().pikHierarchyBox();
  hierarchy->setCurrentIndex(hierarchy->findData(static_cast<int>(ik::PikHierarchy::Paper)));
  QComboBox* trunk = window.controlPanel().trunkModelBox();
  trunk->setCurrentIndex(trunk->findData(static_cast<int>(ik::AnalyticTrunkModel::Paper)));
  const auto after = solverSettingsOnWorker(window);
  EXPECT_EQ(after.first.steps, 1);
  EXPECT_DOUBLE_EQ(after.first.wrist.damping, 0.042);
  EXPECT_DOUBLE_EQ(after.second.trunk_hand_weight, 0.8);
  EXPECT_EQ(after.first.hierarchy, ik::PikHierarchy::Paper);
  EXPECT_EQ(after.second.trunk_model, ik::AnalyticTrunkModel::Paper);
  // The other settings survived the rebuilds the variants caused.
  EXPECT_DOUBLE_EQ(after.first.wrist.damping, 0.042);
  // And the numeric solver now runs at most one step per frame.
  // Frames the worker processes after the change (it may be ahead of the display).
  const std::int64_t changed_at = window.controller().stats().frames_processed;
  waitForAFrameProcessedAfter(window, changed_at + 2);
  EXPECT_LE(window.statsPanel().cellText("iterations", 1).toInt(), 1);
  EXPECT_TRUE(window.pipelineStatusBar().errorText().isEmpty());
}

TEST(Workstation, ClosingTheWindowStopsTheWorkerCleanly) {
  auto window = std::make_unique<MainWindow>(testOptions());
  window->show();
  ASSERT_TRUE(QTest::qWaitForWindowExposed(window.get()));
  ASSERT_TRUE(window->openSource(demo("imaginary-box", true)));
  RL_WAIT_FOR(window->lastShownIndex() >= 0, 30000);
  EXPECT_EQ(window->controller().stats().state, pipeline::RunnerState::Running);
  const auto started = std::chrono::steady_clock::now();
  window->close();
  EXPECT_LT(std::chrono::steady_clock::now() - started, 5s);  // joined, not hung
  EXPECT_FALSE(window->controller().isOpen());
  const std::int64_t shown = window->controller().framesShown();
  QTest::qWait(200);  // queued deliveries of the stopped worker are dropped
  EXPECT_EQ(window->controller().framesShown(), shown);
  window.reset();
  QApplication::processEvents();
}

TEST(Workstation, ABadFileIsShownInTheWindow) {
  MainWindow window(testOptions());
  window.show();
  ASSERT_TRUE(QTest::qWaitForWindowExposed(&window));
  widgets::SourceRequest r;
  r.kind = widgets::SourceKind::Bvh;
  r.path_a = "/nonexistent/clip.bvh";
  EXPECT_FALSE(window.openSource(r));
  EXPECT_TRUE(window.errorBanner().isVisible());
  EXPECT_TRUE(window.errorBanner().text().contains("clip.bvh")) << window.errorBanner().text().toStdString();
  EXPECT_TRUE(window.pipelineStatusBar().errorText().contains("clip.bvh"));
}

}  // namespace
}  // namespace reachlab::app

namespace reachlab::app {
namespace {

TEST(Workstation, ObstacleEditsChangeTheCollisionResults) {
  MainWindow window(testOptions());
  window.show();
  ASSERT_TRUE(QTest::qWaitForWindowExposed(&window));
  // A box around the chest: every posture touches it.
  ik::Scene scene;
  ik::Obstacle box;
  box.name = "chest box";
  box.position_W = Eigen::Vector3d(0.0, 0.0, 1.25);
  box.size = Eigen::Vector3d(0.3, 0.3, 0.3);
  scene.obstacles.push_back(box);
  scene.targets.push_back({"shelf", Eigen::Vector3d(0.45, -0.2, 1.2), 0.05});
  window.setScene(scene);
  ASSERT_TRUE(window.openSource(demo("imaginary-box", true)));
  RL_WAIT_FOR(widgets::SceneViewAccess::collidingObstacleCount(window.sceneView(0)) == 1, 30000);
  EXPECT_GT(
      widgets::SceneViewAccess::highlightedBoneCount(window.sceneView(0), widgets::SkeletonSlot::Analytic) +
          widgets::SceneViewAccess::highlightedBoneCount(window.sceneView(0), widgets::SkeletonSlot::Numeric),
      0);
  // Side by side each view colours the box by its own solver: both touch it here (the numeric
  // view's box stayed grey while its body was red).
  widgets::ViewOptions view = window.controlPanel().viewOptions();
  view.side_by_side = true;
  window.setViewOptions(view);
  RL_WAIT_FOR(widgets::SceneViewAccess::collidingObstacleCount(window.sceneView(1)) == 1, 30000);
  EXPECT_EQ(widgets::SceneViewAccess::collidingObstacleCount(window.sceneView(0)), 1);
  EXPECT_GT(
      widgets::SceneViewAccess::highlightedBoneCount(window.sceneView(1), widgets::SkeletonSlot::Numeric), 0);
  view.side_by_side = false;
  window.setViewOptions(view);
  // Move it 2 m behind the subject, as the box widget or the panel would.
  box.position_W = Eigen::Vector3d(-2.0, 0.0, 1.25);
  window.obstaclePanel().updateObstacle(0, box);
  EXPECT_EQ(window.scene().obstacles[0].position_W.x(), -2.0);
  // The worker swaps the scene in at a frame boundary: a few frames later nothing collides.
  // The worker may be ahead of the display: wait for frames it processes after the edit.
  const std::int64_t edited_at = window.controller().stats().frames_processed;
  waitForAFrameProcessedAfter(window, edited_at + 3);
  EXPECT_EQ(widgets::SceneViewAccess::collidingObstacleCount(window.sceneView(0)), 0);
  EXPECT_EQ(
      widgets::SceneViewAccess::highlightedBoneCount(window.sceneView(0), widgets::SkeletonSlot::Analytic),
      0);
  EXPECT_EQ(
      widgets::SceneViewAccess::highlightedBoneCount(window.sceneView(0), widgets::SkeletonSlot::Numeric), 0);
  // The reach cloud arrives from the worker on the status timer.
  RL_WAIT_FOR(widgets::SceneViewAccess::reachPointCount(window.sceneView(0)) > 0, 30000);
}

}  // namespace
}  // namespace reachlab::app

namespace reachlab::app {
namespace {

// A vertical 1 m square through the subject's trunk (x = 0), as an ASCII STL: two triangles.
void writeWallStl(const QString& path) {
  QFile f(path);
  ASSERT_TRUE(f.open(QIODevice::WriteOnly | QIODevice::Text));
  f.write(
      "solid wall\n"
      " facet normal 1 0 0\n  outer loop\n"
      "   vertex 0 -0.5 0.8\n   vertex 0 0.5 0.8\n   vertex 0 0.5 1.8\n"
      "  endloop\n endfacet\n"
      " facet normal 1 0 0\n  outer loop\n"
      "   vertex 0 -0.5 0.8\n   vertex 0 0.5 1.8\n   vertex 0 -0.5 1.8\n"
      "  endloop\n endfacet\n"
      "endsolid wall\n");
}

TEST(Workstation, SceneFilesAndMeshesLoadSaveAndReachTheWorker) {
  QTemporaryDir dir;
  ASSERT_TRUE(dir.isValid());
  MainWindow window(testOptions());
  window.show();
  ASSERT_TRUE(QTest::qWaitForWindowExposed(&window));

  // A built-in scene by name: shown in the panel and the 3D view.
  ASSERT_TRUE(window.loadScene("workbench"));
  const ik::Scene workbench = window.scene();
  ASSERT_FALSE(workbench.obstacles.empty());
  EXPECT_EQ(window.obstaclePanel().scene().obstacles.size(), workbench.obstacles.size());
  EXPECT_EQ(widgets::SceneViewAccess::obstacleActorCount(window.sceneView(0)),
            static_cast<int>(workbench.obstacles.size()));

  // Saved and read back: the same obstacles and targets.
  const QString file = dir.filePath("bench.json");
  ASSERT_TRUE(window.saveScene(file));
  window.setScene(ik::Scene{});
  ASSERT_TRUE(window.scene().obstacles.empty());
  ASSERT_TRUE(window.loadScene(file));
  ASSERT_EQ(window.scene().obstacles.size(), workbench.obstacles.size());
  ASSERT_EQ(window.scene().targets.size(), workbench.targets.size());
  for (std::size_t i = 0; i < workbench.obstacles.size(); ++i) {
    EXPECT_EQ(window.scene().obstacles[i].name, workbench.obstacles[i].name);
    EXPECT_LT((window.scene().obstacles[i].position_W - workbench.obstacles[i].position_W).norm(), 1e-9);
    EXPECT_LT((window.scene().obstacles[i].size - workbench.obstacles[i].size).norm(), 1e-9);
  }

  // A bad file is shown in the window and changes nothing.
  const QString bad = dir.filePath("bad.json");
  {
    QFile f(bad);
    ASSERT_TRUE(f.open(QIODevice::WriteOnly));
    f.write(
        "{\"reachlab_scene\": 1, \"name\": \"x\", \"obstacles\": [{\"name\": \"b\", \"type\": \"box\"}]}");
  }
  EXPECT_FALSE(window.loadScene(bad));
  EXPECT_TRUE(window.errorBanner().isVisible());
  EXPECT_TRUE(window.errorBanner().text().contains("bad.json")) << window.errorBanner().text().toStdString();
  EXPECT_EQ(window.scene().obstacles.size(), workbench.obstacles.size());

  // A mesh obstacle through the trunk: the worker's collision stage sees it.
  window.setScene(ik::Scene{});
  const QString stl = dir.filePath("wall.stl");
  writeWallStl(stl);
  ASSERT_TRUE(window.loadMesh(stl, 1.0));
  ASSERT_EQ(window.scene().obstacles.size(), 1u);
  EXPECT_EQ(window.scene().obstacles[0].shape, ik::ObstacleShape::Mesh);
  EXPECT_EQ(window.scene().obstacles[0].name, "wall");
  ASSERT_TRUE(window.openSource(demo("imaginary-box", true)));
  RL_WAIT_FOR(widgets::SceneViewAccess::collidingObstacleCount(window.sceneView(0)) == 1, 30000);
  // Saved with the mesh next to the scene file, it refers to it relatively and loads again.
  const QString with_mesh = dir.filePath("wall_scene.json");
  ASSERT_TRUE(window.saveScene(with_mesh));
  QFile saved(with_mesh);
  ASSERT_TRUE(saved.open(QIODevice::ReadOnly));
  EXPECT_TRUE(saved.readAll().contains("\"wall.stl\""));
  window.setScene(ik::Scene{});
  ASSERT_TRUE(window.loadScene(with_mesh));
  ASSERT_EQ(window.scene().obstacles.size(), 1u);
  ASSERT_TRUE(window.scene().obstacles[0].mesh);
  EXPECT_EQ(window.scene().obstacles[0].mesh->triangles.size(), 2u);
}

}  // namespace
}  // namespace reachlab::app

namespace reachlab::app {
namespace {

int niceOf(long tid) {
  errno = 0;
  return getpriority(PRIO_PROCESS, static_cast<id_t>(tid));
}

// The display lowers every thread but the worker; a thread inherits its creator's nice value
// and may not lower it again. A worker started from the lowered GUI thread (the second source
// opened) would run at the display's priority.
TEST(Workstation, AReopenedWorkerKeepsThePriorityTheProcessStartedWith) {
  int start_nice = 0;
  runAtStartPriority([&] { start_nice = niceOf(currentThreadId()); });
  MainWindow window(testOptions());
  window.show();
  ASSERT_TRUE(QTest::qWaitForWindowExposed(&window));
  for (int open = 0; open < 2; ++open) {
    ASSERT_TRUE(window.openSource(demo("arm-flex", true)));
    RL_WAIT_FOR(window.controller().framesShown() >= 2, 30000);
    auto promise = std::make_shared<std::promise<int>>();
    auto future = promise->get_future();
    window.controller().post([promise](pipeline::FrameSource&, pipeline::FrameProcessor&) {
      promise->set_value(niceOf(currentThreadId()));
    });
    ASSERT_EQ(future.wait_for(20s), std::future_status::ready);
    const int worker_nice = future.get();
    EXPECT_EQ(worker_nice, start_nice) << "open " << open;
    EXPECT_GT(niceOf(currentThreadId()), worker_nice) << "the GUI thread runs below the worker";
  }
}

}  // namespace
}  // namespace reachlab::app

namespace reachlab::app {
namespace {

// Valid reach samples per solver (analytic, numeric) of `frames` frames of `request` through
// the same pipeline with no window.
std::array<std::int64_t, 2> reachSamplesWithoutWindow(const widgets::SourceRequest& request,
                                                      const ik::Scene& scene, std::int64_t frames) {
  OpenedPipeline opened = openPipeline(request, std::nullopt, scene);
  pipeline::Runner runner(std::move(opened.source), std::move(opened.processor),
                          runnerOptionsFor(request, frames));
  std::array<std::int64_t, 2> counts{};
  runner.setFrameSink([&counts](const pipeline::Runner::ResultPtr& r) {
    for (int side = 0; side < 2; ++side) {
      counts[0] += r->reach.analytic[side].valid ? 1 : 0;
      counts[1] += r->reach.numeric[side].valid ? 1 : 0;
    }
  });
  runner.start();
  runner.waitUntilNotRunning(120.0);
  runner.stop();
  return counts;
}

// The reach samples come through the same per-frame tap as the charts: every processed frame's,
// not only the shown ones'. Side by side each 3D view shows its own solver's cloud.
TEST(Workstation, EveryProcessedFramesReachSamplesReachTheViews) {
  ik::Scene scene;
  scene.targets.push_back({"shelf", Eigen::Vector3d(0.45, -0.2, 1.2), 0.05});
  widgets::SourceRequest request = demo("arm-flex", false);
  request.loop = false;
  const std::int64_t frames = 40;
  const auto expected = reachSamplesWithoutWindow(request, scene, frames);
  ASSERT_GT(expected[0], 0);
  ASSERT_GT(expected[1], 0);

  MainWindow window(testOptions());
  window.show();
  ASSERT_TRUE(QTest::qWaitForWindowExposed(&window));
  widgets::ViewOptions view = window.controlPanel().viewOptions();
  view.side_by_side = true;
  window.setViewOptions(view);
  window.setScene(scene);
  ASSERT_TRUE(window.openSource(request, frames));
  RL_WAIT_FOR(window.controller().stats().state == pipeline::RunnerState::Finished, 60000);
  window.drainResults();
  EXPECT_EQ(window.controller().framesPublished(), frames);
  EXPECT_EQ(widgets::SceneViewAccess::reachPointCount(window.sceneView(0)), expected[0]);
  EXPECT_EQ(widgets::SceneViewAccess::reachPointCount(window.sceneView(1)), expected[1]);
  EXPECT_GT(widgets::SceneViewAccess::envelopeTriangleCount(window.sceneView(1)), 0);
  // Overlaid: the one view shows the Reach panel's solver (numeric by default).
  view.side_by_side = false;
  window.setViewOptions(view);
  EXPECT_EQ(widgets::SceneViewAccess::reachPointCount(window.sceneView(0)), expected[1]);
  EXPECT_EQ(widgets::SceneViewAccess::reachPointCount(window.sceneView(1)), 0);
}

}  // namespace
}  // namespace reachlab::app
