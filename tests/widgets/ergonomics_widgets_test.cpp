// The ergonomics widgets (issue 18): the predicted envelope in the 3D view (surface and
// voxels), the RULA timeline, the job row, the live prediction panel, the session's
// ergonomics tab with a real report, and the player showing the recorded scene, targets and
// cloud.
#include <gtest/gtest.h>

#include <QCheckBox>
#include <QLabel>
#include <QListWidget>
#include <QPushButton>
#include <QSignalSpy>
#include <QTableWidget>
#include <QTemporaryDir>
#include <QTest>

#include "reachlab/ik/manikin.h"
#include "reachlab/pipeline/ergonomics/anthropometry.h"
#include "reachlab/sessions/session_reader.h"
#include "reachlab/widgets/envelope_controls.h"
#include "reachlab/widgets/ergonomics_panel.h"
#include "reachlab/widgets/ergonomics_report_view.h"
#include "reachlab/widgets/job_progress.h"
#include "reachlab/widgets/prediction_panel.h"
#include "reachlab/widgets/scene_view.h"
#include "reachlab/widgets/session_player.h"
#include "rula_timeline.h"
#include "scene_view_access.h"
#include "target_answers.h"
#include "widgets/workbench_session.h"

namespace reachlab::widgets {
namespace {

ik::ReachGridResult workbenchGrid(int n) {
  const ik::Skeleton s = ik::defaultSkeleton(1.75);
  ik::ReachPredictor predictor(s, pipeline::loadScene("workbench"));
  return predictor.predictGrid(ik::envelopeGridAround(s, n));
}

TEST(ErgonomicsWidgets, PredictedEnvelopeAsSurfaceOrVoxels) {
  SceneView view("3D");
  view.resize(400, 300);
  view.show();
  ASSERT_TRUE(QTest::qWaitForWindowExposed(&view));
  EXPECT_EQ(SceneViewAccess::predictedCubeCount(view), 0);
  EXPECT_EQ(SceneViewAccess::predictedSurfaceTriangleCount(view), 0);
  const ik::ReachGridResult grid = workbenchGrid(8);
  ASSERT_GT(grid.reachable_count, 0u);
  view.setPredictedEnvelope(grid);
  EXPECT_EQ(view.predictedEnvelopeStyle(), EnvelopeStyle::Surface);
  EXPECT_GT(SceneViewAccess::predictedSurfaceTriangleCount(view), 0);
  EXPECT_EQ(SceneViewAccess::predictedCubeCount(view), 0);
  view.setPredictedEnvelopeStyle(EnvelopeStyle::Voxels);
  EXPECT_EQ(SceneViewAccess::predictedSurfaceTriangleCount(view), 0);
  // One cube per reachable point (every reachable point has its posture's RULA).
  EXPECT_EQ(SceneViewAccess::predictedCubeCount(view), static_cast<int>(grid.reachable_count));
  view.render();
  view.setPredictedEnvelopeVisible(false);
  EXPECT_EQ(SceneViewAccess::predictedCubeCount(view), 0);
  view.setPredictedEnvelopeVisible(true);
  view.clearPredictedEnvelope();
  EXPECT_EQ(SceneViewAccess::predictedCubeCount(view), 0);
  view.setPredictedEnvelope(ik::ReachGridResult{});  // nothing reachable: hidden
  EXPECT_EQ(SceneViewAccess::predictedCubeCount(view), 0);
  view.render();
}

TEST(ErgonomicsWidgets, RulaTimelineDrawsTheSeriesAndAsksForTheClickedTime) {
  RulaTimeline timeline;
  timeline.resize(500, 160);
  timeline.show();
  ASSERT_TRUE(QTest::qWaitForWindowExposed(&timeline));
  std::vector<double> t;
  std::vector<sessions::RulaFrame> frames;
  for (int i = 0; i <= 100; ++i) {
    t.push_back(i * 0.1);
    sessions::RulaFrame f;
    f.valid = i != 50;
    f.analytic = f.valid ? 2 + i / 30 : 0;
    f.numeric = f.valid ? 3 : 0;
    f.low = std::min(f.analytic, f.numeric);
    f.high = std::max(f.analytic, f.numeric);
    frames.push_back(f);
  }
  timeline.setSeries(t, frames);
  EXPECT_EQ(timeline.validFrameCount(), 100);
  timeline.setCursorTime(4.0);
  QSignalSpy clicked(&timeline, &RulaTimeline::timeClicked);
  const int right_end = timeline.width() - 8;  // the plot's right edge
  QTest::mouseClick(&timeline, Qt::LeftButton, {}, QPoint(right_end, 60));
  ASSERT_EQ(clicked.count(), 1);
  EXPECT_NEAR(clicked.front().front().toDouble(), 10.0, 0.05);
  EXPECT_NEAR(timeline.timeAt(36), 0.0, 1e-9);
  const QImage picture = timeline.grab().toImage();
  EXPECT_FALSE(picture.isNull());
}

TEST(ErgonomicsWidgets, JobRowShowsProgressAndPassesCancel) {
  JobProgress job;
  QSignalSpy cancel(&job, &JobProgress::cancelRequested);
  job.start("Computing");
  EXPECT_TRUE(job.running());
  job.setProgress(0.42);
  EXPECT_NEAR(job.progress(), 0.42, 1e-3);
  auto* button = job.findChild<QPushButton*>();
  ASSERT_NE(button, nullptr);
  button->click();
  EXPECT_EQ(cancel.count(), 1);
  EXPECT_TRUE(job.text().contains("cancelling"));
  job.finish("Cancelled.", false);
  EXPECT_FALSE(job.running());
  EXPECT_EQ(job.text(), "Cancelled.");
  EXPECT_FALSE(job.failed());
  job.start("Again");
  job.finish("The envelope failed: out of memory", true);
  EXPECT_TRUE(job.failed());
  job.start("Once more");
  EXPECT_FALSE(job.failed()) << "a new job starts without the old error";
}

TEST(ErgonomicsWidgets, AnswersReadAsTheVerdictWithThePredictedRula) {
  ik::ReachPrediction p;
  p.reachable = true;
  p.collision_free = true;
  p.balanced = true;
  p.rula.valid = true;
  p.rula.grand = 7;
  p.rula.action_level = 4;
  const sessions::TargetAnswer predicted = sessions::answerTarget("e_stop", nullptr, p);
  EXPECT_EQ(answerText(predicted), "reachable by prediction · RULA 7");
  EXPECT_EQ(answerText(predicted, true), "predicted · RULA 7");
  ik::TargetReach reached;
  reached.reached = true;
  EXPECT_EQ(answerText(sessions::answerTarget("b", &reached, p)), "reached in the session · RULA 7");
  p.reachable = false;
  p.residual = 0.734;
  const sessions::TargetAnswer neither = sessions::answerTarget("bin", nullptr, p);
  EXPECT_EQ(neither.verdict, "neither");
  EXPECT_EQ(answerText(neither), "neither (wrist 73 cm short)");
  EXPECT_NE(answerColour(neither), answerColour(predicted));
  EXPECT_TRUE(answerDetails(neither).contains("unreachable"));
}

TEST(ErgonomicsWidgets, PredictionPanelSelectsABodyAndShowsItsAnswersAndEnvelope) {
  PredictionPanel panel;
  panel.show();
  EXPECT_EQ(panel.body(), "subject");
  panel.setBody("f05");
  EXPECT_EQ(panel.body(), "f05");
  QSignalSpy predict(&panel, &PredictionPanel::predictRequested);
  QSignalSpy envelope(&panel, &PredictionPanel::envelopeRequested);
  EXPECT_TRUE(panel.requestPrediction());
  EXPECT_TRUE(panel.requestEnvelope());
  EXPECT_EQ(predict.count(), 1);
  EXPECT_EQ(envelope.count(), 1);
  panel.startJob("running");
  EXPECT_FALSE(panel.requestPrediction()) << "one job at a time";
  panel.finishJob("done", false);
  ik::ReachPrediction p;
  p.reachable = true;
  p.rula.valid = true;
  p.rula.grand = 3;
  p.rula.action_level = 2;
  panel.showAnswers("subject", {sessions::answerTarget("x", nullptr, p)});
  EXPECT_EQ(panel.table()->rowCount(), 0) << "answers for another body than the one selected";
  panel.showAnswers("f05", {sessions::answerTarget("x", nullptr, p)});
  ASSERT_EQ(panel.table()->rowCount(), 1);
  EXPECT_EQ(panel.answer(0), "predicted · RULA 3");
  QSignalSpy display(&panel, &PredictionPanel::envelopeDisplayChanged);
  panel.setEnvelope("f05", workbenchGrid(5));
  EXPECT_EQ(display.count(), 1);
  ASSERT_TRUE(panel.envelope().has_value());
  EXPECT_TRUE(panel.summaryText().contains("Predicted envelope of f05"));
  panel.setBody("m95");  // another body: its answers and envelope are not these
  EXPECT_EQ(panel.table()->rowCount(), 0);
  EXPECT_FALSE(panel.envelope().has_value());
}

class ErgonomicsSession : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    s_dir = new QTemporaryDir;
    s_path = testing::recordWorkbenchSession(s_dir->filePath("workbench.h5").toStdString(), 2.0);
  }
  static void TearDownTestSuite() {
    delete s_dir;
    s_dir = nullptr;
  }
  static inline QTemporaryDir* s_dir = nullptr;
  static inline std::string s_path;
};

TEST_F(ErgonomicsSession, PlayerShowsTheRecordedSceneTargetsAndCloudSoFar) {
  SessionPlayer player;
  player.resize(1200, 500);
  player.show();
  ASSERT_TRUE(player.open(QString::fromStdString(s_path)));
  EXPECT_EQ(player.scene().name, "workbench");
  EXPECT_EQ(SceneViewAccess::obstacleActorCount(player.sceneView()),
            static_cast<int>(player.scene().obstacles.size()));
  EXPECT_GT(SceneViewAccess::obstacleActorCount(player.sceneView()), 0);
  const std::size_t at_start = player.cloudSampleCount();
  EXPECT_EQ(at_start, 4u) << "frame 0: both wrists of both solvers";
  player.seek(player.frameCount() - 1);
  const std::size_t at_end = player.cloudSampleCount();
  EXPECT_EQ(at_end, 4u * static_cast<std::size_t>(player.frameCount()));
  EXPECT_EQ(SceneViewAccess::reachPointCount(player.sceneView()), static_cast<int>(at_end));
  player.seek(10);  // back in time: the cloud is that of frames 0..10 again
  EXPECT_EQ(player.cloudSampleCount(), 44u);
  EXPECT_EQ(SceneViewAccess::reachPointCount(player.sceneView()), 44);
}

TEST_F(ErgonomicsSession, TheTabShowsTheReportOfTheBodiesChosen) {
  ErgonomicsPanel panel;
  panel.resize(1400, 900);
  panel.show();
  QSignalSpy evaluate(&panel, &ErgonomicsPanel::evaluateRequested);
  EXPECT_FALSE(panel.requestEvaluation()) << "no session yet";
  EXPECT_TRUE(panel.jobProgress().text().contains("Open a session"));
  panel.setSession(QString::fromStdString(s_path));
  panel.setBodyChecked("subject", false);
  EXPECT_FALSE(panel.requestEvaluation()) << "no body ticked";
  panel.setBodyChecked("subject", true);
  panel.setBodyChecked("f05", true);
  panel.envelopeControls().setGridPoints(6);
  EXPECT_TRUE(panel.requestEvaluation());
  EXPECT_EQ(evaluate.count(), 1);
  const sessions::ErgonomicOptions options = panel.options();
  ASSERT_EQ(options.manikins, (std::vector<std::string>{"subject", "f05"}));
  EXPECT_EQ(options.envelope_points, 6);
  // What the app's job would build, shown.
  const sessions::SessionReader reader(s_path);
  auto report = std::make_shared<sessions::ErgonomicReport>(sessions::buildErgonomicReport(reader, options));
  QSignalSpy display(&panel, &ErgonomicsPanel::envelopeDisplayChanged);
  panel.showReport(report);
  EXPECT_GE(display.count(), 1);
  const ErgonomicsReportView& view = panel.reportView();
  ASSERT_EQ(view.targetTable()->columnCount(), 2);
  ASSERT_EQ(view.targetTable()->rowCount(), static_cast<int>(report->scene.targets.size()));
  for (int row = 0; row < view.targetTable()->rowCount(); ++row) {
    const QString target = view.targetTable()->verticalHeaderItem(row)->text();
    const QString answer = view.targetTable()->item(row, 1)->text();
    if (target == "impossible_bin") {
      EXPECT_TRUE(answer.startsWith("neither")) << answer.toStdString();
    }
    EXPECT_EQ(answer, answerText(report->bodies[1].targets[static_cast<std::size_t>(row)]));
  }
  EXPECT_EQ(view.timeline()->validFrameCount(), static_cast<int>(report->frames));
  EXPECT_EQ(view.isoTable()->rowCount(), 4);
  EXPECT_FALSE(view.worstList()->count() == 0);
  EXPECT_FALSE(view.picture()->pixmap(Qt::ReturnByValue).isNull());
  EXPECT_TRUE(view.bodySummary().contains("predicted envelope"));
  // What the scores stand on: the report's inferred and unknown inputs, by name.
  ASSERT_FALSE(report->unknown_inputs.empty());
  EXPECT_TRUE(view.inputsText().contains(QString::fromStdString(report->unknown_inputs.front())))
      << view.inputsText().toStdString();
  EXPECT_TRUE(view.inputsText().contains(QString::fromStdString(report->inferred_inputs.front())));
  ASSERT_NE(panel.shownEnvelope(), nullptr);
  EXPECT_EQ(panel.shownEnvelope()->cells.size(), 216u);
  // A target's answer clicked shows the posture predicted for that body.
  const qint64 worst_picture = view.picture()->pixmap(Qt::ReturnByValue).cacheKey();
  emit view.targetTable()->cellClicked(0, 1);
  EXPECT_FALSE(view.picture()->pixmap(Qt::ReturnByValue).isNull());
  EXPECT_NE(view.picture()->pixmap(Qt::ReturnByValue).cacheKey(), worst_picture);
  // The worst frame list asks the player to go there.
  QSignalSpy frame(&panel, &ErgonomicsPanel::frameRequested);
  QListWidgetItem* first = view.worstList()->item(0);
  emit view.worstList()->itemDoubleClicked(first);
  ASSERT_EQ(frame.count(), 1);
  EXPECT_EQ(frame.front().front().toInt(), first->data(Qt::UserRole).toInt());
  panel.reportView().setShownBody(1);
  EXPECT_EQ(panel.shownBody(), 1);
  EXPECT_TRUE(view.bodySummary().contains("recorded wrist goals"));
}

}  // namespace
}  // namespace reachlab::widgets
