// The analytic solver's trunks (paper §5.1 and the balanced trunk on legs): where the lower body,
// back, thorax, neck and head go for a head goal, a CoG and the hands, and the clavicles.
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <limits>

#include "analytic_trunk_geometry.h"
#include "hand_symmetry.h"
#include "reachlab/ik/analytic_solver.h"
#include "reachlab/ik/legs.h"

namespace reachlab::ik {
namespace {

constexpr double kPi = 3.14159265358979323846;

using detail::tilt;
using detail::trunkAxes;
constexpr int kBalanceIterations = 12;
constexpr double kBalanceTolerance = 1e-7;  // radians: stop when a step is this small

// The balanced trunk's segment orientations for a thorax tilt `theta` (rotation vector about
// horizontal axes): the forward flexion (about `flexion_axis`) is shared by the pelvis (hip
// flexion) and the lumbar segment, which takes half of the rest on top of the pelvis; a
// sideways bend is the spine's alone (the back half of it); the neck leans by neck_lean.
struct TrunkTilts {
  Eigen::Matrix3d pelvis, back, thorax, neck;
};

TrunkTilts trunkTilts(const Eigen::Vector2d& theta, const Eigen::Vector2d& flexion_axis,
                      const AnalyticSettings& settings) {
  const Eigen::Vector2d flexion = theta.dot(flexion_axis) * flexion_axis;
  const Eigen::Vector2d sideways = theta - flexion;
  const double share = settings.pelvis_flexion_share;
  return {tilt(share * flexion), tilt(0.5 * (1.0 + share) * flexion + 0.5 * sideways), tilt(theta),
          tilt(settings.neck_lean * theta)};
}

// Where the balanced trunk puts the whole-body CoM for a measured CoG.
Eigen::Vector3d comGoal(Eigen::Vector3d cog, const Eigen::Vector2d& standing_com_xy,
                        const Eigen::Vector2d& flexion_axis, const AnalyticSettings& settings,
                        const FeetState& feet, double subject_height) {
  // In the horizontal plane, forward and sideways each by its own weight (the centroid's depth
  // is poorly measured), see support_weight.
  const Eigen::Vector2d offset = cog.head<2>() - standing_com_xy;
  const double sideways = offset.dot(flexion_axis);
  cog.head<2>() -= settings.support_weight * (offset - sideways * flexion_axis) +
                   settings.lateral_support_weight * sideways * flexion_axis;
  // On the balls of the feet (a heel the foot cue raised) the support is the forefeet alone, out
  // from under the standing support point: the CoM goes over them, as the numeric IK's balance
  // target does (support.h). On flat feet this model is the support weights' alone.
  if (onTheBalls(feet)) {
    const SupportPolygon support = supportPolygon(feet, subject_height);
    cog.head<2>() =
        support.clamp(overTheBalls(feet, cog.head<2>(), subject_height), BalanceTargetSettings{}.margin);
  }
  return cog;
}

}  // namespace

void AnalyticSolver::placeTrunk() {
  // The chain from the foot (lower body, back, thorax carrying the shoulders, neck → head), then
  // translated so the head sits on m_head_W. With one rotation for all four (paper) this is the
  // rigid body turned about the head.
  const auto rest = [&](Joint joint) -> const Eigen::Vector3d& { return m_skeleton.rest(joint); };
  std::array<Eigen::Vector3d, kJointCount>& p = m_posture.p_W;
  const bool paper = m_settings.trunk_model == AnalyticTrunkModel::Paper;
  p[index(Joint::Foot)] = rest(Joint::Foot);
  if (paper)
    p[index(Joint::Back)] = p[index(Joint::Foot)] + m_R_lower * (rest(Joint::Back) - rest(Joint::Foot));
  else
    placePelvis(m_R_lower, m_R_pelvis, p);
  p[index(Joint::Thorax)] = p[index(Joint::Back)] + m_R_back * (rest(Joint::Thorax) - rest(Joint::Back));
  p[index(Joint::Neck)] = p[index(Joint::Thorax)] + m_R_WT * (rest(Joint::Neck) - rest(Joint::Thorax));
  for (Side side : {Side::Left, Side::Right})
    p[index(shoulderOf(side))] =
        shoulderOnThorax(side, m_R_WT, p[index(Joint::Thorax)], p[index(Joint::Neck)]);
  p[index(Joint::Head)] = p[index(Joint::Neck)] + m_R_neck * (rest(Joint::Head) - rest(Joint::Neck));
  const Eigen::Vector3d shift = m_head_W - p[index(Joint::Head)];
  for (Joint joint : {Joint::Foot, Joint::Back, Joint::Thorax, Joint::Neck, Joint::Head, Joint::ShoulderLeft,
                      Joint::ShoulderRight})
    p[index(joint)] += shift;
  p[index(Joint::Head)] = m_head_W;  // exactly, whatever the rounding of the chain
  m_posture.R_W[index(Joint::Foot)] = Eigen::Quaterniond(m_R_lower);
  m_posture.R_W[index(Joint::Back)] = Eigen::Quaterniond(m_R_back);
  m_posture.R_W[index(Joint::Thorax)] = Eigen::Quaterniond(m_R_WT);
  const Eigen::Quaterniond q_neck(m_R_neck);
  for (Joint joint : {Joint::Neck, Joint::Head}) m_posture.R_W[index(joint)] = q_neck;
  // The paper's trunk is one rigid body with no floor: its legs hang under it. The balanced
  // trunk's legs stand on the feet (two-bone from the hips the trunk carries): a lower head is a
  // knee bend, a head moved sideways a weight shift over the planted ankles; its pelvis turns
  // about the hips by the fit's hip flexion. These are the legs the fit weighed.
  if (paper) {
    placeLegsUnderRigidLowerBody(m_skeleton, m_R_lower, m_posture);
    return;
  }
  PelvisPose pelvis;
  pelvis.back_W = p[index(Joint::Back)];
  pelvis.R_W = m_R_pelvis;
  standLegsOnFeet(m_skeleton, pelvis, m_feet, m_posture);
}

Eigen::Vector3d AnalyticSolver::postureCom() const {
  if (m_settings.trunk_model == AnalyticTrunkModel::Paper)
    return centreOfMass(m_posture.p_W, m_settings.masses);
  return balancedCom(m_posture.p_W);
}

Eigen::Vector3d AnalyticSolver::shoulderOnThorax(Side side, const Eigen::Matrix3d& R,
                                                 const Eigen::Vector3d& p_thorax,
                                                 const Eigen::Vector3d& p_neck) const {
  const int s = static_cast<int>(side);
  const Eigen::Vector3d& shoulder = m_skeleton.rest(shoulderOf(side));
  // Without elevation exactly the rigid thorax's shoulder (the paper's trunk, bit for bit).
  if (m_clavicle[s] == 0.0) return p_thorax + R * (shoulder - m_skeleton.rest(Joint::Thorax));
  return p_neck + R * (m_R_clavicle[s] * (shoulder - m_skeleton.rest(Joint::Neck)));
}

void AnalyticSolver::updateClavicles(const EffectorGoals& goals) {
  for (int s = 0; s < 2; ++s) {
    // An arm without a goal keeps its posture relative to the trunk, clavicle included.
    if (!(s == 0 ? goals.wrist_left_W : goals.wrist_right_W)) continue;
    double elevation = 0.0;
    if (m_settings.trunk_model == AnalyticTrunkModel::Balanced && m_settings.clavicle_elevation_ratio > 0.0) {
      // Humerothoracic elevation: the upper arm's angle from its hanging calibration direction.
      const double c = m_a0[s].dot(m_arm[s].R_TS * m_a0[s]);
      const double humeral = std::acos(std::clamp(c, -1.0, 1.0));
      elevation = m_settings.clavicle_elevation_ratio * std::max(0.0, humeral - m_settings.clavicle_onset);
    }
    m_clavicle[s] = elevation;
    // About the forward axis, the shoulder upward: positive for the left side (+y in the
    // calibration axes), negative for the right.
    const double sign = s == 0 ? 1.0 : -1.0;
    m_R_clavicle[s] = Eigen::AngleAxisd(sign * elevation, m_rest_forward).toRotationMatrix();
  }
}

void AnalyticSolver::placePelvis(const Eigen::Matrix3d& R_lower, const Eigen::Matrix3d& R_pelvis,
                                 std::array<Eigen::Vector3d, kJointCount>& p) const {
  const Eigen::Vector3d hip_mid =
      p[index(Joint::Foot)] + R_lower * (m_rest_hip_mid - m_skeleton.rest(Joint::Foot));
  p[index(Joint::Back)] = hip_mid + R_pelvis * (m_skeleton.rest(Joint::Back) - m_rest_hip_mid);
  for (Side side : {Side::Left, Side::Right})
    p[index(hipOf(side))] = hip_mid + R_pelvis * (m_skeleton.rest(hipOf(side)) - m_rest_hip_mid);
}

bool AnalyticSolver::clampThoraxTilt(Eigen::Vector2d& x) const {
  const double flexion = x.dot(m_flexion_axis);
  const Eigen::Vector2d side = x - flexion * m_flexion_axis;
  const double clamped_flexion =
      std::clamp(flexion, -m_settings.max_trunk_tilt, m_settings.max_trunk_flexion);
  const double side_angle = side.norm();
  const double side_scale =
      side_angle > m_settings.max_trunk_tilt ? m_settings.max_trunk_tilt / side_angle : 1.0;
  if (clamped_flexion == flexion && side_scale == 1.0) return false;
  x = clamped_flexion * m_flexion_axis + side_scale * side;
  return true;
}

void AnalyticSolver::balancedTrunk(const Eigen::Vector4d& x,
                                   std::array<Eigen::Vector3d, kJointCount>& p) const {
  const auto rest = [&](Joint joint) -> const Eigen::Vector3d& { return m_skeleton.rest(joint); };
  const TrunkTilts t = trunkTilts(x.tail<2>(), m_flexion_axis, m_settings);
  p[index(Joint::Foot)] = rest(Joint::Foot);
  placePelvis(tilt(x.head<2>()), t.pelvis, p);
  p[index(Joint::Thorax)] = p[index(Joint::Back)] + t.back * (rest(Joint::Thorax) - rest(Joint::Back));
  p[index(Joint::Neck)] = p[index(Joint::Thorax)] + t.thorax * (rest(Joint::Neck) - rest(Joint::Thorax));
  for (Side side : {Side::Left, Side::Right})
    p[index(shoulderOf(side))] =
        shoulderOnThorax(side, t.thorax, p[index(Joint::Thorax)], p[index(Joint::Neck)]);
  p[index(Joint::Head)] = p[index(Joint::Neck)] + t.neck * (rest(Joint::Head) - rest(Joint::Neck));
}

Eigen::Vector3d AnalyticSolver::balancedCom(const std::array<Eigen::Vector3d, kJointCount>& p) const {
  return centreOfMass(p, m_balance_points, m_balance_forward_W);
}

Eigen::Vector4d AnalyticSolver::balanceResidual(const Eigen::Vector4d& x, const Eigen::Vector3d& head_W,
                                                const Eigen::Vector3d& cog_W,
                                                const ArmMassInput& arms) const {
  std::array<Eigen::Vector3d, kJointCount> p;
  balancedTrunk(x, p);
  Eigen::Vector4d r;
  r.head<2>() = (head_W - p[index(Joint::Head)]).head<2>();
  // The body as it will stand (placeTrunk): lowered or raised onto the head goal, the arms on
  // their shoulders, each leg two-bone from its hip to its ankle on the floor, the knees forward.
  const double dz = head_W.z() - p[index(Joint::Head)].z();
  for (Joint joint : {Joint::Back, Joint::Thorax, Joint::Neck, Joint::Head, Joint::ShoulderLeft,
                      Joint::ShoulderRight, Joint::HipLeft, Joint::HipRight})
    p[index(joint)].z() += dz;
  for (int s = 0; s < 2; ++s) {
    const Side side = static_cast<Side>(s);
    const Eigen::Vector3d& shoulder = p[index(shoulderOf(side))];
    p[index(elbowOf(side))] = shoulder + arms.elbow_from_shoulder[s];
    p[index(wristOf(side))] =
        arms.wrist_in_world[s] ? arms.wrist[s] : Eigen::Vector3d(shoulder + arms.wrist[s]);
    const LegChain leg = solveLeg(p[index(hipOf(side))], m_feet.ankle_W[s], m_skeleton.thigh_length[s],
                                  m_skeleton.shank_length[s], m_knee_forward);
    p[index(kneeOf(side))] = leg.knee;
    p[index(ankleOf(side))] = leg.ankle;
  }
  r.tail<2>() = (cog_W - balancedCom(p)).head<2>();
  if (m_balance_pelvis) {
    // The pelvis's forward miss in place of the CoM's: the hips' measured depth decides between
    // a lean over the feet and a bow, which the head alone cannot.
    const Eigen::Vector2d pelvis = 0.5 * (p[index(Joint::HipLeft)] + p[index(Joint::HipRight)]).head<2>();
    const double miss =
        (*m_balance_pelvis - pelvis).dot(m_balance_heading) - r.tail<2>().dot(m_balance_heading);
    r.tail<2>() += m_settings.pelvis_weight * miss * m_balance_heading;
  }
  return r;
}

SolveStatus AnalyticSolver::solveTrunkPaper(const EffectorGoals& goals) {
  SolveStatus status = SolveStatus::Converged;
  if (!m_settings.use_cog) {
    m_R_WT.setIdentity();
  } else if (goals.head_W && goals.cog_W) {
    Eigen::Vector3d up = *goals.head_W - *goals.cog_W;
    const Eigen::Vector3d right_now = m_R_WT * m_rest_right;
    bool degenerate = up.norm() < 1e-6;
    if (!degenerate) {
      up.normalize();
      Eigen::Vector3d lateral = (1.0 - m_settings.trunk_hand_weight) * right_now;
      if (goals.wrist_left_W && goals.wrist_right_W) {
        Eigen::Vector3d hands = *goals.wrist_right_W - *goals.wrist_left_W;
        hands.z() = 0.0;
        if (hands.norm() > 1e-6) lateral += m_settings.trunk_hand_weight * hands.normalized();
      }
      lateral -= lateral.dot(up) * up;
      if (lateral.norm() < 1e-6) {  // hands opposite to the body axis, or a pure-hand vector along L
        lateral = right_now - right_now.dot(up) * up;
        degenerate = lateral.norm() < 1e-6;
      }
      if (!degenerate) m_R_WT = trunkAxes(up, lateral.normalized()) * m_rest_axes.transpose();
    }
    if (degenerate) status = SolveStatus::Singular;  // previous orientation kept
  }
  m_R_lower = m_R_WT;
  m_R_pelvis = m_R_WT;
  m_R_back = m_R_WT;
  m_R_neck = m_R_WT;
  if (goals.head_W) m_head_W = *goals.head_W;
  return status;
}

// The arms' share of the CoG: the wrists at their goals, the elbows held relative to the
// shoulder from the previous arm solution (a frame's lag on 2 % of the body mass). An arm
// without a goal keeps its posture relative to the trunk.
AnalyticSolver::ArmMassInput AnalyticSolver::armMassInput(const EffectorGoals& goals) const {
  ArmMassInput arms;
  for (int s = 0; s < 2; ++s) {
    const Side side = static_cast<Side>(s);
    const Eigen::Vector3d& shoulder = m_posture.p_W[index(shoulderOf(side))];
    arms.elbow_from_shoulder[s] = m_posture.p_W[index(elbowOf(side))] - shoulder;
    const std::optional<Eigen::Vector3d>& wrist = s == 0 ? goals.wrist_left_W : goals.wrist_right_W;
    arms.wrist_in_world[s] = wrist.has_value();
    arms.wrist[s] = wrist ? *wrist : Eigen::Vector3d(m_posture.p_W[index(wristOf(side))] - shoulder);
  }
  return arms;
}

// Twist of the thorax about its own axis, filtered as the paper's weighted mean: each frame
// the twist moves by the fraction w toward a target, the hands' direction while they mirror
// each other, no twist (the feet stay planted) as they stop doing so. Without both hands
// there is no evidence either way and the twist is kept. Kept as an angle from the untwisted
// tilt, so a tilt changing direction does not turn the thorax.
void AnalyticSolver::updateTwist(const EffectorGoals& goals, const Eigen::Matrix3d& R_thorax,
                                 const Eigen::Vector3d& up) {
  if (!goals.wrist_left_W || !goals.wrist_right_W) return;
  Eigen::Vector3d hands = *goals.wrist_right_W - *goals.wrist_left_W;
  hands -= hands.dot(up) * up;
  double target = 0.0;
  if (hands.norm() > 1e-6) {
    const double asymmetry =
        detail::handAsymmetry(*goals.wrist_left_W, *goals.wrist_right_W, *goals.head_W, up);
    const Eigen::Vector3d untwisted = R_thorax * m_rest_right;
    // Hands crossed over (more than a quarter turn) are not a trunk twist.
    const double to_hands =
        std::clamp(std::atan2(untwisted.cross(hands).dot(up), untwisted.dot(hands)), -0.5 * kPi, 0.5 * kPi);
    target = detail::bimanualWeight(asymmetry, m_settings.hand_symmetry_scale) * to_hands;
  }
  m_twist += m_settings.trunk_hand_weight * (target - m_twist);
}

Eigen::Vector2d AnalyticSolver::standingComOverFeet() const {
  // The standing support point goes with the feet (a step, a turn): the calibration CoM's place
  // relative to the ankles, carried to where the planted ones stand now (both when neither is)
  // and turned with the heading they imply, as the numeric IK's pelvis is over them.
  Eigen::Vector2d now = Eigen::Vector2d::Zero(), rest = Eigen::Vector2d::Zero();
  int n = 0;
  for (int s = 0; s < 2; ++s)
    if (m_feet.supports(s)) {
      now += m_feet.ankle_W[s].head<2>();
      rest += m_skeleton.rest(ankleOf(static_cast<Side>(s))).head<2>();
      ++n;
    }
  now /= n, rest /= n;
  return now + Eigen::Rotation2Dd(m_feet.pelvis_yaw) * (m_standing_com_xy - rest);
}

void AnalyticSolver::leadTheComByTheLegs() {
  if (m_settings.trunk_model == AnalyticTrunkModel::Paper || m_settings.leg_lead_gain == 0.0) return;
  const Eigen::Vector2d forward = headingDirection(m_feet.pelvis_yaw);
  double miss = 0.0;
  int n = 0;
  for (int s = 0; s < 2; ++s)
    if (m_feet.supports(s)) {
      miss += (m_feet.ankle_W[s] - m_posture.position(ankleOf(static_cast<Side>(s)))).head<2>().dot(forward);
      ++n;
    }
  if (n > 0) miss /= n;
  m_leg_lead.update(miss, m_settings.leg_lead_gain, m_settings.leg_lead_leak);
}

SolveStatus AnalyticSolver::solveTrunkBalanced(const EffectorGoals& goals) {
  if (!goals.head_W) return SolveStatus::Converged;  // the trunk stays where it was
  const bool with_cog = m_settings.use_cog && goals.cog_W.has_value();
  const ArmMassInput arms = armMassInput(goals);
  Eigen::Vector3d cog = with_cog ? comGoal(*goals.cog_W, standingComOverFeet(), m_flexion_axis, m_settings,
                                           m_feet, m_skeleton.subject_height)
                                 : Eigen::Vector3d::Zero();
  m_balance_pelvis.reset();
  if (with_cog && goals.pelvis_W && m_settings.pelvis_weight > 0.0)
    m_balance_pelvis = goals.pelvis_W->head<2>();
  m_balance_heading = headingDirection(m_feet.pelvis_yaw);
  if (with_cog && m_leg_lead.shift != 0.0)
    cog.head<2>() = m_leg_lead.apply(cog.head<2>(), supportPolygon(m_feet, m_skeleton.subject_height),
                                     m_feet.pelvis_yaw, BalanceTargetSettings{}.margin);
  Eigen::Vector4d x = m_balance_x;
  if (!with_cog) x.head<2>().setZero();  // no CoG: the lower body stands upright
  // Newton steps with the residual's Jacobian at this frame's warm start (a bow's head moves
  // forward with only the cosine of the tilt, so the calibration posture's Jacobian overshoots
  // by 3x at 70°), taken again whenever a step does not halve the residual.
  const auto stepMatrices = [&](const Eigen::Vector4d& at, Eigen::Matrix4d& full,
                                Eigen::Matrix2d& head_only) {
    constexpr double h = 1e-6;
    Eigen::Matrix4d J;
    for (int k = 0; k < 4; ++k) {
      const Eigen::Vector4d dx = h * Eigen::Vector4d::Unit(k);
      J.col(k) = -(balanceResidual(at + dx, *goals.head_W, cog, arms) -
                   balanceResidual(at - dx, *goals.head_W, cog, arms)) /
                 (2.0 * h);
    }
    const Eigen::Matrix2d J_head = J.block<2, 2>(0, 2);
    full = std::fabs(J.determinant()) > 1e-10 ? Eigen::Matrix4d(J.inverse()) : m_balance_step;
    head_only = std::fabs(J_head.determinant()) > 1e-8 ? Eigen::Matrix2d(J_head.inverse()) : m_head_only_step;
  };
  Eigen::Matrix4d full_step;
  Eigen::Matrix2d head_step;
  stepMatrices(x, full_step, head_step);
  bool converged = false, at_limit = false;
  double previous_norm = std::numeric_limits<double>::infinity();
  for (int iteration = 0; iteration < kBalanceIterations && !converged; ++iteration) {
    const Eigen::Vector4d r = balanceResidual(x, *goals.head_W, cog, arms);
    const double norm = with_cog ? r.norm() : r.head<2>().norm();
    if (iteration > 0 && norm > 0.5 * previous_norm) stepMatrices(x, full_step, head_step);
    previous_norm = norm;
    Eigen::Vector4d step = Eigen::Vector4d::Zero();
    if (with_cog)
      step = full_step * r;
    else
      step.tail<2>() = head_step * r.head<2>();
    x += step;
    const double legs = x.head<2>().norm();
    at_limit = legs > m_settings.max_trunk_tilt;
    if (at_limit) x.head<2>() *= m_settings.max_trunk_tilt / legs;
    Eigen::Vector2d thorax = x.tail<2>();
    if (clampThoraxTilt(thorax)) {
      x.tail<2>() = thorax;
      at_limit = true;
    }
    converged = !(step.squaredNorm() > kBalanceTolerance * kBalanceTolerance);
  }
  if (!x.allFinite()) return SolveStatus::Singular;  // previous trunk kept
  m_balance_x = x;

  const TrunkTilts tilts = trunkTilts(x.tail<2>(), m_flexion_axis, m_settings);
  const Eigen::Matrix3d& R_thorax = tilts.thorax;
  const Eigen::Vector3d up = R_thorax * m_rest_up;
  updateTwist(goals, R_thorax, up);
  m_R_lower = tilt(x.head<2>());
  m_R_pelvis = tilts.pelvis;
  m_R_back = tilts.back;
  m_R_WT = Eigen::AngleAxisd(m_twist, up).toRotationMatrix() * R_thorax;
  // The head turns with the thorax and leans less (balancedTrunk).
  m_R_neck = tilts.neck * R_thorax.transpose() * m_R_WT;
  m_head_W = *goals.head_W;
  // At the tilt limit the head and CoG are not both met (the head is, by the shift: the foot
  // leaves its place); without convergence the fit stopped short.
  if (at_limit) return SolveStatus::Unreachable;
  return converged ? SolveStatus::Converged : SolveStatus::MaxSteps;
}

}  // namespace reachlab::ik
