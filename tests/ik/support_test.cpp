// Where the body stands (support.h): the feet kept from the foot goals, the support polygon of
// the planted feet and the balance target inside it.
#include "reachlab/ik/support.h"

#include <gtest/gtest.h>

#include <cmath>

namespace reachlab::ik {
namespace {

TEST(Support, StandingFeetAreTheCalibrationAnklesAndFootGoalsMoveThem) {
  const Skeleton sk = defaultSkeleton(1.75);
  FeetState feet = FeetState::standing(sk);
  EXPECT_LT((feet.ankle_W[0] - sk.rest(Joint::AnkleLeft)).norm(), 1e-12);
  EXPECT_LT((feet.ankle_W[1] - sk.rest(Joint::AnkleRight)).norm(), 1e-12);
  EXPECT_TRUE(feet.planted[0] && feet.planted[1]);
  EXPECT_EQ(feet.pelvis_yaw, 0.0);
  EffectorGoals goals;
  goals.foot_left = FootGoal{sk.rest(Joint::AnkleLeft) + Eigen::Vector3d(0.2, 0.0, 0.0), false, std::nullopt};
  feet.update(sk, goals);
  EXPECT_LT((feet.ankle_W[0] - goals.foot_left->ankle_W).norm(), 1e-12);
  EXPECT_FALSE(feet.planted[0]);
  EXPECT_LT((feet.ankle_W[1] - sk.rest(Joint::AnkleRight)).norm(), 1e-12);  // absent: stays
  // The line between the ankles turned: the pelvis heading follows (left foot ahead = a turn right).
  EXPECT_LT(feet.pelvis_yaw, -0.1);
  // Both headings given: their mean, within ±60 degrees.
  goals.foot_left->yaw = 0.3;
  goals.foot_right = FootGoal{sk.rest(Joint::AnkleRight), true, 0.5};
  feet.update(sk, goals);
  EXPECT_NEAR(feet.pelvis_yaw, 0.4, 1e-12);
  goals.foot_left->yaw = 2.0;
  goals.foot_right->yaw = 2.0;
  feet.update(sk, goals);
  EXPECT_NEAR(feet.pelvis_yaw, kMaxPelvisYaw, 1e-12);
}

TEST(Support, PolygonCoversThePlantedFeetOnly) {
  const Skeleton sk = defaultSkeleton(1.75);
  FeetState feet = FeetState::standing(sk);
  const SupportPolygon both = supportPolygon(feet, sk.subject_height);
  ASSERT_GE(both.count, 4);
  const Eigen::Vector2d between = 0.5 * (feet.ankle_W[0] + feet.ankle_W[1]).head<2>();
  EXPECT_GT(both.depth(between), 0.0);
  // Counter-clockwise: every edge turns left.
  for (int i = 0; i < both.count; ++i) {
    const Eigen::Vector2d a = both.vertex[i], b = both.vertex[(i + 1) % both.count],
                          c = both.vertex[(i + 2) % both.count];
    EXPECT_GT((b - a).x() * (c - b).y() - (b - a).y() * (c - b).x(), 0.0);
  }
  const Eigen::Vector2d far = between + Eigen::Vector2d(0.5, 0.0);
  EXPECT_LT(both.depth(far), -0.25);  // 0.5 m ahead of the ankles, the toes 0.2 m ahead
  // The left foot lifted: the polygon is the right foot's print, and the mid-point is outside.
  feet.planted[0] = false;
  const SupportPolygon right = supportPolygon(feet, sk.subject_height);
  EXPECT_EQ(right.count, 4);
  EXPECT_LT(right.depth(between), 0.0);
  EXPECT_GT(right.depth(feet.ankle_W[1].head<2>() + Eigen::Vector2d(0.02, 0.0)), 0.0);
  // Clamping keeps a point `margin` inside, and leaves a deep point alone.
  const Eigen::Vector2d clamped = right.clamp(between, 0.01);
  EXPECT_NEAR(right.depth(clamped), 0.01, 1e-6);
  const Eigen::Vector2d deep = right.centroid();
  EXPECT_LT((right.clamp(deep, 0.005) - deep).norm(), 1e-12);
}

TEST(Support, BalanceTargetFollowsTheFeetAndMovesTowardTheMeasuredCogSideways) {
  const Skeleton sk = defaultSkeleton(1.75);
  FeetState feet = FeetState::standing(sk);
  const SupportPolygon support = supportPolygon(feet, sk.subject_height);
  const Eigen::Vector2d ankles = 0.5 * (feet.ankle_W[0] + feet.ankle_W[1]).head<2>();
  const Eigen::Vector2d offset(0.04, 0.0);  // the standing CoM a little ahead of the ankles
  BalanceTargetSettings settings;
  settings.cog_weight = Eigen::Vector2d(0.0, 0.5);
  EXPECT_LT(
      (balanceTarget(feet, support, offset, std::nullopt, settings, sk.subject_height) - (ankles + offset))
          .norm(),
      1e-12);
  // A CoG 6 cm to the left and 5 cm ahead: half the lateral shift, none of the depth.
  const Eigen::Vector3d cog(ankles.x() + offset.x() + 0.05, ankles.y() + 0.06, 1.0);
  const Eigen::Vector2d target = balanceTarget(feet, support, offset, cog, settings, sk.subject_height);
  EXPECT_NEAR(target.x(), ankles.x() + offset.x(), 1e-12);
  EXPECT_NEAR(target.y(), ankles.y() + 0.03, 1e-12);
  // Standing on the right foot only: the target is kept inside its print.
  feet.planted[0] = false;
  const SupportPolygon right = supportPolygon(feet, sk.subject_height);
  const Eigen::Vector2d on_right = balanceTarget(feet, right, offset, cog, settings, sk.subject_height);
  EXPECT_GE(right.depth(on_right), settings.margin - 1e-6);
}

// Up on the balls of the feet (tiptoe): the ankle turns up about the ball, and the support is
// the forefeet alone, so balance has to put the CoM over them.
TEST(Support, ARaisedHeelTurnsTheAnkleAboutTheBallAndLeavesTheForefootToStandOn) {
  const Skeleton sk = defaultSkeleton(1.75);
  const FootPrint print;
  const double h = sk.subject_height, ankle_height = print.ankle_height * h;
  // The ankle keeps its distance from the ball (a rigid foot), rises by the asked amount, and
  // moves toward the ball.
  const Eigen::Vector3d flat = sk.rest(Joint::AnkleLeft);
  const Eigen::Vector3d ball = flat + Eigen::Vector3d(print.ball * h, 0.0, -ankle_height);
  for (double rise : {0.01, 0.04, 0.07}) {
    const double lift = heelLiftForRise(rise, h, ankle_height);
    EXPECT_GT(lift, 0.0);
    const Eigen::Vector3d raised = raisedAnkle(flat, Eigen::Vector3d::UnitX(), lift, h, ankle_height);
    EXPECT_NEAR(raised.z() - flat.z(), rise, 1e-9) << rise;
    EXPECT_NEAR((raised - ball).norm(), (flat - ball).norm(), 1e-9) << rise;
    EXPECT_GT(raised.x(), flat.x()) << rise;
    EXPECT_NEAR(raised.y(), flat.y(), 1e-12);
  }
  EXPECT_EQ(heelLiftForRise(0.0, h, ankle_height), 0.0);
  EXPECT_EQ(heelLiftForRise(-0.02, h, ankle_height), 0.0);
  // No higher than the ankle straight above the ball.
  const double highest = heelLiftForRise(1.0, h, ankle_height);
  EXPECT_LE(highest, kMaxHeelLift);
  EXPECT_NEAR(raisedAnkle(flat, Eigen::Vector3d::UnitX(), highest, h, ankle_height).x(), ball.x(), 1e-9);
  // Flat: heel to toes; raised: the forefoot, from the ball to the toes (measured from the raised
  // ankle, which came toward the ball).
  const FootSupportSpan whole = footSupportSpan(0.0), fore = footSupportSpan(0.3);
  EXPECT_DOUBLE_EQ(whole.from, -print.heel);
  EXPECT_DOUBLE_EQ(whole.to, print.toe);
  EXPECT_GT(fore.from, 0.0);
  EXPECT_NEAR(fore.to - fore.from, print.toe - print.ball, 1e-12);
  const Eigen::Vector3d raised = raisedAnkle(flat, Eigen::Vector3d::UnitX(), 0.3, h, ankle_height);
  EXPECT_NEAR(raised.x() + fore.from * h, ball.x(), 1e-9);  // the forefoot starts at the ball
  // Both heels up: the support polygon lies ahead of the balls, and the balance target (a CoM
  // standing 4 cm in front of the ankles) goes to the forefeet's middle.
  FeetState feet = FeetState::standing(sk);
  const BalanceTargetSettings settings;
  const Eigen::Vector2d offset(0.04, 0.0);
  EXPECT_FALSE(onTheBalls(feet));
  const Eigen::Vector2d somewhere(0.03, 0.02);
  EXPECT_EQ(overTheBalls(feet, somewhere, h), somewhere);  // flat: unchanged
  EffectorGoals goals;
  for (int s = 0; s < 2; ++s) {
    const Eigen::Vector3d ankle =
        raisedAnkle(feet.ankle_W[s], Eigen::Vector3d::UnitX(), 0.3, h, ankle_height);
    (s == 0 ? goals.foot_left : goals.foot_right) = FootGoal{ankle, true, std::nullopt, 0.3};
  }
  feet.update(sk, goals);
  EXPECT_TRUE(onTheBalls(feet));
  EXPECT_DOUBLE_EQ(feet.heel_lift[0], 0.3);
  const SupportPolygon support = supportPolygon(feet, h);
  for (int i = 0; i < support.count; ++i) EXPECT_GT(support.vertex[i].x(), ball.x() - 1e-9);
  const Eigen::Vector2d target = balanceTarget(feet, support, offset, std::nullopt, settings, h);
  EXPECT_NEAR(target.x(), ball.x() + 0.5 * (print.toe - print.ball) * h, 1e-6);
  EXPECT_GT(support.depth(target), settings.margin);
  // A CoG measured 5 cm to the left goes along sideways (cog_weight.y = 1), not in depth.
  const Eigen::Vector3d cog(target.x() - 0.1, target.y() + 0.05, 1.0);
  const Eigen::Vector2d shifted = balanceTarget(feet, support, offset, cog, settings, h);
  EXPECT_NEAR(shifted.x(), target.x(), 1e-6);
  EXPECT_NEAR(shifted.y(), target.y() + 0.05, 1e-6);
  // One foot lifted off the floor (a step): only the planted one's heel decides.
  goals.foot_left->planted = false;
  goals.foot_right->heel_lift = 0.0;
  feet.update(sk, goals);
  EXPECT_FALSE(onTheBalls(feet));
}

}  // namespace
}  // namespace reachlab::ik
