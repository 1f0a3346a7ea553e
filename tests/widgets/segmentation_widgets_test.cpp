// The GUI of segmentation without a green screen (issue 21): the calibration flow's empty-scene
// step on the synthetic performer's room (capture, the learned model, the silhouette preview,
// the outcome's method), and the Pipeline tab's segmentation panel (a clear state when no empty
// scene was captured, the capture request, the method choice).
#include <gtest/gtest.h>

#include <QApplication>
#include <QComboBox>
#include <QDir>
#include <QPushButton>
#include <QSignalSpy>
#include <QTest>

#include "background_step.h"
#include "reachlab/pipeline/performer/performer_motion.h"
#include "reachlab/pipeline/performer/performer_renderer.h"
#include "reachlab/pipeline/performer/synthetic_source.h"
#include "reachlab/widgets/calibration_flow.h"
#include "reachlab/widgets/palette.h"
#include "reachlab/widgets/segmentation_panel.h"

namespace reachlab::widgets {
namespace {

void saveScreenshot(QWidget& widget, const char* name) {
  const QByteArray dir = qgetenv("REACHLAB_SCREENSHOT_DIR");
  if (dir.isEmpty()) return;
  QDir().mkpath(QString::fromUtf8(dir));
  widget.grab().save(QDir(QString::fromUtf8(dir)).filePath(name));
}

// The performer's office room: empty (the performer far under the floor, unseen) or the
// performer in the calibration posture, a new noisy frame per grab.
struct Room {
  pipeline::SyntheticSourceOptions options = [] {
    pipeline::SyntheticSourceOptions o;
    o.appearance.chroma_key = false;
    return o;
  }();
  pipeline::SyntheticSource source{options};
  pipeline::PerformerRenderer renderer{source.model(), source.rig(), options.appearance};
  pipeline::PerformerPose rest = pipeline::calibrationPose(source.model());
  bool empty = true;
  std::int64_t frame = 0;

  bool grab(cv::Mat& left, cv::Mat& right, QString& caption) {
    std::array<pipeline::ViewVisibility, 2> visibility{};
    cv::Mat l, r;
    if (empty)
      renderer.renderEmpty(frame, l, r);
    else
      renderer.render(rest, frame, l, r, visibility);
    left = l;
    right = r;
    caption = QString("%1 frame %2").arg(empty ? "empty room," : "calibration posture,").arg(frame++);
    return true;
  }
};

TEST(BackgroundStep, CapturesTheEmptyRoomAndPreviewsTheSubjectsSilhouette) {
  Room room;
  applyDarkTheme(*qApp);
  BackgroundStep step;
  step.resize(1400, 700);
  step.show();
  ASSERT_TRUE(QTest::qWaitForWindowExposed(&step));
  EXPECT_FALSE(step.startCapture());  // no frames yet
  EXPECT_TRUE(step.statusText().contains("No frame")) << step.statusText().toStdString();
  step.setFrameGrabber([&](cv::Mat& l, cv::Mat& r, QString& c) { return room.grab(l, r, c); });
  QSignalSpy learned(&step, &BackgroundStep::backgroundLearned);
  ASSERT_TRUE(step.startCapture(12));
  EXPECT_TRUE(step.capturing());
  for (int i = 0; i < 12; ++i) EXPECT_TRUE(step.captureFrame());
  EXPECT_FALSE(step.capturing());
  ASSERT_EQ(learned.count(), 1);
  ASSERT_TRUE(step.background());
  EXPECT_EQ(step.background()->frames, 12);
  EXPECT_TRUE(step.statusText().contains("learned")) << step.statusText().toStdString();
  room.empty = false;  // the subject steps back in
  step.refreshPreview();
  for (int v = 0; v < 2; ++v) {
    EXPECT_GT(step.subjectFraction(v), 0.03) << v;  // the person, ...
    EXPECT_LT(step.subjectFraction(v), 0.15) << v;  // ... not the room
  }
  saveScreenshot(step, "background_step.png");
  QSignalSpy cleared(&step, &BackgroundStep::backgroundCleared);
  step.clear();
  EXPECT_EQ(cleared.count(), 1);
  EXPECT_FALSE(step.background());
}

TEST(BackgroundStep, ARepeatedFrameIsNotCapturedTwice) {
  Room room;
  BackgroundStep step;
  cv::Mat left, right;
  QString caption;
  room.grab(left, right, caption);
  step.setFrameGrabber([&](cv::Mat& l, cv::Mat& r, QString& c) {  // a source that has stopped
    l = left;
    r = right;
    c = caption;
    return true;
  });
  ASSERT_TRUE(step.startCapture(3));
  EXPECT_TRUE(step.captureFrame());
  EXPECT_FALSE(step.captureFrame());
  EXPECT_TRUE(step.capturing());
}

TEST(CalibrationFlow, TheEmptySceneStepSwitchesTheOutcomeToEmptySceneSegmentation) {
  Room room;
  CalibrationFlow flow;
  flow.setFrameGrabber([&](cv::Mat& l, cv::Mat& r, QString& c) { return room.grab(l, r, c); });
  flow.showStep(CalibrationStepId::Background);
  EXPECT_EQ(flow.currentStep(), CalibrationStepId::Background);
  EXPECT_TRUE(flow.summaryText().contains("Empty scene")) << flow.summaryText().toStdString();
  ASSERT_TRUE(flow.backgroundStep()->startCapture(5));
  for (int i = 0; i < 5; ++i) flow.backgroundStep()->captureFrame();
  ASSERT_TRUE(flow.background());
  EXPECT_EQ(flow.settings().segmentation.method, pipeline::SegmentationMethod::EmptyScene);
  EXPECT_TRUE(flow.summaryText().contains("learned from 5 pairs")) << flow.summaryText().toStdString();
  flow.backgroundStep()->clear();
  EXPECT_FALSE(flow.background());
  EXPECT_EQ(flow.settings().segmentation.method, pipeline::SegmentationMethod::ChromaKey);
}

TEST(SegmentationPanel, SaysClearlyWhenNoEmptySceneWasCapturedAndAsksForOne) {
  applyDarkTheme(*qApp);
  SegmentationPanel panel;
  panel.resize(320, 360);
  panel.show();
  ASSERT_TRUE(QTest::qWaitForWindowExposed(&panel));
  std::vector<pipeline::SegmentationMethod> method;  // a lambda: the enum is no Qt metatype
  QObject::connect(&panel, &SegmentationPanel::methodChanged,
                   [&](pipeline::SegmentationMethod m) { method.push_back(m); });
  QSignalSpy capture(&panel, &SegmentationPanel::captureRequested);
  panel.setMethod(pipeline::SegmentationMethod::EmptyScene);
  EXPECT_TRUE(method.empty());  // shown, not emitted
  EXPECT_TRUE(panel.stateText().contains("No empty scene captured")) << panel.stateText().toStdString();
  EXPECT_FALSE(panel.clearButton()->isEnabled());
  saveScreenshot(panel, "segmentation_panel_no_scene.png");
  panel.captureButton()->click();
  ASSERT_EQ(capture.count(), 1);
  EXPECT_EQ(capture.at(0).at(0).toInt(), SegmentationPanel::kCaptureFrames);
  EXPECT_TRUE(panel.stateText().contains("Capturing")) << panel.stateText().toStdString();
  EXPECT_FALSE(panel.captureButton()->isEnabled());

  // The worker learned it: the model and the light relative to it.
  Room room;
  cv::Mat left, right;
  QString caption;
  pipeline::BackgroundLearner learner;
  learner.start(room.source.rig().image_size);
  std::string error;
  for (int i = 0; i < 3; ++i) {
    room.grab(left, right, caption);
    ASSERT_TRUE(learner.add(left, right, error));
  }
  pipeline::StereoBackground background;
  ASSERT_TRUE(learner.finish(background).ok);
  panel.setBackground(background, "captured 10:00:00");
  pipeline::VisionResult vision;
  vision.segmentation = pipeline::SegmentationMethod::EmptyScene;
  vision.scene_ready = true;
  vision.views[0].scene_gain = 0.71;
  vision.views[1].scene_gain = 0.72;
  vision.views[0].silhouette = cv::Mat::zeros(left.size(), CV_8U);
  panel.showFrame(left, vision);
  EXPECT_TRUE(panel.stateText().contains("learned from 3 pairs")) << panel.stateText().toStdString();
  EXPECT_TRUE(panel.stateText().contains("0.71")) << panel.stateText().toStdString();
  EXPECT_TRUE(panel.clearButton()->isEnabled());
  saveScreenshot(panel, "segmentation_panel_learned.png");
  QSignalSpy cleared(&panel, &SegmentationPanel::clearRequested);
  panel.clearButton()->click();
  EXPECT_EQ(cleared.count(), 1);

  panel.methodBox()->setCurrentIndex(
      panel.methodBox()->findData(static_cast<int>(pipeline::SegmentationMethod::ChromaKey)));
  ASSERT_EQ(method.size(), 1u);
  EXPECT_EQ(method[0], pipeline::SegmentationMethod::ChromaKey);
}

}  // namespace
}  // namespace reachlab::widgets
