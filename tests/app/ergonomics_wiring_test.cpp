// The ergonomics controllers as the workstation wires them (issue 18): the live Ergonomics tab
// predicts the scene's targets and the envelope for the chosen manikin on a background job and
// shows the envelope in the 3D view, exports it as VTP, and drops it when the scene changes; the
// session window's Ergonomics tab evaluates a recorded session and draws the chosen body's
// envelope in the player; the background job passes Cancel and errors through.
#include <gtest/gtest.h>

#include <QFile>
#include <QTableWidget>
#include <QTemporaryDir>
#include <QTest>
#include <QThread>
#include <atomic>
#include <stdexcept>

#include "gui/background_job.h"
#include "gui/live_ergonomics.h"
#include "gui/main_window.h"
#include "gui/session_ergonomics.h"
#include "reachlab/pipeline/scene/scene_file.h"
#include "reachlab/widgets/envelope_controls.h"
#include "reachlab/widgets/ergonomics_panel.h"
#include "reachlab/widgets/ergonomics_report_view.h"
#include "reachlab/widgets/job_progress.h"
#include "reachlab/widgets/prediction_panel.h"
#include "reachlab/widgets/scene_view.h"
#include "reachlab/widgets/session_player.h"
#include "scene_view_access.h"
#include "support/qt_wait.h"
#include "widgets/workbench_session.h"

namespace reachlab::app {
namespace {

MainWindowOptions testOptions() {
  MainWindowOptions o;
  o.use_settings = false;
  return o;
}

widgets::SourceRequest demo() {
  widgets::SourceRequest r;
  r.kind = widgets::SourceKind::Synthetic;
  r.motion = "forward-reach";
  r.real_time = false;
  r.loop = false;
  return r;
}

TEST(ErgonomicsBackgroundJob, ReportsProgressPassesCancelAndErrors) {
  BackgroundJob job;
  std::atomic<bool> stopped_early{false};
  bool cancelled = false;
  QString error = "not called";
  ASSERT_TRUE(job.start(
      [&](const BackgroundJob::Progress& progress) {
        for (int i = 0; i < 10000; ++i) {
          if (!progress(i / 10000.0)) {
            stopped_early = true;
            return;
          }
          QThread::msleep(1);
        }
      },
      [&](bool c, const QString& e) {
        cancelled = c;
        error = e;
      }));
  EXPECT_FALSE(job.start([](const BackgroundJob::Progress&) {}, nullptr)) << "one job at a time";
  QTest::qWait(50);
  job.cancel();
  job.waitUntilFinished();
  EXPECT_TRUE(stopped_early);
  EXPECT_TRUE(cancelled);
  EXPECT_TRUE(error.isEmpty());

  ASSERT_TRUE(job.start([](const BackgroundJob::Progress&) { throw std::runtime_error("disk full"); },
                        [&](bool c, const QString& e) {
                          cancelled = c;
                          error = e;
                        }));
  job.waitUntilFinished();
  EXPECT_FALSE(cancelled);
  EXPECT_EQ(error, "disk full");
}

TEST(ErgonomicsWiring, LivePredictionNeedsASourceThenAnswersTheWorkbenchForF05) {
  MainWindow window(testOptions());
  window.resize(1500, 950);
  window.show();
  ASSERT_TRUE(QTest::qWaitForWindowExposed(&window));
  window.setScene(pipeline::loadScene("workbench"));
  widgets::PredictionPanel& panel = window.predictionPanel();
  EXPECT_FALSE(window.liveErgonomics().predictTargets());
  EXPECT_TRUE(panel.jobProgress().text().contains("Open a source first"))
      << panel.jobProgress().text().toStdString();

  ASSERT_TRUE(window.openSource(demo(), 10));
  RL_WAIT_FOR(window.controller().stats().state == pipeline::RunnerState::Finished, 60000);
  panel.setBody("f05");
  ASSERT_TRUE(window.liveErgonomics().predictTargets()) << panel.jobProgress().text().toStdString();
  window.liveErgonomics().job().waitUntilFinished();
  ASSERT_EQ(panel.table()->rowCount(), 4) << panel.jobProgress().text().toStdString();
  int impossible_rows = 0;
  for (int row = 0; row < 4; ++row) {
    if (panel.table()->verticalHeaderItem(row)->text() != "impossible_bin") continue;
    ++impossible_rows;
    EXPECT_TRUE(panel.answer(row).startsWith("neither")) << panel.answer(row).toStdString();
  }
  EXPECT_EQ(impossible_rows, 1);

  panel.envelopeControls().setGridPoints(6);
  ASSERT_TRUE(window.liveErgonomics().computeEnvelope());
  window.liveErgonomics().job().waitUntilFinished();
  ASSERT_TRUE(panel.envelope().has_value()) << panel.jobProgress().text().toStdString();
  EXPECT_EQ(panel.envelope()->cells.size(), 216u);
  widgets::SceneView& view = window.sceneView(0);
  EXPECT_GT(widgets::SceneViewAccess::predictedSurfaceTriangleCount(view), 0);
  panel.envelopeControls().setStyle(widgets::EnvelopeStyle::Voxels);
  EXPECT_EQ(widgets::SceneViewAccess::predictedCubeCount(view),
            static_cast<int>(panel.envelope()->reachable_count));
  panel.envelopeControls().setEnvelopeShown(false);
  EXPECT_EQ(widgets::SceneViewAccess::predictedCubeCount(view), 0);

  QTemporaryDir dir;
  const QString vtp = dir.filePath("f05.vtp");
  panel.envelopeControls().exportTo(vtp);
  QFile file(vtp);
  ASSERT_TRUE(file.open(QIODevice::ReadOnly)) << panel.jobProgress().text().toStdString();
  const QByteArray text = file.readAll();
  EXPECT_TRUE(text.contains("<VTKFile type=\"PolyData\""));
  EXPECT_TRUE(text.contains(QByteArray("NumberOfPoints=\"") +
                            QByteArray::number(static_cast<qulonglong>(panel.envelope()->reachable_count))))
      << text.left(400).toStdString();

  // An edited scene makes the answers and the envelope stale.
  window.setScene(pipeline::loadScene("side-box"));
  EXPECT_EQ(panel.table()->rowCount(), 0);
  EXPECT_FALSE(panel.envelope().has_value());
  panel.envelopeControls().setEnvelopeShown(true);
  EXPECT_EQ(widgets::SceneViewAccess::predictedCubeCount(view), 0);
}

TEST(ErgonomicsWiring, SessionTabEvaluatesAndDrawsTheEnvelopeInThePlayer) {
  QTemporaryDir dir;
  const std::string path = testing::recordWorkbenchSession(dir.filePath("workbench.h5").toStdString(), 1.0);
  MainWindow window(testOptions());
  window.show();
  ASSERT_TRUE(QTest::qWaitForWindowExposed(&window));
  ASSERT_TRUE(window.openSession(QString::fromStdString(path)));
  widgets::ErgonomicsPanel& panel = window.ergonomicsPanel();
  EXPECT_EQ(panel.session(), QString::fromStdString(path)) << "opening a session sets the tab's file";
  for (const char* id : {"subject", "f05", "f50", "f95", "m05", "m50", "m95"})
    panel.setBodyChecked(id, false);
  panel.setBodyChecked("m95", true);
  panel.envelopeControls().setGridPoints(6);
  ASSERT_TRUE(window.sessionErgonomics().evaluate());
  EXPECT_FALSE(window.sessionErgonomics().evaluate()) << "one evaluation at a time";
  window.sessionErgonomics().job().waitUntilFinished();
  ASSERT_NE(window.sessionErgonomics().report(), nullptr) << panel.jobProgress().text().toStdString();
  ASSERT_EQ(window.sessionErgonomics().report()->bodies.size(), 1u);
  EXPECT_EQ(window.sessionErgonomics().report()->bodies[0].id, "m95");
  EXPECT_EQ(panel.reportView().targetTable()->rowCount(), 4);
  widgets::SceneView& view = window.sessionPlayer().sceneView();
  ASSERT_NE(panel.shownEnvelope(), nullptr);
  EXPECT_GT(widgets::SceneViewAccess::predictedSurfaceTriangleCount(view), 0);

  const QString vtp = QString::fromStdString(dir.filePath("m95.vtp").toStdString());
  EXPECT_TRUE(window.sessionErgonomics().exportEnvelope(vtp)) << panel.jobProgress().text().toStdString();
  EXPECT_TRUE(QFile::exists(vtp));
  EXPECT_FALSE(window.sessionErgonomics().exportEnvelope(dir.filePath("m95.obj")));
  EXPECT_TRUE(panel.jobProgress().text().contains("not exported"))
      << panel.jobProgress().text().toStdString();

  const QString html = dir.filePath("html");
  ASSERT_TRUE(window.sessionErgonomics().writeHtml(html));
  window.sessionErgonomics().job().waitUntilFinished();
  EXPECT_TRUE(QFile::exists(html + "/ergonomics.html")) << panel.jobProgress().text().toStdString();
}

}  // namespace
}  // namespace reachlab::app
