// The ReachLab PIK's Pelvis body (BodyLayout::Pelvis): standing on the feet, the shoulder
// targets carried with the pelvis, the legs' extension range, the reach beyond the arm (and the
// shoulder girdle's) and the pelvis' attraction over the feet. The rest of PikSolver is pik_solver.cpp.
#include <algorithm>
#include <cmath>
#include <cstring>

#include "reachlab/ik/pik_solver.h"
#include "shoulder_girdle.h"

namespace reachlab::ik {

Eigen::Vector3d PikSolver::shoulderTarget(Side side) const {
  const Eigen::Vector3d& rest = m_model.skeleton().rest(shoulderOf(side));
  if (!pelvisBody()) return rest;
  const Eigen::Vector3d translation(m_kin.q[dofIndex(BodyDof::PelvisForward)],
                                    m_kin.q[dofIndex(BodyDof::PelvisLeft)],
                                    m_kin.q[dofIndex(BodyDof::PelvisHeight)]);
  return m_model.restPelvis() + translation + m_shoulder_from_pelvis[static_cast<int>(side)];
}

void PikSolver::turnShoulderTargets() {
  const Eigen::Vector3d& mid = m_model.restPelvis();
  const double c = std::cos(m_kin.pelvis_yaw), sn = std::sin(m_kin.pelvis_yaw);
  for (Side side : {Side::Left, Side::Right}) {
    const Eigen::Vector3d offset = m_model.skeleton().rest(shoulderOf(side)) - mid;
    m_shoulder_from_pelvis[static_cast<int>(side)] =
        Eigen::Vector3d(c * offset.x() - sn * offset.y(), sn * offset.x() + c * offset.y(), offset.z());
  }
}

Eigen::Vector3d PikSolver::wristTarget(Side side, const Eigen::Vector3d& goal) const {
  if (!pelvisBody() || !m_settings.wrist_within_reach) return goal;
  const Eigen::Vector3d& shoulder = m_kin.position(shoulderOf(side));
  const Eigen::Vector3d to_goal = goal - shoulder;
  const double reach = m_model.armLength(side);
  const double distance = to_goal.norm();
  return distance > reach ? Eigen::Vector3d(shoulder + (reach / distance) * to_goal) : goal;
}

SolveStatus PikSolver::reachBeyondTheArms(const EffectorGoals& goals, SolveStatus status) {
  // On legs a wrist goal out of reach is met where the arm reaches toward it, and the shoulder
  // girdle (not a dof of the body model) carries the arm up to kGirdleReach further, as the
  // analytic solver's: a goal beyond that too is Unreachable, converged or not.
  const bool girdle = pelvisBody() && m_settings.wrist_within_reach;
  for (Side side : {Side::Left, Side::Right}) {
    const std::optional<Eigen::Vector3d>& goal =
        side == Side::Left ? goals.wrist_left_W : goals.wrist_right_W;
    if (!goal) continue;
    const Eigen::Vector3d& shoulder = m_kin.position(shoulderOf(side));
    double reach = m_model.armLength(side);
    if (girdle) {
      const Eigen::Vector3d shift = girdleShift(shoulder, *goal, reach);
      for (Joint joint : {shoulderOf(side), elbowOf(side), wristOf(side)})
        m_posture.p_W[index(joint)] += shift;
      m_posture.com_W += m_model.options().segments.arm * shift;
      reach += kGirdleReach;
    }
    if ((status == SolveStatus::MaxSteps || status == SolveStatus::Converged) &&
        (*goal - shoulder).norm() > reach + m_settings.tolerance)
      status = SolveStatus::Unreachable;
  }
  return status;
}

void PikSolver::reachError(int s, const std::optional<Eigen::Vector3d>& goal,
                           const std::optional<Eigen::Vector3d>& target, double& sum) {
  if (m_reach_task[s] < 0) return;
  m_ik.setActive(m_reach_task[s], false);
  if (!goal) return;
  // What the arm cannot reach, asked of the shoulder (counted: a goal the body can reach by
  // moving the trunk is not "converged" until it is reached).
  // What the girdle carries after the solve (reachBeyondTheArms' girdleShift) is not asked of
  // the trunk: only the rest (exactly none within the girdle's reach).
  Eigen::Vector3d beyond = *goal - *target;
  const double excess = beyond.norm();
  beyond *= excess > 0.0 ? (excess - girdleCarries(excess)) / excess : 0.0;
  m_ik.setActive(m_reach_task[s], beyond.squaredNorm() > 0.0);
  m_ik.error(m_reach_task[s]) = beyond;
  countConverging(beyond.norm(), sum);
}

void PikSolver::legErrors(double& sum) {
  for (int s = 0; s < 2; ++s) {
    if (m_leg_task[s] < 0) continue;
    // How far the hip-to-ankle distance lies outside the leg's extension range (signed): it
    // counts for convergence and is the level's residual. Which leg a step holds, and how, is
    // holdLegInRange's (legRows turns the rows off before each step).
    const double overshoot = legOvershoot(s);
    m_ik.setActive(m_leg_task[s], overshoot != 0.0);
    m_ik.error(m_leg_task[s])[0] = -overshoot;
    countConverging(std::abs(overshoot), sum);
  }
}

void PikSolver::legRows() {
  for (int s = 0; s < 2; ++s) {
    if (m_leg_task[s] < 0) continue;
    m_ik.setActive(m_leg_task[s], false);
    // The hips ride on the pelvis: its translations move them one to one, its pitch (stage 0)
    // turns them about its pivot. d |hip − ankle| / dθ = uᵀ d hip / dθ (the ankle goal is fixed).
    const Eigen::Vector3d& hip = m_kin.position(hipOf(static_cast<Side>(s)));
    const Eigen::Vector3d to_hip = hip - m_kin.ankle_goal_W[s];
    m_leg_length[s] = to_hip.norm();
    const Eigen::Vector3d u = to_hip / m_leg_length[s];
    const PelvisStage& pitch = m_model.pelvisStage(0);
    m_leg_row[s] << u, pitch.factor * u.dot(m_kin.stage_axis_W[0].cross(hip - m_kin.stage_pivot_W[0]));
  }
}

std::array<int, 4> PikSolver::legRowDofs() const {
  return {dofIndex(BodyDof::PelvisForward), dofIndex(BodyDof::PelvisLeft), dofIndex(BodyDof::PelvisHeight),
          m_model.pelvisStage(0).dof};
}

double PikSolver::legChange(int side, const BodyVector& delta) const {
  const std::array<int, 4> dofs = legRowDofs();
  double change = 0.0;
  for (int k = 0; k < 4; ++k) change += m_leg_row[side][k] * delta[dofs[k]];
  return change;
}

bool PikSolver::holdLegInRange() {
  // The legs' range is one-sided: a leg's row belongs on the balance level only when the step
  // would leave that leg outside the range (predicted to first order, as the step itself), and
  // then it aims the leg at the edge. The row used to be an equality whenever the leg was
  // outside, with two faults. A leg pulled back to its edge stayed a rounding error outside it
  // and was held at full length through a knee bend. And the balance corrector solved the row
  // again with the step's stale error and Jacobian, correcting the overshoot twice:
  // overhead-tiptoe cycled with period 3, the wrists 17 → 135 → 273 mm off their goals.
  // One leg at a time, the farthest outside: standing, both legs are near full length and
  // nearly parallel, and both rows held at once as equalities locked the pelvis' forward
  // translation (forward-reach's trunk folded into an S against the thorax limit instead of
  // the hips going back). Chosen on the tuning subset (evaluate --suite, PIK5 mean of the nine
  // columns, seeds 1 / 2 / 3): one leg 19.1 / 16.8 / 22.0 mm, both 23.9 / 17.3 / 24.1, the
  // equality row and its double correction 20.3 / 20.8 / 22.7.
  int worst = -1;
  double worst_out = 0.0, worst_edge = 0.0;
  for (int s = 0; s < 2; ++s) {
    if (m_leg_task[s] < 0 || m_ik.active(m_leg_task[s])) continue;
    const double next = m_leg_length[s] + legChange(s, m_delta);
    const auto [shortest, longest] = legRange(s);
    const double edge = std::clamp(next, shortest, longest);
    if (std::abs(next - edge) > worst_out) worst = s, worst_out = std::abs(next - edge), worst_edge = edge;
  }
  if (worst < 0) return false;
  m_ik.setActive(m_leg_task[worst], true);
  m_ik.error(m_leg_task[worst])[0] = worst_edge - m_leg_length[worst];
  auto& J = m_ik.jacobian(m_leg_task[worst]);
  J.setZero();
  const std::array<int, 4> dofs = legRowDofs();
  for (int k = 0; k < 4; ++k) J(0, dofs[k]) += m_leg_row[worst][k];
  return true;
}

void PikSolver::attractPelvisOverFeet() {
  // The pelvis is attracted to standing over the feet: its height to the calibration stance's,
  // its horizontal place to where the calibration has it relative to the planted ankles.
  auto& z = m_ik.optimisation();
  Eigen::Vector2d base = Eigen::Vector2d::Zero();
  int n = 0;
  for (int s = 0; s < 2; ++s)
    if (m_feet.supports(s)) base += m_feet.ankle_W[s].head<2>(), ++n;
  const Eigen::Vector2d over_feet = base / n - m_rest_ankles_xy;
  z[dofIndex(BodyDof::PelvisForward)] =
      -m_settings.rest_gain * (m_kin.q[dofIndex(BodyDof::PelvisForward)] - over_feet.x());
  z[dofIndex(BodyDof::PelvisLeft)] =
      -m_settings.rest_gain * (m_kin.q[dofIndex(BodyDof::PelvisLeft)] - over_feet.y());
}

std::pair<double, double> PikSolver::legRange(int side) const {
  const double leg = m_model.skeleton().thigh_length[side] + m_model.skeleton().shank_length[side];
  const BodyModelOptions& o = m_model.options();
  return {o.min_leg_extension * leg, o.max_leg_extension * leg};
}

double PikSolver::legOvershoot(int side) const {
  const double length = (m_kin.position(hipOf(static_cast<Side>(side))) - m_kin.ankle_goal_W[side]).norm();
  const auto [shortest, longest] = legRange(side);
  return length - std::clamp(length, shortest, longest);
}

void PikSolver::leadBalanceByTheHead(const EffectorGoals& goals) {
  const BalanceTargetSettings& s = m_settings.balance_target;
  if (!pelvisBody() || s.head_lead_gain == 0.0) return;
  // No head goal (lost), or a measured pelvis placing the target instead: the shift only decays.
  const double miss = goals.head_W && !balancesByPelvis(goals)
                          ? (goals.head_W->head<2>() - m_posture.position(Joint::Head).head<2>())
                                .dot(headingDirection(m_feet.pelvis_yaw))
                          : 0.0;
  m_head_lead.update(miss, s.head_lead_gain, s.head_lead_leak);
}

double PikSolver::headHeightGoal(double goal_z) const {
  // The standing head rises and sinks with the ankles (a heel lift the feet report).
  const double ankles = 0.5 * (m_kin.ankle_goal_W[0].z() + m_kin.ankle_goal_W[1].z());
  const double standing = m_standing_head_z + ankles - m_rest_ankles_z;
  const double d = goal_z - standing, n = m_settings.head_height_noise;
  return n > 0.0 ? standing + d * d * d / (d * d + n * n) : goal_z;
}

// The share of each frame's change of the CoM-over-pelvis offset that standOnFeet takes.
constexpr double kComOverPelvisSmoothing = 0.5;

void PikSolver::standOnFeet(const EffectorGoals& goals) {
  if (!pelvisBody()) return;  // the paper's body balances over its calibration CoM (Table 1)
  m_feet.update(m_model.skeleton(), goals);
  const Skeleton& skeleton = m_model.skeleton();
  // The support polygon is a function of the feet alone: planted feet stand still for many frames.
  const bool same_support =
      m_support_valid && m_support_feet.planted == m_feet.planted &&
      std::memcmp(m_support_feet.ankle_W.data(), m_feet.ankle_W.data(), sizeof m_feet.ankle_W) == 0 &&
      std::memcmp(m_support_feet.yaw.data(), m_feet.yaw.data(), sizeof m_feet.yaw) == 0 &&
      std::memcmp(m_support_feet.heel_lift.data(), m_feet.heel_lift.data(), sizeof m_feet.heel_lift) == 0;
  if (!same_support) {
    m_support = supportPolygon(m_feet, skeleton.subject_height);
    m_support_feet = m_feet;
    m_support_valid = true;
  }
  m_target_follows_cog = goals.cog_W.has_value() && m_settings.balance_target.cog_weight.y() > 0.0;
  m_balance_target = ik::balanceTarget(m_feet, m_support, m_model.restComXY() - m_rest_ankles_xy, goals.cog_W,
                                       m_settings.balance_target, skeleton.subject_height);
  const BalanceTargetSettings& target = m_settings.balance_target;
  if (balancesByPelvis(goals)) {
    // The postures' CoM over their pelvis carries the measured pelvis to a CoM target. Taken
    // from the last posture alone, the loop can swing at two frames a period: a target met by
    // moving the pelvis more than the CoM (the trunk leaning against it) changes the next
    // frame's offset by more than the target moved (overhead-tiptoe, seed 1, coming back from
    // the lean: the pelvis 178, 150, 203, 98, 218, 59 mm). Half of each frame's change is taken
    // (kComOverPelvisSmoothing, chosen on the tuning subset: PIK5 17.96 mm against 18.07 taking
    // all of it, 18.03 a quarter). Damping it toward the standing offset instead was worse
    // (19.85: forward-reach's arms ahead of the trunk then held the pelvis 4 cm back).
    const Eigen::Vector3d pelvis =
        0.5 * (m_posture.position(Joint::HipLeft) + m_posture.position(Joint::HipRight));
    const Eigen::Vector2d offset = (m_posture.com_W - pelvis).head<2>();
    m_com_over_pelvis =
        m_com_over_pelvis
            ? Eigen::Vector2d(*m_com_over_pelvis + kComOverPelvisSmoothing * (offset - *m_com_over_pelvis))
            : offset;
    // Along the heading, target.pelvis_weight of the way to where the measured pelvis puts the
    // CoM; across it the target stays (the CoG is followed there).
    const Eigen::Vector2d forward = headingDirection(m_feet.pelvis_yaw);
    const Eigen::Vector2d led = goals.pelvis_W->head<2>() + *m_com_over_pelvis;
    m_balance_target += target.pelvis_weight * (led - m_balance_target).dot(forward) * forward;
    m_balance_target = m_support.clamp(m_balance_target, target.margin);
  } else {
    m_com_over_pelvis.reset();  // a pelvis measured again starts from that frame's posture
  }

  if (m_head_lead.shift != 0.0 && !balancesByPelvis(goals))
    m_balance_target =
        m_head_lead.apply(m_balance_target, m_support, m_feet.pelvis_yaw, m_settings.balance_target.margin);
  // m_kin holds the kinematics of m_kin.q on the last feet (every solve, reset and
  // setJointAngles ends on a forward kinematics): unless the ankles or the heading changed (bit
  // for bit), it is this frame's already. Vision gives no feet yet, so they stand still.
  const bool feet_moved =
      std::memcmp(m_kin.ankle_goal_W.data(), m_feet.ankle_W.data(), sizeof m_feet.ankle_W) != 0 ||
      std::memcmp(&m_kin.pelvis_yaw, &m_feet.pelvis_yaw, sizeof m_feet.pelvis_yaw) != 0;
  if (!feet_moved) return;
  m_kin.ankle_goal_W = m_feet.ankle_W;
  m_kin.pelvis_yaw = m_feet.pelvis_yaw;
  turnShoulderTargets();
  forwardKinematics(m_model, m_kin.q, m_kin);
}

}  // namespace reachlab::ik
