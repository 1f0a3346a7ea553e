// Issue 20's newcomer defects, each as a person would meet it in the workstation.
#include <gtest/gtest.h>

#include <QAction>
#include <QApplication>
#include <QDialog>
#include <QLabel>
#include <QScreen>
#include <QSettings>
#include <QTemporaryDir>
#include <QTest>
#include <QTextBrowser>

#include "gui/main_window.h"
#include "gui/startup.h"
#include "reachlab/widgets/calibration_flow.h"
#include "reachlab/widgets/error_banner.h"
#include "reachlab/widgets/pipeline_status_bar.h"
#include "reachlab/widgets/recording_panel.h"
#include "reachlab/widgets/scene_view.h"
#include "reachlab/widgets/session_player.h"
#include "reachlab/widgets/stereo_view.h"
#include "scene_view_access.h"
#include "support/qt_wait.h"

namespace reachlab::app {
namespace {

MainWindowOptions testOptions() {
  MainWindowOptions o;
  o.use_settings = false;
  return o;
}

widgets::SourceRequest demo(const std::string& motion, bool real_time) {
  widgets::SourceRequest r;
  r.kind = widgets::SourceKind::Synthetic;
  r.motion = motion;
  r.real_time = real_time;
  r.loop = false;
  return r;
}

// A scene typo made the window 2445 px wide on a 1600 px screen: the banner's label and the
// status bar's error field each took the whole message as their minimum width.
TEST(Newcomer, ALongErrorWrapsInsideTheWindow) {
  MainWindow window(testOptions());
  window.resize(1200, 800);
  window.show();
  ASSERT_TRUE(QTest::qWaitForWindowExposed(&window));
  const QString path = "/home/someone/projects/reachability/" + QString(300, 'x') + "/scene_with_a_typo.json";
  window.showError("Cannot load the scene:",
                   path + ": obstacles[2].size[1]: expected a number, got a string");
  QApplication::processEvents();
  QTest::qWait(50);
  EXPECT_LE(window.width(), 1200);
  EXPECT_LE(window.minimumSizeHint().width(), 1200);
  EXPECT_LE(window.errorBanner().width(), window.width());
  EXPECT_TRUE(window.errorBanner().text().contains("scene_with_a_typo.json"));  // the whole message
  EXPECT_TRUE(window.pipelineStatusBar().errorText().contains("expected a number"));
  // The Dismiss button stays inside the window.
  auto* dismiss = window.errorBanner().findChild<QWidget*>("DismissButton");
  ASSERT_NE(dismiss, nullptr);
  EXPECT_LE(dismiss->mapTo(&window, QPoint(dismiss->width(), 0)).x(), window.width());
}

// After a source that fails to open, the old source's last frame stayed on screen.
TEST(Newcomer, AFailedSourceClearsTheViews) {
  MainWindow window(testOptions());
  window.show();
  ASSERT_TRUE(QTest::qWaitForWindowExposed(&window));
  ASSERT_TRUE(window.openSource(demo("arm-flex", false), 5));
  RL_WAIT_FOR(window.lastShownIndex() >= 0, 30000);
  ASSERT_EQ(window.stereoView(0).imageSize(), cv::Size(640, 480));
  EXPECT_FALSE(window.openSource(demo("no-such-motion", false)));
  EXPECT_FALSE(window.controller().isOpen());
  EXPECT_EQ(window.lastShownIndex(), -1);
  for (int side = 0; side < 2; ++side) {
    EXPECT_NE(window.stereoView(side).imageSize(), cv::Size(640, 480)) << side;
    EXPECT_EQ(window.stereoView(side).overlayLineCount(), 0) << side;
  }
  EXPECT_FALSE(
      widgets::SceneViewAccess::skeletonVisible(window.sceneView(0), widgets::SkeletonSlot::Analytic));
  EXPECT_TRUE(window.errorBanner().isVisible());
  EXPECT_TRUE(window.errorBanner().text().contains("no-such-motion"));
  // A good source afterwards shows frames again.
  ASSERT_TRUE(window.openSource(demo("arm-flex", false), 5));
  RL_WAIT_FOR(window.lastShownIndex() >= 0, 30000);
  EXPECT_EQ(window.stereoView(0).imageSize(), cv::Size(640, 480));
  EXPECT_TRUE(
      widgets::SceneViewAccess::skeletonVisible(window.sceneView(0), widgets::SkeletonSlot::Analytic));
}

// `reachlab --open-session F` and `--calibrate` did nothing without --screenshot.
TEST(Newcomer, OpenSessionAndCalibrateOpenTheirWindowsInAnInteractiveRun) {
  QTemporaryDir dir;
  ASSERT_TRUE(dir.isValid());
  const QString path = dir.filePath("take.h5");
  {
    MainWindow recorder(testOptions());
    recorder.show();
    ASSERT_TRUE(QTest::qWaitForWindowExposed(&recorder));
    ASSERT_TRUE(recorder.openSource(demo("arm-flex", true), 8));
    recorder.recordingPanel().setPath(path);
    ASSERT_TRUE(recorder.recordingPanel().start());
    RL_WAIT_FOR(recorder.controller().stats().state == pipeline::RunnerState::Finished, 60000);
    ASSERT_GT(recorder.recordingPanel().stop().frames_written, 0);
  }
  MainWindow window(testOptions());
  window.show();
  ASSERT_TRUE(QTest::qWaitForWindowExposed(&window));
  StartupOptions options;
  options.open_session = path.toStdString();
  options.seek = 3;
  options.calibrate = true;
  ASSERT_TRUE(window.openSource(demo("arm-flex", true)));
  openRequestedWindows(window, options, true);
  EXPECT_TRUE(window.sessionWindow().isVisible());
  EXPECT_EQ(window.sessionPlayer().currentFrame(), 3);
  // The calibration opens on the first frame shown, at the skeleton step, with that frame.
  RL_WAIT_FOR(window.calibrationWindow().isVisible(), 30000);
  EXPECT_EQ(window.calibrationFlow().currentStep(), widgets::CalibrationStepId::Skeleton);
}

}  // namespace
}  // namespace reachlab::app

namespace reachlab::app {
namespace {

// Frame 0 of imaginary-box has bent arms while the prompt says "arms hanging": the calibration
// window's frame bar runs the source to the frame asked for and the skeleton step takes it.
TEST(Newcomer, TheCalibrationFrameCanBeChosen) {
  MainWindow window(testOptions());
  window.show();
  ASSERT_TRUE(QTest::qWaitForWindowExposed(&window));
  ASSERT_TRUE(window.openSource(demo("imaginary-box", true)));
  RL_WAIT_FOR(window.lastShownIndex() >= 0, 30000);
  window.showCalibration();
  auto* bar = window.calibrationWindow().findChild<QLabel*>("SkeletonFrameLabel");
  ASSERT_NE(bar, nullptr);
  window.goToFrame(25);
  RL_WAIT_FOR(bar->text().contains("frame 25 "), 60000);
  EXPECT_EQ(window.lastShownIndex(), 25);
  EXPECT_EQ(window.calibrationFlow().currentStep(), widgets::CalibrationStepId::Skeleton);
  // Start reopens the user's own source (real time, looping), not the run to frame 25.
  EXPECT_TRUE(window.controlPanel().sourceRequest().real_time);
}

// Help held only About.
TEST(Newcomer, HelpSaysWhatToDoFirstAndListsTheShortcuts) {
  MainWindow window(testOptions());
  window.show();
  ASSERT_TRUE(QTest::qWaitForWindowExposed(&window));
  auto* start_here = window.findChild<QAction*>("GettingStartedAction");
  auto* keys = window.findChild<QAction*>("ShortcutsAction");
  ASSERT_NE(start_here, nullptr);
  ASSERT_NE(keys, nullptr);
  start_here->trigger();
  auto* guide = window.findChild<QDialog*>("GettingStartedWindow");
  ASSERT_NE(guide, nullptr);
  EXPECT_TRUE(guide->isVisible());
  const QString text = guide->findChild<QTextBrowser*>("HelpText")->toPlainText();
  for (const char* step : {"Choose the source", "Load the scene", "Calibrate", "Record"})
    EXPECT_TRUE(text.contains(step)) << step;
  keys->trigger();
  const QString shortcuts =
      window.findChild<QDialog*>("ShortcutsWindow")->findChild<QTextBrowser*>("HelpText")->toPlainText();
  for (const char* entry : {"F5", "Start", "Space", "Ctrl+L", "Ctrl+Z"})
    EXPECT_TRUE(shortcuts.contains(entry)) << entry << "\n" << shortcuts.toStdString();
}

// The last source, scene and session were not remembered.
TEST(Newcomer, TheLastSourceSceneAndSessionAreRemembered) {
  QTemporaryDir dir;
  ASSERT_TRUE(dir.isValid());
  QCoreApplication::setOrganizationName("ReachLabTest");
  QCoreApplication::setApplicationName("newcomer_test");
  QSettings::setPath(QSettings::NativeFormat, QSettings::UserScope, dir.path());
  QSettings::setPath(QSettings::IniFormat, QSettings::UserScope, dir.path());
  const QString session = dir.filePath("take.h5");
  MainWindowOptions with_settings;
  with_settings.use_settings = true;
  {
    MainWindow window(with_settings);
    window.show();
    ASSERT_TRUE(QTest::qWaitForWindowExposed(&window));
    EXPECT_FALSE(window.remembered().source.has_value());
    ASSERT_TRUE(window.loadScene("workbench"));
    window.recordingPanel().setPath(session);
    ASSERT_TRUE(window.openSource(demo("lateral-reach", true), 30));
    ASSERT_TRUE(window.recordingPanel().start());
    RL_WAIT_FOR(window.controller().stats().state == pipeline::RunnerState::Finished, 60000);
    window.recordingPanel().stop();
    ASSERT_TRUE(window.openSession(session));
    window.close();
  }
  MainWindow again(with_settings);
  ASSERT_TRUE(again.remembered().source.has_value());
  EXPECT_EQ(again.remembered().source->motion, "lateral-reach");
  EXPECT_EQ(again.remembered().scene, "workbench");
  EXPECT_EQ(again.remembered().session, session);
  auto* reopen = again.findChild<QAction*>("ReopenSessionAction");
  ASSERT_NE(reopen, nullptr);
  EXPECT_TRUE(reopen->isEnabled());
  EXPECT_TRUE(reopen->text().contains("take.h5"));
  reopen->trigger();
  EXPECT_TRUE(again.sessionWindow().isVisible());
  EXPECT_GT(again.sessionPlayer().frameCount(), 0);
}

}  // namespace
}  // namespace reachlab::app
