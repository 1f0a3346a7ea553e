// The balanced analytic trunk (AnalyticTrunkModel::Balanced): legs tilting at the foot carrying
// the hips, the pelvis flexing at the hips, back and thorax above it, neck leaning less, placed so
// the head is on its goal and the whole-body CoM (segment by segment, legs to the feet) on the CoG.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "ik/analytic_test_support.h"
#include "ik/tiptoe_goals.h"
#include "reachlab/ik/analytic_solver.h"
#include "reachlab/ik/legs.h"

namespace reachlab::ik {
namespace {

using testing::angleBetween;

constexpr double kPi = 3.14159265358979323846;

Eigen::Matrix3d tiltOf(const Eigen::Vector2d& v) {
  const double angle = v.norm();
  if (angle < 1e-15) return Eigen::Matrix3d::Identity();
  return Eigen::AngleAxisd(angle, Eigen::Vector3d(v.x(), v.y(), 0.0) / angle).toRotationMatrix();
}

// An independent forward model of the balanced body, written from the documented model (not
// from the solver's code): the legs tilt by `lower` about the foot carrying the hips' mid-point,
// the pelvis turns about that point by pelvis_flexion_share of the thorax's forward flexion, the
// back bends half of the rest of the flexion (and half of a sideways bend) on top of it, the
// thorax tilts by `thorax`, the neck by neck_lean · thorax; arms hang as calibrated, carried by
// the thorax. The legs' mass lies on foot → hips at the height BalanceMasses gives on foot → back.
struct BalancedBody {
  std::array<Eigen::Vector3d, kJointCount> p;
  Eigen::Vector3d com;
};

BalancedBody balancedBody(const Skeleton& sk, const AnalyticSettings& s, const Eigen::Vector2d& lower,
                          const Eigen::Vector2d& thorax) {
  BalancedBody b;
  auto rest = [&](Joint j) { return sk.rest(j); };
  auto& p = b.p;
  const Eigen::Matrix3d R3 = tiltOf(thorax);
  Eigen::Vector2d left = (rest(Joint::ShoulderLeft) - rest(Joint::ShoulderRight)).head<2>().normalized();
  const Eigen::Vector2d flexion = thorax.dot(left) * left, sideways = thorax - flexion;
  const double share = s.pelvis_flexion_share;
  const Eigen::Matrix3d R_pelvis = tiltOf(share * flexion);
  const Eigen::Vector3d hip_rest = 0.5 * (rest(Joint::HipLeft) + rest(Joint::HipRight));
  const Eigen::Vector3d hip_mid = rest(Joint::Foot) + tiltOf(lower) * (hip_rest - rest(Joint::Foot));
  p[index(Joint::Foot)] = rest(Joint::Foot);
  p[index(Joint::Back)] = hip_mid + R_pelvis * (rest(Joint::Back) - hip_rest);
  p[index(Joint::Thorax)] = p[index(Joint::Back)] + tiltOf(0.5 * (1.0 + share) * flexion + 0.5 * sideways) *
                                                        (rest(Joint::Thorax) - rest(Joint::Back));
  for (Joint j : {Joint::Neck, Joint::ShoulderLeft, Joint::ShoulderRight, Joint::ElbowLeft, Joint::ElbowRight,
                  Joint::WristLeft, Joint::WristRight})
    p[index(j)] = p[index(Joint::Thorax)] + R3 * (rest(j) - rest(Joint::Thorax));
  p[index(Joint::Head)] =
      p[index(Joint::Neck)] + tiltOf(s.neck_lean * thorax) * (rest(Joint::Head) - rest(Joint::Neck));
  // The legs two-bone from the hips to the standing ankles, knees forward (solveLeg is tested
  // on its own), and Winter's segments: the pelvis as two halves 2/3 of the way from the back
  // joint to each hip, abdomen and thorax half-way along their segments, thigh and shank 0.433
  // down theirs, the foot 4 % of the height ahead of the ankle.
  const SegmentMasses& m = s.segment_masses;
  const auto along = [&](Joint a, Joint c, double f) -> Eigen::Vector3d {
    return p[index(a)] + f * (p[index(c)] - p[index(a)]);
  };
  Eigen::Vector3d com = m.abdomen * along(Joint::Back, Joint::Thorax, 0.5) +
                        m.thorax * along(Joint::Thorax, Joint::Neck, 0.5) + m.head * p[index(Joint::Head)];
  for (Side side : {Side::Left, Side::Right}) {
    const int k = static_cast<int>(side);
    p[index(hipOf(side))] = hip_mid + R_pelvis * (rest(hipOf(side)) - hip_rest);
    const LegChain leg = solveLeg(p[index(hipOf(side))], rest(ankleOf(side)), sk.thigh_length[k],
                                  sk.shank_length[k], Eigen::Vector3d::UnitX());
    p[index(kneeOf(side))] = leg.knee;
    p[index(ankleOf(side))] = leg.ankle;
    com += 0.5 * m.pelvis * along(Joint::Back, hipOf(side), m.pelvis_fraction) +
           m.thigh * along(hipOf(side), kneeOf(side), m.thigh_fraction) +
           m.shank * along(kneeOf(side), ankleOf(side), m.shank_fraction) +
           m.foot * (leg.ankle + m.foot_forward * sk.subject_height * Eigen::Vector3d::UnitX());
  }
  // Winter's arm: upper arm 2.8 % at 43.6 % from the shoulder, forearm 1.6 % at 43 % from the
  // elbow, hand 0.6 % at the wrist.
  for (Side side : {Side::Left, Side::Right}) {
    const Eigen::Vector3d &sh = p[index(shoulderOf(side))], &el = p[index(elbowOf(side))],
                          &wr = p[index(wristOf(side))];
    const Eigen::Vector3d arm =
        (0.028 * (sh + 0.436 * (el - sh)) + 0.016 * (el + 0.43 * (wr - el)) + 0.006 * wr) / 0.05;
    com += m.arm * arm;
  }
  b.com = com;  // the masses sum to 1
  return b;
}

// Head and CoG made by a known balanced posture: the solver recovers that posture (joints to a
// micrometre) with the foot on its calibration place, the CoM on the CoG.
TEST(AnalyticBalancedTrunk, RecoversTheBalancedPostureThatMadeHeadAndCog) {
  const Skeleton sk = defaultSkeleton(1.75);
  AnalyticSettings settings;  // the default is the balanced trunk
  ASSERT_EQ(settings.trunk_model, AnalyticTrunkModel::Balanced);
  settings.support_weight = 0.0;  // the CoG as measured
  settings.lateral_support_weight = 0.0;
  // The trunk model on its CoM goal alone: these bodies' tilted legs need not reach the standing
  // ankles, and the legs' lead would move the goal (TheLegsLeadTheComGoalForwardWithinTheSupport).
  settings.leg_lead_gain = 0.0;
  AnalyticSolver solver(sk, settings);
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> legs(-0.15, 0.15), bend(-0.2, 1.45), side(-0.4, 0.4);
  double worst = 0.0, worst_com = 0.0;
  for (int trial = 0; trial < 200; ++trial) {
    const Eigen::Vector2d lower(legs(rng), legs(rng));
    const Eigen::Vector2d thorax(side(rng), bend(rng));  // rotation vector: about x (lateral), y (flexion)
    const BalancedBody truth = balancedBody(sk, settings, lower, thorax);
    EffectorGoals goals;
    goals.head_W = truth.p[index(Joint::Head)];
    goals.cog_W = truth.com;
    solver.reset();
    // No wrist goals: the arms hang relative to the thorax. The fit holds the elbows where the
    // previous frame had them, so a few frames of the same goals settle the arms' share.
    for (int frame = 0; frame < 6; ++frame) solver.solve(goals);
    const Posture& p = solver.posture();
    EXPECT_EQ(p.stats.status, SolveStatus::Converged);
    for (Joint j : {Joint::Foot, Joint::Back, Joint::Thorax, Joint::Neck, Joint::Head, Joint::ShoulderLeft,
                    Joint::ShoulderRight, Joint::ElbowLeft, Joint::WristRight})
      worst = std::max(worst, (p.position(j) - truth.p[index(j)]).norm());
    worst_com = std::max(worst_com, (p.com_W - truth.com).norm());
    EXPECT_LT((p.position(Joint::Head) - *goals.head_W).norm(), 1e-12);
  }
  EXPECT_LT(worst, 1e-6);
  EXPECT_LT(worst_com, 1e-6);
}

// Whatever head and CoG (in a plausible range) and wrists: the head is on its goal, the
// reported whole-body CoM projects on the CoG and the foot stays on its calibration place.
TEST(AnalyticBalancedTrunk, CentreOfMassProjectsOnTheCogAndTheFootStays) {
  const Skeleton sk = defaultSkeleton(1.8);
  AnalyticSettings settings;
  settings.support_weight = 0.0;  // the CoG as measured
  settings.lateral_support_weight = 0.0;
  settings.leg_lead_gain = 0.0;  // the CoM goal alone, as above
  AnalyticSolver solver(sk, settings);
  const Eigen::Vector3d rest_com = solver.posture().com_W;
  std::mt19937 rng(17);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  double worst_com = 0.0, worst_foot = 0.0;
  int unreachable = 0;
  for (int trial = 0; trial < 300; ++trial) {
    EffectorGoals g;
    g.head_W = sk.rest(Joint::Head) + Eigen::Vector3d(0.25 * u(rng), 0.2 * u(rng), -0.1 + 0.05 * u(rng));
    g.cog_W = rest_com + Eigen::Vector3d(0.05 * u(rng), 0.05 * u(rng), 0.05 * u(rng));
    g.wrist_left_W =
        sk.rest(Joint::ShoulderLeft) + Eigen::Vector3d(0.3 + 0.2 * u(rng), 0.2 * u(rng), 0.3 * u(rng));
    g.wrist_right_W =
        sk.rest(Joint::ShoulderRight) + Eigen::Vector3d(0.3 + 0.2 * u(rng), 0.2 * u(rng), 0.3 * u(rng));
    // The elbows enter the fit from the previous frame: repeat the frame.
    for (int frame = 0; frame < 4; ++frame) solver.solve(g);
    const Posture& p = solver.posture();
    ASSERT_TRUE(p.stats.status == SolveStatus::Converged || p.stats.status == SolveStatus::Unreachable);
    EXPECT_LT((p.position(Joint::Head) - *g.head_W).norm(), 1e-12);
    // Unreachable: a wrist out of reach (the trunk met its goals) or the trunk at its tilt limit.
    if (p.stats.status != SolveStatus::Converged) {
      ++unreachable;
      continue;
    }
    worst_com = std::max(worst_com, (p.com_W - *g.cog_W).head<2>().norm());
    worst_foot = std::max(worst_foot, (p.position(Joint::Foot) - sk.rest(Joint::Foot)).head<2>().norm());
  }
  // The elbows' share lags a frame behind (their new place is known only after the arms), and
  // the girdle's shift of a shoulder toward an out-of-reach goal comes after the fit: up to 3 cm
  // of one arm (5 % of the mass), 1.5 mm of CoM at most.
  EXPECT_LT(worst_com, 1.5e-3);
  EXPECT_LT(worst_foot, 1e-6);
  EXPECT_LT(unreachable, 150);
}

// A raised arm moves the CoG forward: the balanced trunk credits it to the arm and stays
// upright, where the paper's rigid trunk (axis head − CoG) leans back.
TEST(AnalyticBalancedTrunk, ARaisedArmDoesNotTiltTheTrunk) {
  const Skeleton sk = defaultSkeleton(1.75);
  AnalyticSettings balanced;
  balanced.support_weight = 0.0;  // the CoG as measured
  balanced.lateral_support_weight = 0.0;
  // The trunk alone: the raised arm's clavicle would lift its shoulder (tested below).
  balanced.clavicle_elevation_ratio = 0.0;
  const BalancedBody upright = balancedBody(sk, balanced, Eigen::Vector2d::Zero(), Eigen::Vector2d::Zero());
  // Right arm straight forward at shoulder height: its CoM moves by ≈ 0.05 · 0.25 m.
  const Eigen::Vector3d shoulder = sk.rest(Joint::ShoulderRight);
  const double l1 = sk.upper_arm_length[1], l2 = sk.forearm_length[1];
  const Eigen::Vector3d elbow = shoulder + l1 * Eigen::Vector3d::UnitX(),
                        wrist = elbow + l2 * Eigen::Vector3d::UnitX();
  const Eigen::Vector3d hanging_arm =
      (0.028 * (upright.p[index(Joint::ShoulderRight)] +
                0.436 * (upright.p[index(Joint::ElbowRight)] - shoulder)) +
       0.016 * (upright.p[index(Joint::ElbowRight)] +
                0.43 * (upright.p[index(Joint::WristRight)] - upright.p[index(Joint::ElbowRight)])) +
       0.006 * upright.p[index(Joint::WristRight)]) /
      0.05;
  const Eigen::Vector3d raised_arm = (0.028 * (shoulder + 0.436 * (elbow - shoulder)) +
                                      0.016 * (elbow + 0.43 * (wrist - elbow)) + 0.006 * wrist) /
                                     0.05;
  EffectorGoals g;
  g.head_W = sk.rest(Joint::Head);
  g.cog_W = upright.com + balanced.segment_masses.arm * (raised_arm - hanging_arm);
  g.wrist_left_W = sk.rest(Joint::WristLeft);
  g.wrist_right_W = wrist;
  AnalyticSolver solver(sk, balanced);
  for (int frame = 0; frame < 5; ++frame) solver.solve(g);
  const Posture& p = solver.posture();
  const Eigen::Vector3d up = (p.position(Joint::Neck) - p.position(Joint::Back)).normalized();
  EXPECT_LT(angleBetween(up, Eigen::Vector3d::UnitZ()), 0.2 * kPi / 180.0);
  EXPECT_LT((p.position(Joint::ShoulderRight) - shoulder).norm(), 2e-3);

  AnalyticSettings paper;
  paper.trunk_model = AnalyticTrunkModel::Paper;
  AnalyticSolver rigid(sk, paper);
  // The paper's CoG is the trunk model's: the same forward shift of the measured CoG.
  EffectorGoals h = g;
  h.cog_W = rigid.posture().com_W + (*g.cog_W - upright.com);
  const Posture& q = rigid.solve(h);
  const Eigen::Vector3d rigid_up = (q.position(Joint::Neck) - q.position(Joint::Back)).normalized();
  EXPECT_GT(angleBetween(rigid_up, Eigen::Vector3d::UnitZ()), 0.8 * kPi / 180.0);
}

// The clavicle elevates with the upper arm past the setting phase and lifts that shoulder about
// the neck joint; a hanging arm's shoulder and the paper's trunk stay as the rigid thorax has them.
TEST(AnalyticBalancedTrunk, ARaisedArmsClavicleLiftsItsShoulderAboutTheNeck) {
  const Skeleton sk = defaultSkeleton(1.75);
  AnalyticSettings settings;
  settings.use_cog = false;  // the trunk upright under the head, whatever the arms do
  ASSERT_GT(settings.clavicle_elevation_ratio, 0.0);
  const Eigen::Vector3d rest_shoulder = sk.rest(Joint::ShoulderRight);
  const double reach = 0.97 * (sk.upper_arm_length[1] + sk.forearm_length[1]);
  EffectorGoals g;
  g.head_W = sk.rest(Joint::Head);
  g.wrist_left_W = sk.rest(Joint::WristLeft);
  g.wrist_right_W = rest_shoulder + reach * Eigen::Vector3d(0.0, -1.0, 0.15).normalized();  // sideways
  AnalyticSolver solver(sk, settings);
  const Posture& first = solver.solve(g);
  // The first frame still has the hanging arm's clavicle: the rigid thorax's shoulder.
  EXPECT_LT((first.position(Joint::ShoulderRight) - rest_shoulder).norm(), 1e-9);
  const Eigen::Vector3d a0 = (sk.rest(Joint::ElbowRight) - rest_shoulder).normalized();
  const Eigen::Vector3d upper =
      (first.position(Joint::ElbowRight) - first.position(Joint::ShoulderRight)).normalized();
  const double humeral = angleBetween(a0, upper);
  ASSERT_GT(humeral, 80.0 * kPi / 180.0);
  const double elevation = settings.clavicle_elevation_ratio * (humeral - settings.clavicle_onset);

  const Posture& second = solver.solve(g);
  const Eigen::Vector3d neck = sk.rest(Joint::Neck);
  const Eigen::Vector3d expected =
      neck + Eigen::AngleAxisd(-elevation, Eigen::Vector3d::UnitX()) * (rest_shoulder - neck);
  EXPECT_LT((second.position(Joint::ShoulderRight) - expected).norm(), 1e-9);
  EXPECT_GT(second.position(Joint::ShoulderRight).z() - rest_shoulder.z(), 0.015);  // 2–3 cm up
  EXPECT_LT((second.position(Joint::ShoulderLeft) - sk.rest(Joint::ShoulderLeft)).norm(), 1e-9);
  EXPECT_LT((second.position(Joint::WristRight) - *g.wrist_right_W).norm(), 1e-6);
  EXPECT_LT((second.position(Joint::Neck) - neck).norm(), 1e-9);

  AnalyticSettings paper = settings;
  paper.trunk_model = AnalyticTrunkModel::Paper;
  AnalyticSolver rigid(sk, paper);
  for (int frame = 0; frame < 3; ++frame) rigid.solve(g);
  EXPECT_LT((rigid.posture().position(Joint::ShoulderRight) - rest_shoulder).norm(), 1e-9);
}

// A wrist goal just beyond the straight arm is met by the girdle carrying the shoulder toward
// it (up to 3 cm); farther, the arm points at it from 3 cm closer and reports Unreachable. The
// paper's rigid trunk keeps the shoulder.
TEST(AnalyticBalancedTrunk, TheGirdleCarriesTheShoulderUpToThreeCentimetresTowardAFarGoal) {
  const Skeleton sk = defaultSkeleton(1.75);
  AnalyticSettings settings;
  settings.use_cog = false;
  const Eigen::Vector3d shoulder = sk.rest(Joint::ShoulderRight);
  const double reach = sk.upper_arm_length[1] + sk.forearm_length[1];
  const Eigen::Vector3d forward = Eigen::Vector3d::UnitX();
  for (const auto& [beyond, moved] : {std::pair{0.02, 0.02}, std::pair{0.06, 0.03}}) {
    AnalyticSolver solver(sk, settings);
    EffectorGoals g;
    g.head_W = sk.rest(Joint::Head);
    g.wrist_right_W = shoulder + (reach + beyond) * forward;
    const Posture& p = solver.solve(g);  // the first frame: no clavicle elevation yet
    EXPECT_LT((p.position(Joint::ShoulderRight) - (shoulder + moved * forward)).norm(), 1e-9) << beyond;
    EXPECT_NEAR((p.position(Joint::WristRight) - *g.wrist_right_W).norm(), beyond - moved, 1e-9);
    EXPECT_EQ(p.stats.status, beyond > 0.03 ? SolveStatus::Unreachable : SolveStatus::Converged);
    AnalyticSettings paper = settings;
    paper.trunk_model = AnalyticTrunkModel::Paper;
    AnalyticSolver rigid(sk, paper);
    EXPECT_LT((rigid.solve(g).position(Joint::ShoulderRight) - shoulder).norm(), 1e-9);
  }
}

// With the support weights the CoM target moves from the CoG toward the support point: where
// the CoM stands in the calibration posture (in front of the foot point), forward and sideways
// each by its own weight.
TEST(AnalyticBalancedTrunk, SupportWeightPullsTheCentreOfMassTowardItsStandingPlace) {
  const Skeleton sk = defaultSkeleton(1.75);
  for (double support : {0.0, 0.5, 1.0}) {
    AnalyticSettings settings;
    settings.support_weight = support;
    settings.lateral_support_weight = 0.3;
    AnalyticSolver solver(sk, settings);
    const Eigen::Vector2d standing = solver.posture().com_W.head<2>();
    EXPECT_GT(standing.x() - sk.rest(Joint::Foot).x(), 0.0);  // the feet reach forward of the ankles
    EffectorGoals g;
    g.head_W = sk.rest(Joint::Head) + Eigen::Vector3d(0.1, 0.0, -0.02);
    g.cog_W = solver.posture().com_W + Eigen::Vector3d(0.04, -0.02, 0.0);
    for (int frame = 0; frame < 8; ++frame) solver.solve(g);
    // Forward by the support weight, sideways (this skeleton's lateral axis is y) by its own.
    const Eigen::Vector2d expected((1.0 - support) * g.cog_W->x() + support * standing.x(),
                                   0.7 * g.cog_W->y() + 0.3 * standing.y());
    EXPECT_LT((solver.posture().com_W.head<2>() - expected).norm(), 1e-4) << support;
  }
}

// A head 12 cm forward is met by a lean over the feet or by a bow: the head alone cannot tell
// them apart, and the CoG's depth is held at the standing place (support_weight), so the model
// bows. A measured pelvis (vision's hip band) decides: the hips go where it says, the head stays
// met, and the trunk flexes more for hips held back than for hips carried forward.
TEST(AnalyticBalancedTrunk, AMeasuredPelvisDecidesBetweenALeanAndABow) {
  const Skeleton sk = defaultSkeleton(1.75);
  const Eigen::Vector3d rest_pelvis = 0.5 * (sk.rest(Joint::HipLeft) + sk.rest(Joint::HipRight));
  const auto solveWith = [&](const std::optional<Eigen::Vector3d>& pelvis, double weight) {
    AnalyticSettings settings;
    settings.pelvis_weight = weight;
    AnalyticSolver solver(sk, settings);
    EffectorGoals g;
    g.head_W = sk.rest(Joint::Head) + Eigen::Vector3d(0.12, 0.0, -0.02);
    g.cog_W = solver.posture().com_W;
    g.pelvis_W = pelvis;
    for (int frame = 0; frame < 8; ++frame) solver.solve(g);
    return solver.posture();
  };
  const auto pelvisOf = [](const Posture& p) {
    return Eigen::Vector3d(0.5 * (p.position(Joint::HipLeft) + p.position(Joint::HipRight)));
  };
  const auto flexion = [](const Posture& p) {  // the thorax's forward tilt from upright, radians
    const Eigen::Vector3d up = p.position(Joint::Neck) - p.position(Joint::Thorax);
    return std::atan2(up.x(), up.z());
  };
  const Posture unmeasured = solveWith(std::nullopt, 1.0);
  const Posture lean = solveWith(rest_pelvis + Eigen::Vector3d(0.08, 0.0, 0.0), 1.0);
  const Posture bow = solveWith(rest_pelvis + Eigen::Vector3d(-0.05, 0.0, 0.0), 1.0);
  const Eigen::Vector3d head = sk.rest(Joint::Head) + Eigen::Vector3d(0.12, 0.0, -0.02);
  for (const Posture* p : {&unmeasured, &lean, &bow})
    EXPECT_LT((p->position(Joint::Head) - head).head<2>().norm(), 1e-4);
  EXPECT_NEAR(pelvisOf(lean).x(), rest_pelvis.x() + 0.08, 2e-3);
  EXPECT_NEAR(pelvisOf(bow).x(), rest_pelvis.x() - 0.05, 2e-3);
  EXPECT_GT(flexion(bow), flexion(lean) + 0.2) << flexion(bow) << " " << flexion(lean);
  EXPECT_LT(flexion(lean), flexion(unmeasured) - 0.2) << "the unmeasured model bows";
  EXPECT_LT(pelvisOf(unmeasured).x(), pelvisOf(lean).x() - 0.05);
  // Weight 0: the measured pelvis is ignored, bit for bit.
  const Posture ignored = solveWith(rest_pelvis + Eigen::Vector3d(0.08, 0.0, 0.0), 0.0);
  for (std::size_t j = 0; j < kJointCount; ++j) EXPECT_EQ(ignored.p_W[j], unmeasured.p_W[j]) << j;
}

TEST(AnalyticBalancedTrunk, WithoutCogTheLowerBodyStaysUprightAndTheThoraxLeansToTheHead) {
  const Skeleton sk = defaultSkeleton();
  AnalyticSettings settings;
  settings.use_cog = false;
  AnalyticSolver solver(sk, settings);
  EffectorGoals g;
  g.head_W = sk.rest(Joint::Head) + Eigen::Vector3d(0.15, -0.05, -0.03);
  g.cog_W = Eigen::Vector3d(0.5, 0.3, 0.4);  // ignored in this variant
  const Posture& p = solver.solve(g);
  EXPECT_EQ(p.stats.status, SolveStatus::Converged);
  EXPECT_LT((p.position(Joint::Head) - *g.head_W).norm(), 1e-12);
  // Upright legs: the hips' mid-point where it stands over the foot at calibration (the whole
  // body may only move vertically); the pelvis above it turns with the lean.
  const auto hipMid = [](const auto& position) {
    return Eigen::Vector3d(0.5 * (position(Joint::HipLeft) + position(Joint::HipRight)));
  };
  const Eigen::Vector3d legs = hipMid([&](Joint j) { return p.position(j); }) - p.position(Joint::Foot);
  const Eigen::Vector3d rest_legs = hipMid([&](Joint j) { return sk.rest(j); }) - sk.rest(Joint::Foot);
  EXPECT_LT((legs - rest_legs).head<2>().norm(), 1e-8);
  EXPECT_LT((p.position(Joint::Foot) - sk.rest(Joint::Foot)).head<2>().norm(), 1e-9);
  const Eigen::Vector3d chest = p.position(Joint::Neck) - p.position(Joint::Thorax);
  EXPECT_GT(chest.x(), 0.02);  // leaning forward, toward the head
  EXPECT_LT(chest.y(), -0.005);
}

// The hands turn the thorax while they mirror each other (holding a box) and stop doing so
// when one hand reaches alone.
TEST(AnalyticBalancedTrunk, SymmetricHandsTwistTheThoraxOneHandAloneDoesNot) {
  const Skeleton sk = defaultSkeleton();
  AnalyticSolver solver(sk);
  const Eigen::Vector3d rest_com = solver.posture().com_W;
  const double yaw = 0.5;
  const Eigen::Matrix3d R(Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()));
  const Eigen::Vector3d neck = sk.rest(Joint::Neck);
  EffectorGoals box;
  box.head_W = sk.rest(Joint::Head);
  box.cog_W = rest_com;
  box.wrist_left_W = neck + R * Eigen::Vector3d(0.40, 0.18, -0.25);
  box.wrist_right_W = neck + R * Eigen::Vector3d(0.40, -0.18, -0.25);
  for (int frame = 0; frame < 40; ++frame) solver.solve(box);
  const Eigen::Vector3d right =
      solver.posture().position(Joint::ShoulderRight) - solver.posture().position(Joint::ShoulderLeft);
  EXPECT_NEAR(std::atan2(right.x(), -right.y()), yaw, 0.02);

  solver.reset();
  EffectorGoals reach;
  reach.head_W = sk.rest(Joint::Head);
  reach.cog_W = rest_com;
  reach.wrist_left_W = sk.rest(Joint::WristLeft);
  reach.wrist_right_W = sk.rest(Joint::ShoulderRight) + Eigen::Vector3d(0.45, -0.1, 0.1);
  for (int frame = 0; frame < 40; ++frame) solver.solve(reach);
  const Eigen::Vector3d r2 =
      solver.posture().position(Joint::ShoulderRight) - solver.posture().position(Joint::ShoulderLeft);
  EXPECT_LT(std::fabs(std::atan2(r2.x(), -r2.y())), 2.0 * kPi / 180.0);
}

// The balanced trunk's legs stand on the feet: a head (and CoG) lowered by a knee bend lowers
// the pelvis by as much, the knees bend forward and the ankles stay on the calibration feet; a
// foot goal (a step) moves that ankle, and the Foot joint follows the feet's mid-point.
TEST(AnalyticBalancedTrunk, ALowerHeadBendsTheKneesOverTheFeetAndAStepMovesTheAnkle) {
  const Skeleton sk = defaultSkeleton(1.75);
  AnalyticSolver solver(sk);
  const Eigen::Vector3d rest_pelvis = 0.5 * (sk.rest(Joint::HipLeft) + sk.rest(Joint::HipRight));
  const Eigen::Vector3d drop(0.0, 0.0, -0.15);
  EffectorGoals g;
  g.head_W = sk.rest(Joint::Head) + drop;
  g.cog_W = solver.posture().com_W + drop;
  for (int frame = 0; frame < 3; ++frame) solver.solve(g);
  const Posture& p = solver.posture();
  const Eigen::Vector3d pelvis = 0.5 * (p.position(Joint::HipLeft) + p.position(Joint::HipRight));
  EXPECT_NEAR(pelvis.z() - rest_pelvis.z(), drop.z(), 0.01);
  for (int s = 0; s < 2; ++s) {
    const Side side = static_cast<Side>(s);
    EXPECT_LT((p.position(ankleOf(side)) - sk.rest(ankleOf(side))).norm(), 1e-9);
    EXPECT_NEAR((p.position(kneeOf(side)) - p.position(hipOf(side))).norm(), sk.thigh_length[s], 1e-9);
    EXPECT_NEAR((p.position(ankleOf(side)) - p.position(kneeOf(side))).norm(), sk.shank_length[s], 1e-9);
    const Eigen::Vector3d mid = 0.5 * (p.position(hipOf(side)) + p.position(ankleOf(side)));
    EXPECT_GT(p.position(kneeOf(side)).x() - mid.x(), 0.1);  // forward: defaultSkeleton faces +x
  }
  // A step forward with the left foot: that ankle goes to its goal, the Foot between the feet.
  g.foot_left = FootGoal{sk.rest(Joint::AnkleLeft) + Eigen::Vector3d(0.2, 0.0, 0.0), true, std::nullopt};
  solver.solve(g);
  EXPECT_LT((p.position(Joint::AnkleLeft) - g.foot_left->ankle_W).norm(), 1e-9);
  EXPECT_LT((p.position(Joint::AnkleRight) - sk.rest(Joint::AnkleRight)).norm(), 1e-9);
  EXPECT_NEAR(p.position(Joint::Foot).x(), sk.rest(Joint::Foot).x() + 0.1, 1e-6);
  // The paper's rigid trunk keeps its legs under it (no floor).
  AnalyticSettings paper;
  paper.trunk_model = AnalyticTrunkModel::Paper;
  AnalyticSolver rigid(sk, paper);
  g.foot_left.reset();
  rigid.solve(g);
  const Eigen::Vector3d lowered = rigid.posture().position(Joint::AnkleLeft) - sk.rest(Joint::AnkleLeft);
  EXPECT_LT(lowered.z(), -0.1);
}

// A step forward with both feet, the person over them again: the standing support point goes
// with the feet, so the CoM is where the CoG says. Held at the calibration feet, the support
// weight (0.9 of the measured forward offset discounted) kept it 0.18 m behind the CoG.
TEST(AnalyticBalancedTrunk, TheStandingSupportPointGoesWithTheFeet) {
  const Skeleton sk = defaultSkeleton(1.75);
  AnalyticSolver solver(sk);
  const Eigen::Vector3d step(0.2, 0.0, 0.0);
  EffectorGoals g;
  g.head_W = sk.rest(Joint::Head) + step;
  g.cog_W = solver.posture().com_W + step;
  g.foot_left = FootGoal{sk.rest(Joint::AnkleLeft) + step, true, std::nullopt};
  g.foot_right = FootGoal{sk.rest(Joint::AnkleRight) + step, true, std::nullopt};
  for (int frame = 0; frame < 3; ++frame) solver.solve(g);
  const Posture& p = solver.posture();
  EXPECT_NEAR(p.com_W.x(), g.cog_W->x(), 0.01);
  EXPECT_NEAR(p.com_W.y(), g.cog_W->y(), 0.01);
  const Eigen::Vector3d pelvis = 0.5 * (p.position(Joint::HipLeft) + p.position(Joint::HipRight));
  const Eigen::Vector3d rest_pelvis = 0.5 * (sk.rest(Joint::HipLeft) + sk.rest(Joint::HipRight));
  EXPECT_NEAR(pelvis.x() - rest_pelvis.x(), step.x(), 0.02);
}

// Up on the balls of both feet (the foot goals' heels raised): the support is the forefeet, and
// the balanced trunk puts the CoM over them, the pelvis coming forward with it; the legs stand
// on the raised ankles. On flat feet the same goals leave the CoM where the support point has it.
TEST(AnalyticBalanced, OnTheBallsOfTheFeetTheCentreOfMassGoesOverTheForefeet) {
  const Skeleton sk = defaultSkeleton(1.75);
  const FootPrint print;
  const double h = sk.subject_height;
  EffectorGoals flat;
  AnalyticSolver standing(sk);
  flat.head_W = sk.rest(Joint::Head);
  flat.cog_W = standing.posture().com_W;
  standing.solve(flat);
  const double standing_com_x = standing.posture().com_W.x();
  EffectorGoals tiptoe = flat;
  const double rise = testing::raiseBothHeels(sk, 0.35, tiptoe);
  // The whole body goes up with the ankles and forward over the forefeet, the head with it.
  const double ball_x = sk.rest(Joint::AnkleLeft).x() + print.ball * h;
  const double forward = ball_x + 0.5 * (print.toe - print.ball) * h - standing_com_x;
  *tiptoe.head_W += Eigen::Vector3d(forward, 0.0, rise);
  // The forefoot rule alone: the straight legs end short of ankles raised by the head's whole
  // rise, and the legs' lead (TheLegsLeadTheComGoalForwardWithinTheSupport) would move the goal.
  AnalyticSettings no_lead;
  no_lead.leg_lead_gain = 0.0;
  AnalyticSolver solver(sk, no_lead);
  for (int frame = 0; frame < 5; ++frame) solver.solve(tiptoe);
  const Posture& p = solver.posture();
  EXPECT_GT(p.com_W.x(), ball_x + 0.02) << "the CoM over the forefeet";
  EXPECT_LT(p.com_W.x(), sk.rest(Joint::AnkleLeft).x() + print.toe * h);
  EXPECT_GT(p.com_W.x() - standing_com_x, 0.08);
  const Eigen::Vector3d pelvis = 0.5 * (p.position(Joint::HipLeft) + p.position(Joint::HipRight));
  const Eigen::Vector3d rest_pelvis = 0.5 * (sk.rest(Joint::HipLeft) + sk.rest(Joint::HipRight));
  EXPECT_GT(pelvis.x() - rest_pelvis.x(), 0.05);
  EXPECT_LT((p.position(Joint::Head) - *tiptoe.head_W).norm(), 1e-6);
  // The legs stand on the raised ankles; straight and leaning forward over the balls, they end
  // 1.7 cm short of ankles raised by the head's whole rise.
  for (int s = 0; s < 2; ++s)
    EXPECT_LT((p.position(ankleOf(static_cast<Side>(s))) - tiptoe.foot(s)->ankle_W).norm(), 0.02) << s;
  // The same ankles with the heels down (no lift): the support point keeps the CoM back.
  EffectorGoals heels_down = tiptoe;
  heels_down.foot_left->heel_lift = heels_down.foot_right->heel_lift = 0.0;
  AnalyticSolver down(sk, no_lead);
  for (int frame = 0; frame < 5; ++frame) down.solve(heels_down);
  EXPECT_LT(down.posture().com_W.x(), ball_x);
}

// The standing support point is a prior; planted feet are on the floor. A person leaning across a
// deep bench rolls the weight onto the balls of the feet: with the CoM goal held over the standing
// place, the trunk that meets the head puts the hips so far back that the legs cannot reach the
// ankles, which hang off the floor (reach-deep-bench: 10 cm). leg_lead_gain moves the next frame's
// CoM goal forward by the legs' miss, inside the support polygon; when the lean ends, back.
TEST(AnalyticBalanced, TheLegsLeadTheComGoalForwardWithinTheSupport) {
  const Skeleton sk = defaultSkeleton(1.75);
  AnalyticSettings off;
  off.leg_lead_gain = 0.0;
  const AnalyticSettings on;  // the defaults
  ASSERT_GT(on.leg_lead_gain, 0.0);
  AnalyticSolver held(sk, off), led(sk, on);
  EffectorGoals standing;
  standing.head_W = sk.rest(Joint::Head);
  standing.cog_W = held.posture().com_W;
  for (int frame = 0; frame < 5; ++frame) {
    held.solve(standing);
    led.solve(standing);
  }
  const double standing_com_x = led.posture().com_W.x();
  EffectorGoals lean = standing;
  lean.head_W = *standing.head_W + Eigen::Vector3d(0.40, 0.0, -0.25);
  const auto legMiss = [&](const Posture& p) {
    double worst = 0.0;
    for (int s = 0; s < 2; ++s)
      worst = std::max(
          worst, (p.position(ankleOf(static_cast<Side>(s))) - sk.rest(ankleOf(static_cast<Side>(s)))).norm());
    return worst;
  };
  for (int frame = 0; frame < 60; ++frame) {
    held.solve(lean);
    led.solve(lean);
  }
  const Eigen::Vector3d settled = led.posture().com_W;
  led.solve(lean);
  EXPECT_LT((led.posture().com_W - settled).norm(), 1e-3) << "the lead settles, it does not ring";
  const double held_miss = legMiss(held.posture()), led_miss = legMiss(led.posture());
  ASSERT_GT(held_miss, 0.02) << "the case needs hips held beyond the legs' reach";
  EXPECT_LT(led_miss, held_miss / 3.0) << "held " << held_miss << " led " << led_miss;
  EXPECT_LT((led.posture().position(Joint::Head) - *lean.head_W).norm(), 1e-6)
      << "the head still on its goal";
  const double forward = led.posture().com_W.x() - standing_com_x;
  EXPECT_GT(forward, 0.02) << "the CoM went forward";
  const SupportPolygon support = supportPolygon(FeetState::standing(sk), sk.subject_height);
  EXPECT_GE(support.depth(led.posture().com_W.head<2>()), BalanceTargetSettings{}.margin - 1e-3)
      << "inside the support";
  for (int frame = 0; frame < 120; ++frame) led.solve(standing);
  EXPECT_LT(std::abs(led.posture().com_W.x() - standing_com_x), 0.005) << "and back over the standing place";
}

}  // namespace
}  // namespace reachlab::ik
