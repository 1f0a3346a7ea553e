// The views' structure after updates: geometry and actor counts, not pixels.
#include <gtest/gtest.h>

#include <QApplication>
#include <QSpinBox>
#include <QTest>

#include "reachlab/ik/skeleton.h"
#include "reachlab/widgets/control_panel.h"
#include "reachlab/widgets/overlay_builder.h"
#include "reachlab/widgets/scene_view.h"
#include "reachlab/widgets/skeleton_bones.h"
#include "reachlab/widgets/stereo_view.h"
#include "test_rig.h"

namespace reachlab::widgets {
namespace {

pipeline::FrameResult resultWithPostures() {
  pipeline::FrameResult r;
  const ik::Skeleton skeleton = ik::defaultSkeleton();
  r.left = cv::Mat(480, 640, CV_8UC3, cv::Scalar(0, 120, 0));
  r.right = r.left.clone();
  r.analytic.valid = true;
  r.analytic.p_W = skeleton.rest_W;
  r.numeric.valid = true;
  r.numeric.p_W = skeleton.rest_W;
  r.goals.head_W = skeleton.rest(ik::Joint::Head);
  r.goals.wrist_left_W = skeleton.rest(ik::Joint::WristLeft);
  return r;
}

TEST(OverlayBuilder, ProjectsEachSolversSkeletonAndTheGoals) {
  const auto calib = test::testRig();
  const auto r = resultWithPostures();
  ImageOverlay overlay;
  OverlayOptions options;
  buildOverlay(r, &calib, StereoSide::Left, options, overlay);
  EXPECT_EQ(overlay.polylines.size(), 2 * kBoneCount);
  // Joint squares of both skeletons plus two goal diamonds.
  EXPECT_EQ(overlay.markers.size(), 2 * ik::kJointCount + 2);
  // The head goal lands where the calibration projects it.
  const cv::Point2d head = pipeline::projectLeft(calib, *r.goals.head_W);
  bool found = false;
  for (const auto& m : overlay.markers)
    found = found || (m.shape == MarkerShape::Diamond && cv::norm(m.p_px - head) < 1e-9);
  EXPECT_TRUE(found);

  options.analytic_skeleton = false;
  options.goals = false;
  buildOverlay(r, &calib, StereoSide::Right, options, overlay);
  EXPECT_EQ(overlay.polylines.size(), kBoneCount);
  EXPECT_EQ(overlay.markers.size(), ik::kJointCount);
  buildOverlay(r, nullptr, StereoSide::Right, options, overlay);
  EXPECT_TRUE(overlay.empty());
}

TEST(StereoView, HoldsTheImageTheOverlayAndTheEpipolarCurve) {
  StereoView view("Left");
  view.resize(640, 480);
  view.show();
  ASSERT_TRUE(QTest::qWaitForWindowExposed(&view));
  const auto calib = test::testRig();
  const auto r = resultWithPostures();
  view.setImage(r.left);
  ImageOverlay overlay;
  buildOverlay(r, &calib, StereoSide::Left, OverlayOptions{}, overlay);
  overlay.labels.push_back({{100, 100}, "head", colours::kHead});
  view.setOverlay(overlay);
  view.setEpipolarCurve({{0, 10}, {100, 10}, {200, 11}});
  view.render();
  EXPECT_EQ(view.imageSize(), cv::Size(640, 480));
  // Bones are one segment each; squares four; diamonds four.
  EXPECT_EQ(view.overlayLineCount(), static_cast<int>(2 * kBoneCount + 4 * 2 * ik::kJointCount + 4 * 2));
  EXPECT_EQ(view.labelCount(), 1);
  EXPECT_EQ(view.epipolarPointCount(), 3);
  view.setOverlay(ImageOverlay{});
  EXPECT_EQ(view.overlayLineCount(), 0);
  EXPECT_EQ(view.labelCount(), 0);
}

TEST(StereoView, MapsTheWidgetCentreToTheImageCentre) {
  StereoView view("Left");
  view.resize(640, 480);
  view.show();
  ASSERT_TRUE(QTest::qWaitForWindowExposed(&view));
  view.setImage(cv::Mat(480, 640, CV_8UC3, cv::Scalar(50, 50, 50)));
  view.render();
  cv::Point2d px;
  ASSERT_TRUE(view.imagePixelAt(QPoint(view.width() / 2, view.height() / 2), px));
  EXPECT_NEAR(px.x, 319.5, 4.0);
  EXPECT_NEAR(px.y, 239.5, 4.0);
  EXPECT_FALSE(view.imagePixelAt(QPoint(-500, -500), px));
}

TEST(SceneView, ShowsCamerasSkeletonsGoalsAndCollisionHighlights) {
  SceneView view("3D");
  view.resize(640, 480);
  view.show();
  ASSERT_TRUE(QTest::qWaitForWindowExposed(&view));
  view.setCalibration(test::testRig());
  EXPECT_EQ(view.cameraFrustumCount(), 2);
  const int empty_actors = view.visibleActorCount();
  const ik::Skeleton skeleton = ik::defaultSkeleton();
  view.setSkeleton(SkeletonSlot::Analytic, skeleton.rest_W);
  EXPECT_TRUE(view.skeletonVisible(SkeletonSlot::Analytic));
  EXPECT_FALSE(view.skeletonVisible(SkeletonSlot::Numeric));
  view.setSkeletonVisible(SkeletonSlot::Truth, false);
  view.setSkeleton(SkeletonSlot::Truth, skeleton.rest_W);
  EXPECT_FALSE(view.skeletonVisible(SkeletonSlot::Truth));  // switched off in the view options
  ik::EffectorGoals goals;
  goals.head_W = skeleton.rest(ik::Joint::Head);
  view.setGoals(goals);
  EXPECT_EQ(view.visibleGoalCount(), 1);
  std::array<bool, kBoneCount> hit{};
  hit[6] = hit[8] = true;
  view.setSkeletonHighlight(SkeletonSlot::Analytic, hit);
  EXPECT_EQ(view.highlightedBoneCount(SkeletonSlot::Analytic), 2);
  view.render();
  // Bones + joints of one skeleton and one goal sphere became visible.
  EXPECT_EQ(view.visibleActorCount(), empty_actors + 3);
}

TEST(SceneView, SharedCameraViewsOutliveEachOther) {
  auto a = std::make_unique<SceneView>("a");
  auto b = std::make_unique<SceneView>("b");
  b->shareCameraWith(*a);
  a.reset();  // b must not call back into a
  b->resize(200, 200);
  b->show();
  ASSERT_TRUE(QTest::qWaitForWindowExposed(b.get()));
  b->render();
  SUCCEED();
}

TEST(ControlPanel, EmitsTheTuningOnceWhenAValueChanges) {
  ControlPanel panel;
  std::vector<SolverTuning> emitted;
  QObject::connect(&panel, &ControlPanel::tuningChanged,
                   [&](const SolverTuning& t) { emitted.push_back(t); });
  panel.setTuning({12, 0.2, 0.3});
  EXPECT_TRUE(emitted.empty());  // showing values does not emit
  panel.pikStepsBox()->setValue(40);
  ASSERT_EQ(emitted.size(), 1u);
  const SolverTuning t = emitted[0];
  EXPECT_EQ(t.pik_steps, 40);
  EXPECT_DOUBLE_EQ(t.pik_damping, 0.2);
  EXPECT_DOUBLE_EQ(t.trunk_weight, 0.3);
}

}  // namespace
}  // namespace reachlab::widgets
