// The silhouette centroid model: where the stereo silhouette's centroid lies against the mass
// centre, for the arms (the light limbs that are large in the image).
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>

#include "reachlab/ik/body_mass.h"
#include "reachlab/pipeline/performer/performer_model.h"
#include "reachlab/pipeline/performer/stereo_rig.h"
#include "reachlab/pipeline/vision/silhouette_centroid.h"
#include "support/allocation_counter.h"

namespace reachlab::pipeline {
namespace {

// The performer's skeleton standing, arms hanging, as a posture with its segment-model CoM.
ik::Posture standing(const ik::Skeleton& skeleton) {
  ik::Posture p;
  p.p_W = skeleton.rest_W;
  p.valid = true;
  return p;
}

void setCom(ik::Posture& p, double height) {
  p.com_W = ik::centreOfMass(p.p_W, ik::massPoints(ik::SegmentMasses{}), height * Eigen::Vector3d::UnitX());
}

// The arm of `side` straight out sideways at shoulder height.
void raiseSideways(ik::Posture& p, const ik::Skeleton& skeleton, ik::Side side) {
  const int s = static_cast<int>(side);
  const double out = side == ik::Side::Left ? 1.0 : -1.0;
  const Eigen::Vector3d& shoulder = p.p_W[ik::index(ik::shoulderOf(side))];
  p.p_W[ik::index(ik::elbowOf(side))] =
      shoulder + out * skeleton.upper_arm_length[s] * Eigen::Vector3d::UnitY();
  p.p_W[ik::index(ik::wristOf(side))] =
      shoulder + out * (skeleton.upper_arm_length[s] + skeleton.forearm_length[s]) * Eigen::Vector3d::UnitY();
}

constexpr CentroidBiasParts kArms = CentroidBiasParts::ArmsAcrossSight;
constexpr CentroidBiasParts kWhole = CentroidBiasParts::ArmsAcrossAndBodyDepth;

// Everything above the hips turned forward about the hips' axis by `angle`, toward the cameras
// (a bow from the hips); the arms go with the trunk.
void bow(ik::Posture& p, double angle) {
  const Eigen::Vector3d hips =
      0.5 * (p.p_W[ik::index(ik::Joint::HipLeft)] + p.p_W[ik::index(ik::Joint::HipRight)]);
  const Eigen::Matrix3d R = Eigen::AngleAxisd(angle, Eigen::Vector3d::UnitY()).toRotationMatrix();
  for (ik::Joint joint : {ik::Joint::Back, ik::Joint::Thorax, ik::Joint::Neck, ik::Joint::Head,
                          ik::Joint::ShoulderLeft, ik::Joint::ShoulderRight, ik::Joint::ElbowLeft,
                          ik::Joint::ElbowRight, ik::Joint::WristLeft, ik::Joint::WristRight})
    p.p_W[ik::index(joint)] = hips + R * (p.p_W[ik::index(joint)] - hips);
}

struct Fixture {
  PerformerModel performer = makePerformerModel(1.75);
  ik::Skeleton skeleton = trueSkeleton(performer);
  StereoCalibration rig = makeStereoRig();
  SilhouetteCentroidModel model{rig, ik::bodySizesFor(skeleton)};
};

TEST(SilhouetteCentroid, ARaisedArmPullsTheCentroidTowardItHangingArmsDoNot) {
  Fixture f;
  ik::Posture rest = standing(f.skeleton);
  setCom(rest, f.skeleton.subject_height);
  const std::optional<Eigen::Vector3d> hanging = f.model.centroidBias(rest, kArms);
  ASSERT_TRUE(hanging);
  EXPECT_LT(std::abs(hanging->y()), 0.003) << "symmetric arms, no sideways bias";

  ik::Posture left = rest, right = rest;
  raiseSideways(left, f.skeleton, ik::Side::Left);
  raiseSideways(right, f.skeleton, ik::Side::Right);
  setCom(left, f.skeleton.subject_height);
  setCom(right, f.skeleton.subject_height);
  const std::optional<Eigen::Vector3d> to_left = f.model.centroidBias(left, kArms);
  const std::optional<Eigen::Vector3d> to_right = f.model.centroidBias(right, kArms);
  ASSERT_TRUE(to_left && to_right);
  // An arm is 5 % of the mass but ~10 % of the frontal silhouette out there: 1-4 cm.
  EXPECT_GT(to_left->y(), 0.01);
  EXPECT_LT(to_left->y(), 0.05);
  EXPECT_LT(to_right->y(), -0.01);
  EXPECT_NEAR(to_left->y(), -to_right->y(), 0.005) << "mirror images";
  // Across the line of sight only: nothing along it.
  const Eigen::Vector3d eye = 0.5 * (f.rig.X_WCl.translation() + f.rig.X_WCr().translation());
  EXPECT_LT(std::abs(to_left->dot((left.com_W + *to_left - eye).normalized())), 0.002);
}

// A bow toward the cameras moves the triangulated centroid's depth far ahead of the mass (the
// trunk is large in both images and the disparity of the two centroids is not that of one
// point); ArmsAcrossAndBodyDepth draws that, ArmsAcrossSight leaves it out.
TEST(SilhouetteCentroid, ABowTowardTheCamerasPutsTheCentroidAheadOfTheMass) {
  Fixture f;
  const Eigen::Vector3d eye = 0.5 * (f.rig.X_WCl.translation() + f.rig.X_WCr().translation());
  const auto depth = [&](const ik::Posture& p, const Eigen::Vector3d& bias) {
    // Toward the cameras positive.
    return -bias.dot((p.com_W + bias - eye).normalized());
  };
  ik::Posture upright = standing(f.skeleton);
  setCom(upright, f.skeleton.subject_height);
  ik::Posture bowed = standing(f.skeleton);
  bow(bowed, 60.0 * 3.14159265358979 / 180.0);
  setCom(bowed, f.skeleton.subject_height);
  ASSERT_GT(bowed.com_W.x(), upright.com_W.x() + 0.05) << "the rig looks along -x at the body";
  const std::optional<Eigen::Vector3d> upright_bias = f.model.centroidBias(upright, kWhole);
  const std::optional<Eigen::Vector3d> bowed_bias = f.model.centroidBias(bowed, kWhole);
  const std::optional<Eigen::Vector3d> bowed_across = f.model.centroidBias(bowed, kArms);
  ASSERT_TRUE(upright_bias && bowed_bias && bowed_across);
  EXPECT_LT(std::abs(depth(upright, *upright_bias)), 0.03) << "upright: a few centimetres at most";
  EXPECT_GT(depth(bowed, *bowed_bias) - depth(upright, *upright_bias), 0.05) << "bowed: well ahead";
  EXPECT_LT(std::abs(depth(bowed, *bowed_across)), 0.002) << "across only: nothing along the sight";
  // The part across the line of sight is the same in both.
  const Eigen::Vector3d sight = (bowed.com_W + *bowed_bias - eye).normalized();
  const Eigen::Vector3d whole_across = *bowed_bias - bowed_bias->dot(sight) * sight;
  EXPECT_LT((whole_across - *bowed_across).norm(), 0.002);
}

TEST(SilhouetteCentroid, TheBodysPlaceHardlyFeedsBack) {
  // The bias is drawn from the last posture and changes the next CoG goal, which moves the
  // posture's hips: that loop must damp. The whole body 4 cm to the side leaves the bias as it
  // was (within perspective), and the body moving 4 cm under arms held in the world (the wrist
  // goals) changes it by far less than that (the armless body's own area-vs-mass mismatch, the
  // legs' above all, is not drawn).
  Fixture f;
  ik::Posture p = standing(f.skeleton);
  raiseSideways(p, f.skeleton, ik::Side::Left);
  setCom(p, f.skeleton.subject_height);
  const Eigen::Vector3d here = *f.model.centroidBias(p, kArms);
  ik::Posture moved = p;
  for (Eigen::Vector3d& joint : moved.p_W) joint.y() += 0.04;
  setCom(moved, f.skeleton.subject_height);
  EXPECT_LT((*f.model.centroidBias(moved, kArms) - here).norm(), 0.002);
  ik::Posture under = p;
  for (std::size_t j = 0; j < ik::kJointCount; ++j) {
    const auto joint = static_cast<ik::Joint>(j);
    if (joint != ik::Joint::ElbowLeft && joint != ik::Joint::WristLeft && joint != ik::Joint::ElbowRight &&
        joint != ik::Joint::WristRight)
      under.p_W[j].y() += 0.04;
  }
  setCom(under, f.skeleton.subject_height);
  EXPECT_LT((*f.model.centroidBias(under, kArms) - here).norm(), 0.3 * 0.04);  // loop gain below 0.3
}

TEST(SilhouetteCentroid, NoImageSizeOrNoPostureGivesNoBiasAndNothingAllocatesPerCall) {
  Fixture f;
  ik::Posture p = standing(f.skeleton);
  setCom(p, f.skeleton.subject_height);
  ik::Posture invalid = p;
  invalid.valid = false;
  EXPECT_FALSE(f.model.centroidBias(invalid, kWhole));
  StereoCalibration unsized = f.rig;
  unsized.image_size = cv::Size(0, 0);
  SilhouetteCentroidModel blind(unsized, ik::bodySizesFor(f.skeleton));
  EXPECT_FALSE(blind.centroidBias(p, kArms));
  EXPECT_THROW(SilhouetteCentroidModel(f.rig, ik::bodySizesFor(f.skeleton), 0), std::invalid_argument);
  // A body out of the cameras' view leaves no pixel.
  ik::Posture away = p;
  for (Eigen::Vector3d& joint : away.p_W) joint.z() += 50.0;
  away.com_W.z() += 50.0;
  EXPECT_FALSE(f.model.centroidBias(away, kWhole));
  f.model.centroidBias(p, kWhole);  // warm
  test::AllocationScope scope;
  for (int i = 0; i < 10; ++i) f.model.centroidBias(p, kWhole);
  EXPECT_EQ(scope.count(), 0u);
}

}  // namespace
}  // namespace reachlab::pipeline
