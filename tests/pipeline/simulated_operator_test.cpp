// The simulated operator calibrates through SkeletonClicks on a frame of the clip: exact clicks
// give the frame's joints and the performer's lengths, noisy clicks are reproducible for a seed
// and as far off as the noise says, refused clicks are clicked again, bad frames are named.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "reachlab/pipeline/calibration/segment_estimate.h"
#include "reachlab/pipeline/performer/simulated_operator.h"
#include "reachlab/pipeline/performer/synthetic_source.h"

namespace reachlab::pipeline {
namespace {

SyntheticSource sourceOf(const std::string& motion) {
  SyntheticSourceOptions o;
  o.motion = motion;
  return SyntheticSource(o);
}

// The calibration joint a click gave (the back and the head are optional, so are the legs).
std::optional<Eigen::Vector3d> clickedJoint(const ik::CalibrationJoints& j, ClickJoint c) {
  switch (c) {
    case ClickJoint::ShoulderLeft:
      return j.shoulder_left_W;
    case ClickJoint::ShoulderRight:
      return j.shoulder_right_W;
    case ClickJoint::ElbowLeft:
      return j.elbow_left_W;
    case ClickJoint::ElbowRight:
      return j.elbow_right_W;
    case ClickJoint::WristLeft:
      return j.wrist_left_W;
    case ClickJoint::WristRight:
      return j.wrist_right_W;
    case ClickJoint::Back:
      return j.back_W;
    case ClickJoint::Head:
      return j.head_W;
    case ClickJoint::KneeLeft:
      return j.knee_W[0];
    case ClickJoint::KneeRight:
      return j.knee_W[1];
    case ClickJoint::AnkleLeft:
      return j.ankle_W[0];
    case ClickJoint::AnkleRight:
      return j.ankle_W[1];
  }
  return std::nullopt;
}

TEST(SimulatedOperator, ExactClicksOnAFrameGiveThatFramesJointsAndThePerformersLengths) {
  const SyntheticSource source = sourceOf("bend-low-shelf");
  for (std::int64_t frame : {0, 60, 90}) {
    OperatorOptions o;
    o.frame = frame;
    o.click_noise_px = 0.0;
    const OperatorCalibration c = clickCalibration(source, o);
    const GroundTruth truth = source.truthAtFrame(frame);
    EXPECT_EQ(c.clicks_refused, 0);
    EXPECT_LT(c.click_error_rms_px, 1e-9);
    for (int i = 0; i < kClickJointCount; ++i) {
      const auto joint = static_cast<ClickJoint>(i);
      if (joint == ClickJoint::Back) {
        EXPECT_TRUE(c.clicks.skipped(joint)) << "the back is inside the body: not clicked";
        continue;
      }
      const std::size_t k = ik::index(toIkJoint(joint));
      EXPECT_LT((c.clicks.joint(joint).triangulation.p_W - truth.p_W[k]).norm(), 1e-6)
          << clickJointLabel(joint);
      const std::optional<Eigen::Vector3d> clicked = clickedJoint(c.joints, joint);
      ASSERT_TRUE(clicked) << clickJointLabel(joint);
      EXPECT_LT((*clicked - truth.p_W[k]).norm(), 1e-6)
          << "the clicked stance is kept: " << clickJointLabel(joint);
    }
    using J = ik::Joint;
    const auto at = [&](J j) { return truth.p_W[ik::index(j)]; };
    // The legs as clicked: the performer's shanks (the thighs hang from the back joint by the
    // proportions, so only roughly the performer's).
    for (ik::Side side : {ik::Side::Left, ik::Side::Right})
      EXPECT_NEAR(c.skeleton.shank_length[static_cast<int>(side)],
                  (at(ik::kneeOf(side)) - at(ik::ankleOf(side))).norm(), 1e-6);
    // The skeleton rests standing where the subject was clicked: the mid-shoulder point stays,
    // the arms hang below the shoulders whatever the stance of the frame.
    EXPECT_LT((c.skeleton.rest(J::Neck) - 0.5 * (at(J::ShoulderLeft) + at(J::ShoulderRight))).norm(), 1e-6);
    for (J wrist : {J::WristLeft, J::WristRight})
      EXPECT_LT(c.skeleton.rest(wrist).z(), c.skeleton.rest(J::Back).z()) << "frame " << frame;
    const PerformerModel& m = source.model();
    EXPECT_NEAR(c.skeleton.upper_arm_length[0], m.length(Bone::UpperArmLeft), 1e-6);
    EXPECT_NEAR(c.skeleton.forearm_length[1], m.length(Bone::ForearmRight), 1e-6);
    // No height typed in: from the head click, the head-centre proportion of a stance at ease.
    EXPECT_NEAR(
        c.skeleton.subject_height,
        truth.p_W[ik::index(ik::Joint::Head)].z() / (AnthropometricPriors{}.relaxed_stance_ratio * 0.936),
        1e-6);
    EXPECT_NE(describe(c).find("frame " + std::to_string(frame)), std::string::npos) << describe(c);
  }
}

TEST(SimulatedOperator, ThePapersProtocolClicksTheCalibrationPostureBeforeTheClip) {
  const SyntheticSource source = sourceOf("imaginary-box");
  OperatorOptions o;
  o.on_calibration_posture = true;
  o.click_noise_px = 0.0;
  const OperatorCalibration c = clickCalibration(source, o);
  const auto truth = jointCentres(source.model(), calibrationPose(source.model()));
  for (ik::Joint j : {ik::Joint::ShoulderLeft, ik::Joint::ElbowRight, ik::Joint::WristLeft, ik::Joint::Head})
    EXPECT_LT((c.skeleton.rest(j) - truth[ik::index(j)]).norm(), 1e-6) << ik::jointName(j);
  EXPECT_NE(describe(c).find("calibration posture"), std::string::npos) << describe(c);
}

TEST(SimulatedOperator, TheDefaultNoiseIsTheMeasuredClickScaledWithTheImageWidth) {
  SyntheticSourceOptions small;
  small.rig.image_size = {320, 240};
  const SyntheticSource at_320(small), at_640 = sourceOf("imaginary-box");
  const OperatorOptions defaults;
  EXPECT_DOUBLE_EQ(clickCalibration(at_640, defaults).click_noise_px, kDefaultClickNoisePx);
  EXPECT_DOUBLE_EQ(clickCalibration(at_320, defaults).click_noise_px, 0.5 * kDefaultClickNoisePx);
  OperatorOptions given;
  given.click_noise_px = 0.7;
  EXPECT_DOUBLE_EQ(clickCalibration(at_320, given).click_noise_px, 0.7);
}

TEST(SimulatedOperator, NoisyClicksAreReproducibleForASeedAndAsFarOffAsTheNoise) {
  const SyntheticSource source = sourceOf("imaginary-box");
  OperatorOptions o;
  o.click_noise_px = 1.0;
  o.seed = 7;
  const OperatorCalibration a = clickCalibration(source, o), b = clickCalibration(source, o);
  o.seed = 8;
  const OperatorCalibration other = clickCalibration(source, o);
  EXPECT_EQ(a.skeleton.upper_arm_length[0], b.skeleton.upper_arm_length[0]);
  EXPECT_EQ(a.skeleton.rest_W[ik::index(ik::Joint::WristLeft)],
            b.skeleton.rest_W[ik::index(ik::Joint::WristLeft)]);
  EXPECT_NE(a.skeleton.upper_arm_length[0], other.skeleton.upper_arm_length[0]);
  // The clicks' own error is the noise (14 clicks: a loose bound), the lengths a few mm off.
  EXPECT_GT(a.click_error_rms_px, 0.5 * std::sqrt(2.0));
  EXPECT_LT(a.click_error_rms_px, 2.0 * std::sqrt(2.0));
  const PerformerModel& m = source.model();
  EXPECT_LT(std::abs(a.skeleton.upper_arm_length[0] - m.length(Bone::UpperArmLeft)), 0.03);
  EXPECT_GT(std::abs(a.skeleton.upper_arm_length[0] - m.length(Bone::UpperArmLeft)), 1e-5);
}

TEST(SimulatedOperator, RefusedClicksAreClickedAgainAndBadFramesAreNamed) {
  const SyntheticSource source = sourceOf("arm-flex");
  OperatorOptions o;
  o.click_noise_px = 2.0;  // sloppy: some second clicks miss the first one's ray by > 2 cm
  const OperatorCalibration c = clickCalibration(source, o);
  EXPECT_GT(c.clicks_refused, 0);
  EXPECT_EQ(c.clicks_made, (c.sessions_redone + 1) * 2 * (kClickJointCount - 1) + c.clicks_refused);
  for (int i = 0; i < kRequiredClickJoints; ++i)
    EXPECT_TRUE(c.clicks.joint(static_cast<ClickJoint>(i)).accepted());
  o.frame = source.frameCount();
  try {
    clickCalibration(source, o);
    FAIL() << "a frame past the end was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("frame " + std::to_string(o.frame)), std::string::npos) << e.what();
  }
  o.frame = 0;
  o.click_noise_px = std::nan("");
  EXPECT_THROW(clickCalibration(source, o), std::invalid_argument);
}

TEST(SimulatedOperator, ATypedHeightIsTheSkeletonsStatureAndScalesItsPriors) {
  const SyntheticSource source = sourceOf("squat-pick");
  OperatorOptions o;  // default click noise: the lengths lean on the stature's priors
  const OperatorCalibration from_head = clickCalibration(source, o);
  EXPECT_FALSE(from_head.clicks.subject_height.has_value());
  // From the head click and the relaxed stance's proportion: near the stature, not exact (this
  // seed's stature came out 9 mm short).
  EXPECT_NEAR(from_head.skeleton.subject_height, source.model().height, 0.02);
  EXPECT_LT(from_head.skeleton.subject_height, source.model().height);

  o.typed_height_sd_m = 0.0;  // typed exactly
  const OperatorCalibration exact = clickCalibration(source, o);
  ASSERT_TRUE(exact.options.typed_height_m.has_value());
  EXPECT_DOUBLE_EQ(*exact.options.typed_height_m, source.model().height);
  EXPECT_DOUBLE_EQ(exact.skeleton.subject_height, source.model().height);
  EXPECT_NE(describe(exact).find("height typed in: 1.7500 m"), std::string::npos) << describe(exact);
  // The same clicks (the seed's), only the stature differs: the taller prior lengthens the arm
  // segments the clicks measure poorly (the legs' thigh also hangs its hip lower: not asserted).
  EXPECT_GT(exact.skeleton.upper_arm_length[0], from_head.skeleton.upper_arm_length[0]);
  EXPECT_GT(exact.skeleton.forearm_length[0], from_head.skeleton.forearm_length[0]);

  o.typed_height_sd_m = 0.005;  // a measurement's error, drawn from the seed
  const OperatorCalibration a = clickCalibration(source, o), b = clickCalibration(source, o);
  ASSERT_TRUE(a.options.typed_height_m && b.options.typed_height_m);
  EXPECT_DOUBLE_EQ(*a.options.typed_height_m, *b.options.typed_height_m);
  EXPECT_NE(*a.options.typed_height_m, source.model().height);
  EXPECT_LT(std::abs(*a.options.typed_height_m - source.model().height), 0.025);  // within 5 SD
  EXPECT_DOUBLE_EQ(a.skeleton.subject_height, *a.options.typed_height_m);
  EXPECT_EQ(a.click_error_rms_px, from_head.click_error_rms_px)
      << "typing a height leaves the clicks as they were";

  o.typed_height_sd_m = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(clickCalibration(source, o), std::invalid_argument);
}

}  // namespace
}  // namespace reachlab::pipeline
