#include "reachlab/ik/skeleton.h"

#include <gtest/gtest.h>

#include <limits>
#include <random>

namespace reachlab::ik {
namespace {

TEST(Skeleton, DefaultSkeletonRoundTripsThroughItsCalibrationJoints) {
  const Skeleton original = defaultSkeleton(1.80);
  const SkeletonResult rebuilt = buildSkeleton(calibrationJointsOf(original));
  ASSERT_TRUE(rebuilt.skeleton) << rebuilt.error;
  for (std::size_t j = 0; j < kJointCount; ++j)
    EXPECT_LT((rebuilt.skeleton->rest_W[j] - original.rest_W[j]).norm(), 1e-12) << jointName(Joint(j));
  EXPECT_DOUBLE_EQ(rebuilt.skeleton->subject_height, 1.80);
}

TEST(Skeleton, LengthsMatchClickedJointsOverRandomSubjects) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> height(1.5, 2.0), jitter(-0.01, 0.01);
  for (int trial = 0; trial < 200; ++trial) {
    CalibrationJoints joints = calibrationJointsOf(defaultSkeleton(height(rng)));
    joints.back_W.reset();
    joints.head_W.reset();
    joints.elbow_left_W += Eigen::Vector3d(jitter(rng), jitter(rng), jitter(rng));
    SkeletonOptions options;
    options.average_left_right = false;
    const SkeletonResult result = buildSkeleton(joints, options);
    ASSERT_TRUE(result.skeleton) << result.error;
    const Skeleton& s = *result.skeleton;
    EXPECT_NEAR(s.upper_arm_length[0], (joints.elbow_left_W - joints.shoulder_left_W).norm(), 1e-12);
    EXPECT_NEAR(s.forearm_length[0], (joints.wrist_left_W - joints.elbow_left_W).norm(), 1e-12);
    EXPECT_NEAR(s.rest(Joint::Foot).z(), 0.0, 1e-12);
    EXPECT_LT(s.rest(Joint::Back).z(), s.rest(Joint::Thorax).z());
    EXPECT_LT(s.rest(Joint::Thorax).z(), s.rest(Joint::Neck).z());
    EXPECT_LT(s.rest(Joint::Neck).z(), s.rest(Joint::Head).z());
  }
}

TEST(Skeleton, RejectsNonFiniteShortAndAsymmetricArmsWithAReason) {
  const CalibrationJoints good = calibrationJointsOf(defaultSkeleton());

  CalibrationJoints nan_wrist = good;
  nan_wrist.wrist_right_W.x() = std::numeric_limits<double>::quiet_NaN();
  SkeletonResult r = buildSkeleton(nan_wrist);
  EXPECT_FALSE(r.skeleton);
  EXPECT_NE(r.error.find("right wrist"), std::string::npos) << r.error;

  CalibrationJoints short_forearm = good;
  short_forearm.wrist_left_W = short_forearm.elbow_left_W + Eigen::Vector3d(0, 0, -0.02);
  r = buildSkeleton(short_forearm);
  EXPECT_FALSE(r.skeleton);
  EXPECT_NE(r.error.find("left forearm of 2 cm"), std::string::npos) << r.error;

  CalibrationJoints asymmetric = good;
  asymmetric.wrist_left_W = asymmetric.elbow_left_W + 1.4 * (good.wrist_left_W - good.elbow_left_W);
  r = buildSkeleton(asymmetric);
  EXPECT_FALSE(r.skeleton);
  EXPECT_NE(r.error.find("differ too much"), std::string::npos) << r.error;

  CalibrationJoints swapped = good;
  std::swap(swapped.shoulder_left_W, swapped.shoulder_right_W);
  r = buildSkeleton(swapped);
  EXPECT_FALSE(r.skeleton);
  EXPECT_NE(r.error.find("swapped"), std::string::npos) << r.error;
}

}  // namespace
}  // namespace reachlab::ik
