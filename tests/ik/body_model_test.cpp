// The body model: FK reproduces the calibration posture, keeps segment lengths, and
// the analytic Jacobians equal central finite differences over many random postures.
#include "reachlab/ik/body_model.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <string>

namespace reachlab::ik {
namespace {

BodyVector randomAngles(const BodyModel& model, std::mt19937& rng) {
  BodyVector q;
  for (int d = 0; d < kBodyDofs; ++d) {
    std::uniform_real_distribution<double> u(model.limits().lower[d], model.limits().upper[d]);
    q[d] = u(rng);
  }
  return q;
}

TEST(BodyModel, RestAnglesReproduceTheCalibrationJoints) {
  for (double height : {1.55, 1.75, 1.95}) {
    const Skeleton skeleton = defaultSkeleton(height);
    const BodyModel model(skeleton);
    BodyKinematics kin;
    forwardKinematics(model, model.restAngles(), kin);
    // Every joint at its calibration place; the frames of the joints above the legs are the
    // world axes (the legs' orientations are the posture's, set by fillPosture).
    for (std::size_t j = kUpperJointCount; j < kJointCount; ++j)
      EXPECT_LT((kin.p_W[j] - skeleton.rest_W[j]).norm(), 1e-12) << jointName(Joint(j));
    for (std::size_t j = 0; j < kUpperJointCount; ++j) {
      EXPECT_LT((kin.p_W[j] - skeleton.rest_W[j]).norm(), 1e-12) << jointName(Joint(j));
      EXPECT_LT((kin.R_W[j] - Eigen::Matrix3d::Identity()).norm(), 1e-12) << jointName(Joint(j));
    }
    // The CoM of the calibration posture is on the vertical through the foot for this
    // symmetric, upright skeleton with the paper's trunk masses; the full body's lies ahead by
    // the lower body's forward offset (feet ahead of the ankles): 0.464 × 0.0165 h.
    BodyModelOptions paper;
    paper.mass_model = BodyMassModel::Paper;
    EXPECT_LT((BodyModel(skeleton, paper).restComXY() - skeleton.rest(Joint::Foot).head<2>()).norm(), 1e-12);
    const BalanceMasses full;
    const Eigen::Vector2d ahead(full.lower_body * full.lower_body_forward * height, 0.0);
    EXPECT_LT((model.restComXY() - skeleton.rest(Joint::Foot).head<2>() - ahead).norm(), 1e-12);
    EXPECT_GT(kin.com_W.z(), 0.3 * height);
    EXPECT_LT(kin.com_W.z(), 0.6 * height);
  }
}

TEST(BodyModel, FlexedCalibrationElbowIsItsRestFlexion) {
  CalibrationJoints joints = calibrationJointsOf(defaultSkeleton());
  // Forearm bent 0.4 rad forward in the calibration clicks.
  const Eigen::Vector3d upper = joints.elbow_left_W - joints.shoulder_left_W;
  const double fore = (joints.wrist_left_W - joints.elbow_left_W).norm();
  joints.wrist_left_W = joints.elbow_left_W + fore * (std::cos(0.4) * upper.normalized() +
                                                      std::sin(0.4) * Eigen::Vector3d::UnitX());
  SkeletonOptions opts;
  opts.average_left_right = false;
  const SkeletonResult built = buildSkeleton(joints, opts);
  ASSERT_TRUE(built.skeleton) << built.error;
  const BodyModel model(*built.skeleton);
  EXPECT_NEAR(model.restAngles()[dofIndex(BodyDof::ElbowLeftFlexion)], 0.4, 1e-9);
  BodyVector q = model.restAngles();
  q[dofIndex(BodyDof::ElbowLeftFlexion)] = 0.0;  // fully extended: wrist on the upper-arm line
  BodyKinematics kin;
  forwardKinematics(model, q, kin);
  const Eigen::Vector3d sw = kin.position(Joint::WristLeft) - kin.position(Joint::ShoulderLeft);
  EXPECT_NEAR(sw.norm(), model.armLength(Side::Left), 1e-12);
}

TEST(BodyModel, SegmentLengthsAreKeptInRandomPostures) {
  const Skeleton skeleton = defaultSkeleton(1.8);
  const BodyModel model(skeleton);
  std::mt19937 rng(11);
  BodyKinematics kin;
  for (int trial = 0; trial < 500; ++trial) {
    forwardKinematics(model, randomAngles(model, rng), kin);
    for (int s = 0; s < 2; ++s) {
      const Side side = Side(s);
      EXPECT_NEAR((kin.position(elbowOf(side)) - kin.position(shoulderOf(side))).norm(),
                  skeleton.upper_arm_length[s], 1e-12);
      EXPECT_NEAR((kin.position(wristOf(side)) - kin.position(elbowOf(side))).norm(),
                  skeleton.forearm_length[s], 1e-12);
    }
    // Each shoulder turns about the neck on its clavicle: its distance to the neck is kept.
    for (int s = 0; s < 2; ++s)
      EXPECT_NEAR((kin.position(shoulderOf(Side(s))) - kin.position(Joint::Neck)).norm(),
                  0.5 * skeleton.shoulder_width, 1e-12);
    if (kin.clavicle_elevation[0] == 0.0 && kin.clavicle_elevation[1] == 0.0) {
      EXPECT_LT((kin.position(Joint::Neck) -
                 0.5 * (kin.position(Joint::ShoulderLeft) + kin.position(Joint::ShoulderRight)))
                    .norm(),
                1e-12);
    }
    EXPECT_NEAR((kin.position(Joint::Head) - kin.position(Joint::Neck)).norm(), skeleton.neck_to_head, 1e-12);
    EXPECT_NEAR(kin.position(Joint::Foot).z(), 0.0, 1e-15);
  }
}

// The shoulder girdle's rhythm: an arm raised past the 30° setting phase lifts its shoulder on
// the clavicle by 0.1 rad per radian beyond it; a hanging arm (or a ratio of 0) leaves it where
// the rigid thorax puts it. The arm is carried along (upper-arm length kept).
TEST(BodyModel, RaisingAnArmLiftsItsShoulderOnTheClavicle) {
  const Skeleton skeleton = defaultSkeleton(1.75);
  BodyModelOptions rigid_options;
  rigid_options.clavicle_elevation_ratio = 0.0;
  const BodyModel model(skeleton), rigid(skeleton, rigid_options);
  BodyKinematics kin, kin_rigid;
  forwardKinematics(model, model.restAngles(), kin);
  EXPECT_EQ(kin.clavicle_elevation[0], 0.0);
  EXPECT_LT((kin.position(Joint::ShoulderLeft) - skeleton.rest(Joint::ShoulderLeft)).norm(), 1e-15);

  BodyVector q = model.restAngles();
  q[dofIndex(BodyDof::ShoulderLeftAbduction)] = M_PI / 2;  // arm out sideways, horizontal
  forwardKinematics(model, q, kin);
  forwardKinematics(rigid, q, kin_rigid);
  const double expected = 0.1 * (M_PI / 2 - M_PI / 6);
  EXPECT_NEAR(kin.clavicle_elevation[0], expected, 1e-9);
  EXPECT_EQ(kin.clavicle_elevation[1], 0.0);  // the right arm still hangs
  const Eigen::Vector3d lift = kin.position(Joint::ShoulderLeft) - kin_rigid.position(Joint::ShoulderLeft);
  EXPECT_NEAR(lift.z(), 0.5 * skeleton.shoulder_width * std::sin(expected), 1e-3);  // ~1.1 cm up
  EXPECT_GT(lift.z(), 0.01);
  EXPECT_LT((lift - kin.clavicle_lift[0]).norm(), 1e-15);
  EXPECT_LT((kin.position(Joint::ElbowLeft) - kin_rigid.position(Joint::ElbowLeft) - lift).norm(), 1e-12);
  EXPECT_LT((kin.position(Joint::ShoulderRight) - kin_rigid.position(Joint::ShoulderRight)).norm(), 1e-15);
  BodyModelOptions bad;
  bad.clavicle_elevation_ratio = -0.1;
  EXPECT_THROW(BodyModel(skeleton, bad), std::invalid_argument);
}

// The head leans by neck_lean of the trunk's lean about the neck (eyes kept level); with 1 it is
// rigid on the thorax, as the paper's trunk.
TEST(BodyModel, HeadLeansByTheNeckFractionOfTheTrunkLean) {
  const Skeleton skeleton = defaultSkeleton(1.8);
  BodyModelOptions rigid_options;
  rigid_options.neck_lean = 1.0;
  const BodyModel leaning(skeleton), rigid(skeleton, rigid_options);
  BodyVector q = leaning.restAngles();
  q[dofIndex(BodyDof::BackFlexion)] = 0.3;
  q[dofIndex(BodyDof::ThoraxFlexion)] = 0.3;
  BodyKinematics kin, kin_rigid;
  forwardKinematics(leaning, q, kin);
  forwardKinematics(rigid, q, kin_rigid);
  const Eigen::Vector3d up = Eigen::Vector3d::UnitZ();
  auto leanOf = [&](const Eigen::Matrix3d& R) { return std::acos(std::clamp((R * up).dot(up), -1.0, 1.0)); };
  EXPECT_NEAR(leanOf(kin_rigid.R_W[index(Joint::Thorax)]), 0.6, 1e-12);
  EXPECT_LT((kin_rigid.R_W[index(Joint::Head)] - kin_rigid.R_W[index(Joint::Thorax)]).norm(), 1e-15);
  EXPECT_NEAR(leanOf(kin.R_W[index(Joint::Head)]), leaning.options().neck_lean * 0.6, 1e-12);
  // Neck and shoulders do not depend on the head's chain; the head stays neck_to_head away.
  EXPECT_LT((kin.position(Joint::Neck) - kin_rigid.position(Joint::Neck)).norm(), 1e-15);
  EXPECT_NEAR((kin.position(Joint::Head) - kin.position(Joint::Neck)).norm(), skeleton.neck_to_head, 1e-12);
  // The head's own lean is (1 - neck_lean) of the trunk's short of the rigid one's.
  EXPECT_GT((kin.position(Joint::Head) - kin_rigid.position(Joint::Head)).norm(),
            0.9 * skeleton.neck_to_head * (1.0 - leaning.options().neck_lean) * 0.6);
  // The twist is followed fully.
  BodyVector twisted = leaning.restAngles();
  twisted[dofIndex(BodyDof::ThoraxTwist)] = 0.5;
  forwardKinematics(leaning, twisted, kin);
  EXPECT_LT((kin.R_W[index(Joint::Head)] - kin.R_W[index(Joint::Thorax)]).norm(), 1e-15);
  BodyModelOptions bad;
  bad.neck_lean = 1.5;
  EXPECT_THROW(BodyModel(skeleton, bad), std::invalid_argument);
}

// Central differences with h = 1e-6 have truncation ~h² and rounding ~1e-16/h ≈ 1e-10 m:
// compare each column to 1e-6 relative to the Jacobian's scale (≈ 1 m/rad).
TEST(BodyModel, JacobiansOfWristsShouldersHeadAndComMatchCentralDifferences) {
  for (BodyMassModel masses : {BodyMassModel::FullBody, BodyMassModel::Paper}) {
    BodyModelOptions options;
    options.mass_model = masses;
    const BodyModel model(defaultSkeleton(1.75), options);
    std::mt19937 rng(2024);
    BodyKinematics kin, plus, minus;
    PointJacobian J;
    const double h = 1e-6;
    double worst = 0.0;
    for (int trial = 0; trial < 1000; ++trial) {
      const BodyVector q = randomAngles(model, rng);
      forwardKinematics(model, q, kin);
      for (int target = 0; target < 6; ++target) {
        const Joint joints[] = {Joint::WristLeft, Joint::WristRight, Joint::ShoulderLeft,
                                Joint::ShoulderRight, Joint::Head};
        if (target < 5)
          pointJacobian(model, kin, joints[target], J);
        else
          comJacobian(model, kin, J);
        const double scale = std::max(1.0, J.norm());
        for (int d = 0; d < kBodyDofs; ++d) {
          BodyVector qp = q, qm = q;
          qp[d] += h;
          qm[d] -= h;
          forwardKinematics(model, qp, plus);
          forwardKinematics(model, qm, minus);
          const Eigen::Vector3d numeric =
              target < 5 ? Eigen::Vector3d((plus.position(joints[target]) - minus.position(joints[target])) /
                                           (2 * h))
                         : Eigen::Vector3d((plus.com_W - minus.com_W) / (2 * h));
          const double err = (numeric - J.col(d)).norm() / scale;
          worst = std::max(worst, err);
          ASSERT_LT(err, 1e-6) << "trial " << trial << " target " << target << " dof " << dofName(BodyDof(d));
        }
      }
    }
    std::printf("[jacobians] %s masses: worst relative column error over 1000 postures x 6 targets: %.2e\n",
                std::string(massModelName(masses)).c_str(), worst);
  }
}

// The body's rigid mass points are the shared mass models of body_mass.h: the model's CoM is
// centreOfMass() of its joints, for both models, in any posture.
TEST(BodyModel, ComIsTheSharedMassModelOfItsJoints) {
  const Skeleton skeleton = defaultSkeleton(1.8);
  BodyModelOptions full, paper;
  full.mass_model = BodyMassModel::FullBody;
  paper.mass_model = BodyMassModel::Paper;
  const BodyModel full_model(skeleton, full), paper_model(skeleton, paper);
  EXPECT_EQ(BodyModel(skeleton).massModel(), BodyMassModel::FullBody);  // FollowHierarchy alone
  EXPECT_EQ(full_model.massPointCount(), 8);
  EXPECT_EQ(paper_model.massPointCount(), 3);
  EXPECT_NEAR(full_model.forwardScaled().x(), 1.8, 1e-12);  // defaultSkeleton faces +x
  std::mt19937 rng(5);
  BodyKinematics kin;
  for (int trial = 0; trial < 200; ++trial) {
    const BodyVector q = randomAngles(full_model, rng);
    forwardKinematics(full_model, q, kin);
    EXPECT_LT(
        (kin.com_W - centreOfMass(kin.p_W, massPoints(BalanceMasses{}), full_model.forwardScaled())).norm(),
        1e-12);
    forwardKinematics(paper_model, q, kin);
    EXPECT_LT((kin.com_W - centreOfMass(kin.p_W, MassDistribution{})).norm(), 1e-12);
  }
}

// Only the full body's CoM moves with the arms: the paper's arms are massless.
TEST(BodyModel, ArmsMoveTheComOnlyInTheFullBodyModel) {
  for (BodyMassModel masses : {BodyMassModel::FullBody, BodyMassModel::Paper}) {
    BodyModelOptions options;
    options.mass_model = masses;
    const BodyModel model(defaultSkeleton(), options);
    BodyKinematics kin;
    forwardKinematics(model, model.restAngles(), kin);
    PointJacobian J;
    comJacobian(model, kin, J);
    const double arm = J.middleCols(dofIndex(BodyDof::ShoulderLeftFlexion), 8).norm();
    if (masses == BodyMassModel::Paper)
      EXPECT_EQ(arm, 0.0);
    else
      EXPECT_GT(arm, 0.01);  // ≈ 5 % of the body on a 0.3 m lever
  }
}

TEST(BodyModel, OnlyAncestorDofsMoveAJoint) {
  const BodyModel model(defaultSkeleton());
  BodyKinematics kin;
  forwardKinematics(model, model.restAngles(), kin);
  PointJacobian J;
  pointJacobian(model, kin, Joint::ShoulderLeft, J);
  EXPECT_TRUE(J.rightCols(8).isZero(0.0));  // arm dofs do not move the shoulder centre
  pointJacobian(model, kin, Joint::WristLeft, J);
  EXPECT_TRUE(J.middleCols(dofIndex(BodyDof::ShoulderRightFlexion), 3).isZero(0.0));
  EXPECT_TRUE(J.col(dofIndex(BodyDof::ElbowRightFlexion)).isZero(0.0));
  EXPECT_FALSE(J.col(dofIndex(BodyDof::ElbowLeftFlexion)).isZero(0.0));
}

}  // namespace
}  // namespace reachlab::ik
