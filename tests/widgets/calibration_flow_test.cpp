// The whole calibration flow on the synthetic performer: the key colour learned from empty
// background frames, the skin model from a click on a rendered hand (mask previews checked),
// the skeleton clicked at the true joint projections, and the outcome handed on by Apply.
#include <gtest/gtest.h>

#include <QApplication>
#include <QDir>
#include <QTest>

#include "mask_preview.h"
#include "reachlab/pipeline/performer/performer_model.h"
#include "reachlab/pipeline/performer/performer_motion.h"
#include "reachlab/pipeline/performer/performer_renderer.h"
#include "reachlab/pipeline/performer/synthetic_source.h"
#include "reachlab/widgets/calibration_flow.h"
#include "reachlab/widgets/palette.h"
#include "reachlab/widgets/skeleton_calibration_step.h"
#include "stereo_calibration_step.h"
#include "vision_calibration_steps.h"

namespace reachlab::widgets {
namespace {

void saveScreenshot(QWidget& widget, const char* name) {
  const QByteArray dir = qgetenv("REACHLAB_SCREENSHOT_DIR");
  if (dir.isEmpty()) return;
  QDir().mkpath(QString::fromUtf8(dir));
  widget.grab().save(QDir(QString::fromUtf8(dir)).filePath(name));
}

// The performer's studio: the empty background (performer moved far out of view) or the
// performer in the calibration posture, as a frame grabber would deliver them.
struct Studio {
  pipeline::SyntheticSourceOptions options;
  pipeline::SyntheticSource source{options};
  pipeline::PerformerRenderer renderer{source.model(), source.rig(), options.appearance};
  pipeline::PerformerPose rest = pipeline::calibrationPose(source.model());
  bool empty = true;
  std::int64_t frame = 0;

  bool grab(cv::Mat& left, cv::Mat& right, QString& caption) {
    pipeline::PerformerPose pose = rest;
    if (empty)
      for (auto& X : pose.X_WB) X.translation() += Eigen::Vector3d(0, 0, -50.0);  // under the floor, unseen
    std::array<pipeline::ViewVisibility, 2> visibility{};
    cv::Mat l, r;  // fresh buffers: the steps keep what they are given
    renderer.render(pose, frame, l, r, visibility);
    left = l;
    right = r;
    caption = QString("%1 frame %2").arg(empty ? "empty studio," : "calibration posture,").arg(frame++);
    return true;
  }
  pipeline::GroundTruth truth() const { return pipeline::groundTruthOf(source.model(), rest, source.rig()); }
};

TEST(MaskPreview, DarkensOutsideTheMaskAndTintsInside) {
  cv::Mat image(4, 4, CV_8UC3, cv::Scalar(100, 100, 100)), mask = cv::Mat::zeros(4, 4, CV_8U), out;
  mask.at<unsigned char>(1, 2) = 255;
  maskPreview(image, mask, Rgb{255, 0, 0}, 0.5, out);
  EXPECT_EQ(out.at<cv::Vec3b>(0, 0), cv::Vec3b(25, 25, 25));
  EXPECT_EQ(out.at<cv::Vec3b>(1, 2), cv::Vec3b(50, 50, 178));  // BGR: red tint added to R
  EXPECT_DOUBLE_EQ(maskFraction(mask), 1.0 / 16.0);
  maskPreview(cv::Mat(2, 2, CV_32F), mask, Rgb{}, 0.5, out);
  EXPECT_TRUE(out.empty());
}

TEST(CalibrationFlow, OnTheSyntheticPerformerEveryStepWorksAndApplyHandsOnTheSkeleton) {
  Studio studio;
  applyDarkTheme(*qApp);
  CalibrationFlow flow;
  flow.resize(1600, 850);
  flow.show();
  ASSERT_TRUE(QTest::qWaitForWindowExposed(&flow));
  flow.stereoStep()->setLiveDetection(false);
  flow.setFrameGrabber([&](cv::Mat& l, cv::Mat& r, QString& c) { return studio.grab(l, r, c); });
  flow.setCalibration(studio.source.rig(), "synthetic performer's rig");
  ASSERT_TRUE(flow.calibration());
  EXPECT_FALSE(flow.apply());
  EXPECT_TRUE(flow.summaryText().contains("no accepted skeleton")) << flow.summaryText().toStdString();

  // 2. Chroma key: a deliberately wrong key first (nothing is background), then learned.
  pipeline::PipelineSettings wrong;
  wrong.segmentation.key_hue_deg = 300.0;
  wrong.segmentation.key_hue_tolerance_deg = 12.0;
  flow.setSettings(wrong);
  flow.showStep(CalibrationStepId::ChromaKey);
  ChromaKeyStep& chroma = *flow.chromaKeyStep();
  EXPECT_FALSE(chroma.learnKey());
  EXPECT_TRUE(chroma.statusText().contains("no background frame")) << chroma.statusText().toStdString();
  ASSERT_TRUE(chroma.captureBackground());
  ASSERT_TRUE(chroma.captureBackground());
  EXPECT_EQ(chroma.backgroundFrames(), 4);
  studio.empty = false;
  chroma.refreshPreview();
  EXPECT_GT(chroma.subjectFraction(StereoSide::Left), 0.6) << "wrong key: almost everything is 'subject'";
  ASSERT_TRUE(chroma.learnKey()) << chroma.statusText().toStdString();
  EXPECT_NEAR(flow.settings().segmentation.key_hue_deg, 120.0, 25.0) << "the studio is green";
  for (StereoSide side : {StereoSide::Left, StereoSide::Right}) {
    EXPECT_GT(chroma.subjectFraction(side), 0.02);
    EXPECT_LT(chroma.subjectFraction(side), 0.25);
  }
  saveScreenshot(flow, "calibration_chroma_key.png");

  // 3. Skin: a click on each rendered hand.
  flow.showStep(CalibrationStepId::Skin);
  SkinSamplingStep& skin = *flow.skinStep();
  EXPECT_FALSE(skin.sampleAt(StereoSide::Left, {100, 100}));
  EXPECT_TRUE(skin.statusText().contains("Freeze a frame first"));
  ASSERT_TRUE(skin.grabFrame());
  const auto& rig = studio.source.rig();
  for (ik::Side side : {ik::Side::Left, ik::Side::Right}) {
    const Eigen::Vector3d hand = pipeline::handCentre(studio.source.model(), studio.rest, side);
    ASSERT_TRUE(skin.sampleAt(StereoSide::Left, pipeline::projectLeft(rig, hand)))
        << skin.statusText().toStdString();
    ASSERT_TRUE(skin.sampleAt(StereoSide::Right, pipeline::projectRight(rig, hand)))
        << skin.statusText().toStdString();
  }
  EXPECT_GT(skin.sampleCount(), 40);
  EXPECT_GE(skin.blobCount(StereoSide::Left), 3) << "head and two hands";
  EXPECT_GE(skin.blobCount(StereoSide::Right), 3) << "head and two hands";
  saveScreenshot(flow, "calibration_skin.png");

  // 4. Skeleton on the frozen frame.
  flow.showStep(CalibrationStepId::Skeleton);
  ASSERT_TRUE(flow.grabSkeletonFrame());
  SkeletonCalibrationStep& skeleton = *flow.skeletonStep();
  const pipeline::GroundTruth truth = studio.truth();
  for (int i = 0; i < kRequiredClickJoints; ++i) {
    const std::size_t k = ik::index(toIkJoint(static_cast<ClickJoint>(i)));
    skeleton.clickImage(StereoSide::Left, truth.left_px[k]);
    ASSERT_EQ(skeleton.clickImage(StereoSide::Right, truth.right_px[k]).kind, ClickOutcome::Kind::Accepted);
  }
  std::optional<CalibrationOutcome> applied;
  QObject::connect(&flow, &CalibrationFlow::calibrationApplied,
                   [&](const CalibrationOutcome& outcome) { applied = outcome; });
  ASSERT_TRUE(skeleton.accept()) << skeleton.confirmationError().toStdString();
  EXPECT_EQ(flow.currentStep(), CalibrationStepId::Apply);
  ASSERT_TRUE(flow.apply());
  ASSERT_TRUE(applied);
  const ik::Skeleton true_skeleton = studio.source.trueSkeleton();
  for (int s = 0; s < 2; ++s) {
    EXPECT_NEAR(applied->skeleton.upper_arm_length[s], true_skeleton.upper_arm_length[s], 0.01);
    EXPECT_NEAR(applied->skeleton.forearm_length[s], true_skeleton.forearm_length[s], 0.01);
  }
  EXPECT_NEAR(applied->settings.segmentation.key_hue_deg, flow.settings().segmentation.key_hue_deg, 1e-12);
  EXPECT_NE(applied->settings.skin.mean_rg[0], pipeline::SkinSettings{}.mean_rg[0])
      << "the trained skin model";
  EXPECT_NEAR(applied->calibration.baseline(), rig.baseline(), 1e-12);
  EXPECT_TRUE(flow.summaryText().contains("Applied")) << flow.summaryText().toStdString();
  saveScreenshot(flow, "calibration_apply.png");

  // The vision settings round-trip through their JSON file.
  const QString path = QDir::temp().filePath("reachlab_flow_settings_test.json");
  ASSERT_TRUE(flow.saveSettings(path));
  CalibrationFlow other;
  ASSERT_TRUE(other.loadSettings(path)) << other.summaryText().toStdString();
  EXPECT_NEAR(other.settings().skin.mean_rg[1], flow.settings().skin.mean_rg[1], 1e-9);
  EXPECT_FALSE(other.loadSettings(path + ".missing"));
  EXPECT_TRUE(other.summaryText().contains("Cannot read")) << other.summaryText().toStdString();
}

}  // namespace
}  // namespace reachlab::widgets
