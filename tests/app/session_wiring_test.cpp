// The part-2 widgets reached from the workstation: the Session dock records the live pipeline,
// Session ▸ Open session plays the file back, and an applied calibration rebuilds the solvers.
#include <gtest/gtest.h>

#include <QAction>
#include <QApplication>
#include <QDockWidget>
#include <QStatusBar>
#include <QTemporaryDir>
#include <QTest>

#include "gui/main_window.h"
#include "gui/pipeline_factory.h"
#include "reachlab/widgets/calibration_flow.h"
#include "reachlab/widgets/pipeline_status_bar.h"
#include "reachlab/widgets/recording_panel.h"
#include "reachlab/widgets/session_player.h"
#include "support/qt_wait.h"

namespace reachlab::app {
namespace {

widgets::SourceRequest demo(bool real_time) {
  widgets::SourceRequest r;
  r.kind = widgets::SourceKind::Synthetic;
  r.motion = "arm-flex";
  r.real_time = real_time;
  r.loop = false;
  return r;
}

MainWindowOptions testOptions() {
  MainWindowOptions o;
  o.use_settings = false;
  return o;
}

TEST(WorkstationSession, TheSessionDockAndTheMenuActionsExist) {
  MainWindow window(testOptions());
  window.show();
  ASSERT_TRUE(QTest::qWaitForWindowExposed(&window));
  auto* dock = window.findChild<QDockWidget*>("SessionDock");
  ASSERT_NE(dock, nullptr);
  EXPECT_TRUE(dock->isVisible());
  EXPECT_EQ(dock->widget(), &window.recordingPanel());
  EXPECT_NE(window.findChild<QAction*>("OpenSessionAction"), nullptr);
  EXPECT_NE(window.findChild<QAction*>("CalibrateAction"), nullptr);
}

TEST(WorkstationSession, RecordedDemoFramesPlayBackWithTheSameFrameCount) {
  QTemporaryDir dir;
  ASSERT_TRUE(dir.isValid());
  const QString path = dir.filePath("recorded.h5");
  MainWindow window(testOptions());
  window.show();
  ASSERT_TRUE(QTest::qWaitForWindowExposed(&window));
  // Real time: the clip plays at its own rate, so recording starts before it ends.
  ASSERT_TRUE(window.openSource(demo(true), 12));
  widgets::RecordingPanel& panel = window.recordingPanel();
  panel.setPath(path);
  ASSERT_TRUE(panel.start()) << panel.status().error.toStdString();
  RL_WAIT_FOR(window.controller().stats().state == pipeline::RunnerState::Finished, 60000);
  const sessions::SessionWriterStats stats = panel.stop();
  ASSERT_GT(stats.frames_written, 0);
  EXPECT_EQ(stats.frames_written, stats.frames_received);
  EXPECT_EQ(stats.frames_dropped, 0);
  EXPECT_LE(stats.frames_written, 12);

  ASSERT_TRUE(window.openSession(path)) << window.sessionPlayer().statusText().toStdString();
  EXPECT_TRUE(window.sessionWindow().isVisible());
  EXPECT_EQ(window.sessionPlayer().frameCount(), stats.frames_written);
  window.sessionPlayer().seek(window.sessionPlayer().frameCount() - 1);
  EXPECT_TRUE(window.sessionPlayer().shownPosture(ik::SolverKind::Numeric).valid);
}

TEST(WorkstationSession, AnAppliedCalibrationRebuildsTheSolversWithItsSkeleton) {
  MainWindow window(testOptions());
  window.show();
  ASSERT_TRUE(QTest::qWaitForWindowExposed(&window));
  ASSERT_TRUE(window.openSource(demo(false), 5));
  const OpenedPipeline reference = openPipeline(demo(false));
  ASSERT_TRUE(reference.calibration.has_value());
  EXPECT_DOUBLE_EQ(window.pipelineSkeleton().upper_arm_length[0], reference.skeleton.upper_arm_length[0]);

  widgets::CalibrationOutcome outcome;
  outcome.calibration = *reference.calibration;
  outcome.skeleton = reference.skeleton;
  outcome.skeleton.upper_arm_length = {0.31, 0.31};
  emit window.calibrationFlow().calibrationApplied(outcome);
  EXPECT_DOUBLE_EQ(window.pipelineSkeleton().upper_arm_length[0], 0.31);
  EXPECT_NE(window.pipelineStatusBar().currentMessage().indexOf("calibrated skeleton"), -1);
  RL_WAIT_FOR(window.controller().stats().state == pipeline::RunnerState::Finished, 60000);
  EXPECT_EQ(window.controller().framesPublished(), 5);
}

}  // namespace
}  // namespace reachlab::app
