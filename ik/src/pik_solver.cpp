#include "reachlab/ik/pik_solver.h"

#include "balance.h"
#include "pik_task_config.h"
#include "reachlab/ik/enum_names.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <stdexcept>
#include <string>

namespace reachlab::ik {
namespace {

// Solver levels. Paper: CoM 0, wrists 1, shoulders 2. ReachLab inserts a trunk level between
// the wrists and the shoulders, holding the head goal and the thorax facing, so its shoulders
// sit on level 3. Below the wrists, not beside them: the rigid model head cannot follow a real
// head exactly (people level the eyes as they lean), and at the wrists' level that residual
// pulled the wrists 1.5–3 mm off their goals on truth goals; one shared level costs the same
// as two separate ones would in accuracy (measured) and keeps a level free for extra tasks.
// On the Pelvis body the head task sits on the wrists' level instead (see the constructor).
// Extra tasks keep the Paper numbering (PikExtraTask::level: 2 = the shoulders' level),
// mapped by solverLevel().
constexpr int kComLevel = 0, kWristLevel = 1, kTrunkLevel = 2;

int shoulderLevel(PikHierarchy hierarchy) {
  return hierarchy == PikHierarchy::ReachLab ? kTrunkLevel + 1 : kTrunkLevel;
}

int solverLevel(PikHierarchy hierarchy, int paper_level) {
  return hierarchy == PikHierarchy::ReachLab && paper_level >= 2 ? paper_level + 1 : paper_level;
}

void checkTask(const PikTaskSettings& task, const char* name) {
  if (!(task.damping > 0.0 && std::isfinite(task.damping)))
    throw std::invalid_argument(std::string("PikSettings: ") + name + ".damping must be positive and finite");
  if (!(task.max_error_norm > 0.0))
    throw std::invalid_argument(std::string("PikSettings: ") + name + ".max_error_norm must be positive");
}

// FollowHierarchy: the paper's body for Table 1's hierarchy (its reproduction): trunk-only
// masses, the head rigid on the thorax and no clavicle; the whole body (masses, eyes-level
// neck, shoulder girdle rhythm as set) for ReachLab's.
BodyModelOptions resolvedBody(const PikSettings& settings) {
  BodyModelOptions body = settings.body;
  if (body.mass_model == BodyMassModel::FollowHierarchy) {
    const bool paper = settings.hierarchy == PikHierarchy::Paper;
    body.mass_model = paper ? BodyMassModel::Paper : BodyMassModel::FullBody;
    if (paper) {
      body.neck_lean = 1.0;
      body.clavicle_elevation_ratio = 0.0;
    }
  }
  // The paper's rigid 15-dof body for Table 1's hierarchy (its reproduction); ReachLab's the
  // layout set (BodyModelOptions::layout).
  if (settings.hierarchy == PikHierarchy::Paper) body.layout = BodyLayout::VirtualFoot;
  return body;
}

bool finiteGoal(const std::optional<Eigen::Vector3d>& goal) {
  return !goal || goal->allFinite();
}

}  // namespace

std::string_view hierarchyName(PikHierarchy hierarchy) {
  return enumName(hierarchy, kPikHierarchyNames);
}

BodyVector defaultJointWeights(BodyLayout layout) {
  BodyVector w = BodyVector::Ones();
  w.segment<5>(dofIndex(BodyDof::BackFlexion)).setConstant(0.1);
  if (layout == BodyLayout::Pelvis) w[dofIndex(BodyDof::PelvisHeight)] = 1.0;
  return w;
}

PikSolver::PikSolver(const Skeleton& skeleton, const PikSettings& settings)
    : m_settings(settings), m_model(skeleton, resolvedBody(settings)), m_ik(kBodyDofs) {
  if (settings.steps < 1 || settings.steps > kMaxPikSteps)
    throw std::invalid_argument("PikSettings: steps must be from 1 to " + std::to_string(kMaxPikSteps));
  if (settings.cold_start_steps < 1 || settings.cold_start_steps > kMaxPikColdStartSteps)
    throw std::invalid_argument("PikSettings: cold_start_steps must be from 1 to " +
                                std::to_string(kMaxPikColdStartSteps));
  if (!(settings.tolerance >= 0.0)) throw std::invalid_argument("PikSettings: tolerance must be >= 0 metres");
  if (!(settings.stall_threshold >= 0.0))
    throw std::invalid_argument("PikSettings: stall_threshold must be >= 0");
  if (!(settings.rest_gain >= 0.0 && settings.rest_gain <= 1.0))
    throw std::invalid_argument("PikSettings: rest_gain must lie in [0, 1]");
  if (!(settings.rank_tolerance > 0.0 && settings.rank_tolerance < 1.0))
    throw std::invalid_argument("PikSettings: rank_tolerance must lie in (0, 1)");
  const PikObserverSettings& obs = settings.observer;
  if (!(obs.extension_threshold >= 0.0 && obs.direction_threshold >= 0.0 &&
        std::isfinite(obs.flexion_increment)))
    throw std::invalid_argument("PikSettings: observer thresholds must be >= 0 and the increment finite");
  checkTask(settings.com, "com");
  checkTask(settings.wrist, "wrist");
  checkTask(settings.shoulder, "shoulder");

  if (!(settings.balance_lateral_tolerance >= 0.0 && settings.balance_lateral_tolerance <= 0.2))
    throw std::invalid_argument("PikSettings: balance_lateral_tolerance must lie in [0, 0.2] metres");
  if (!(settings.head_height_noise >= 0.0 && settings.head_height_noise <= 0.2))
    throw std::invalid_argument("PikSettings: head_height_noise must lie in [0, 0.2] metres");
  if (!(settings.backtrack_increase >= 0.0))
    throw std::invalid_argument("PikSettings: backtrack_increase must be >= 0");
  if (!(settings.max_joint_step > 0.0))
    throw std::invalid_argument("PikSettings: max_joint_step must be positive (radians)");
  if (!(settings.max_optimisation_norm >= 0.0))
    throw std::invalid_argument("PikSettings: max_optimisation_norm must be >= 0 radians");
  for (const auto& [name, weights] : {std::pair{"joint_weights", &settings.joint_weights},
                                      std::pair{"pelvis_joint_weights", &settings.pelvis_joint_weights}})
    if (!weights->allFinite() || (weights->array() <= 0.0).any())
      throw std::invalid_argument(std::string("PikSettings: ") + name + " must all be positive and finite");
  const BalanceTargetSettings& target = settings.balance_target;
  if (!(target.cog_weight.array() >= 0.0).all() || !(target.cog_weight.array() <= 1.0).all() ||
      !(target.margin >= 0.0 && target.margin <= 0.1) ||
      !(target.head_lead_gain >= 0.0 && target.head_lead_gain <= 2.0) ||
      !(target.head_lead_leak >= 0.0 && target.head_lead_leak <= 1.0) ||
      !(target.pelvis_weight >= 0.0 && target.pelvis_weight <= 1.0))
    throw std::invalid_argument(
        "PikSettings: balance_target.cog_weight must lie in [0, 1] per axis, margin in [0, 0.1] metres, "
        "head_lead_gain in [0, 2], head_lead_leak and pelvis_weight in [0, 1]");
  m_ik.setLimits(m_model.limits().lower, m_model.limits().upper);
  m_ik.setWeights(pelvisBody() ? settings.pelvis_joint_weights : settings.joint_weights);
  m_ik.setRankTolerance(settings.rank_tolerance);
  m_com_task = m_ik.addTask(detail::taskConfig(kComLevel, 2, settings.com));
  if (pelvisBody()) {
    checkTask(settings.leg, "leg");
    for (int s = 0; s < 2; ++s) m_leg_task[s] = m_ik.addTask(detail::taskConfig(kComLevel, 1, settings.leg));
  }
  for (int s = 0; s < 2; ++s)
    m_wrist_task[s] = m_ik.addTask(detail::taskConfig(kWristLevel, 3, settings.wrist));
  const bool reachlab = settings.hierarchy == PikHierarchy::ReachLab;
  if (settings.hierarchy != PikHierarchy::Paper && !reachlab)
    throw std::invalid_argument("PikSettings: hierarchy must be paper or reachlab");
  const int kShoulderLevel = shoulderLevel(settings.hierarchy);
  if (reachlab) {
    checkTask(settings.head, "head");
    const PikFacingSettings& f = settings.facing;
    if (!(f.min_forward >= 0.0 && f.full_forward > f.min_forward && std::isfinite(f.full_forward)))
      throw std::invalid_argument("PikSettings: facing needs 0 <= min_forward < full_forward (metres)");
    if (!(f.min_separation > 0.0 && std::isfinite(f.min_separation)))
      throw std::invalid_argument("PikSettings: facing.min_separation must be positive (metres)");
    if (!(f.damping > 0.0 && std::isfinite(f.damping) && f.max_error > 0.0))
      throw std::invalid_argument(
          "PikSettings: facing.damping and facing.max_error must be positive (radians)");
    if (!(f.symmetry_scale >= 0.0 && std::isfinite(f.symmetry_scale)))
      throw std::invalid_argument("PikSettings: facing.symmetry_scale must be >= 0 metres (0: off)");
    // The head's horizontal position only: it tells the trunk's lean. Its height mostly tells
    // how far the real neck bent, which the rigid model head cannot copy; with all 3 rows the
    // trunk was driven into S-curves against its limits (back one way, thorax the other) to
    // lower the head, worse shoulders and elbows and 4–8x more clamped joints per step.
    // On legs (the Pelvis body) its height too: a lower head is a knee bend, and the head
    // shares the wrists' level. Below them, a wrist goal the clicked arm cannot quite reach
    // (a few millimetres of click error in its length) folded the legged body to bring the
    // shoulder down: the model head 0.3-0.7 m low in bend-low-shelf's bow (seed 2). Beside
    // them the two observations share the miss. Chosen on the tuning subset: mean of the nine
    // columns, seeds 1 / 2 / 3, 26.7 / 21.1 / 26.2 mm below the wrists, 25.2 / 21.0 / 25.6 beside.
    const int head_level = pelvisBody() ? kWristLevel : kTrunkLevel;
    m_head_task = m_ik.addTask(detail::taskConfig(head_level, pelvisBody() ? 3 : 2, settings.head));
    m_facing_task = m_ik.addTask(detail::taskConfig(kTrunkLevel, 1, {f.damping, f.max_error}));
    m_ik.jacobian(m_facing_task).setZero();
  }
  for (int s = 0; s < 2; ++s)
    m_shoulder_task[s] = m_ik.addTask(detail::taskConfig(kShoulderLevel, 3, settings.shoulder));
  // The reach beyond the arm (wrist_within_reach): the shoulder is drawn toward a wrist goal out
  // of the arm's reach on the trunk level, in the null space of balance, the wrists and the head.
  if (reachlab && pelvisBody() && settings.wrist_within_reach)
    for (int s = 0; s < 2; ++s)
      m_reach_task[s] = m_ik.addTask(detail::taskConfig(kTrunkLevel, 3, settings.wrist));
  for (const PikExtraTask& extra : settings.extra_tasks) {
    if (extra.joint == Joint::WristLeft || extra.joint == Joint::WristRight || extra.joint == Joint::Foot ||
        isLegJoint(extra.joint))
      throw std::invalid_argument("PikSettings: extra task on " + std::string(jointName(extra.joint)) +
                                  " is not allowed (wrists are tasks already; the foot cannot move; the legs "
                                  "follow the pelvis and the feet in closed form)");
    if (extra.level < 0 || extra.level >= kMaxPriorityLevels)
      throw std::invalid_argument("PikSettings: extra task level must lie in 0.." +
                                  std::to_string(kMaxPriorityLevels - 1));
    checkTask(extra.task, "extra_tasks[].task");
    PikExtraTask mapped = extra;
    mapped.level = solverLevel(settings.hierarchy, extra.level);
    m_extra.push_back({mapped, m_ik.addTask(detail::taskConfig(mapped.level, 3, extra.task)), -1});
  }
  if (settings.elbow_goals) {
    if (settings.elbow_level < 0 || settings.elbow_level >= kMaxPriorityLevels)
      throw std::invalid_argument("PikSettings: elbow_level must lie in 0.." +
                                  std::to_string(kMaxPriorityLevels - 1));
    checkTask(settings.elbow, "elbow");
    if (!(settings.elbow_tolerance >= 0.0))
      throw std::invalid_argument("PikSettings: elbow_tolerance must be >= 0 metres");
    for (int s = 0; s < 2; ++s) {
      PikExtraTask task;
      task.joint = elbowOf(static_cast<Side>(s));
      task.level = solverLevel(settings.hierarchy, settings.elbow_level);  // paper numbering, as extras
      task.task = settings.elbow;
      task.counts_for_convergence = false;
      m_extra.push_back({task, m_ik.addTask(detail::taskConfig(task.level, 3, task.task)), s});
    }
  }
  m_level_slot.fill(-1);
  auto use = [&](int level) { m_level_slot[level] = 0; };
  use(kComLevel), use(kWristLevel), use(kShoulderLevel);
  if (reachlab) use(kTrunkLevel);
  for (const ExtraTaskState& extra : m_extra) use(extra.config.level);
  for (int level = 0; level < kMaxIkLevels; ++level)
    if (m_level_slot[level] == 0) m_level_slot[level] = m_level_count++;
  if (m_level_count > kMaxPriorityLevels)  // SolverStats reports at most that many levels
    throw std::invalid_argument("PikSettings: the tasks use " + std::to_string(m_level_count) +
                                " priority levels, at most " + std::to_string(kMaxPriorityLevels) +
                                " are supported");
  m_delta.setZero();
  m_jacobian.setZero();
  reset();
}

void PikSolver::reset() {
  m_feet = FeetState::standing(m_model.skeleton());
  m_support_valid = false;
  m_rest_ankles_xy = 0.5 * (m_feet.ankle_W[0] + m_feet.ankle_W[1]).head<2>();
  m_balance_target = m_model.restComXY();
  m_target_follows_cog = false;
  m_head_lead = ForwardLead{};
  m_com_over_pelvis.reset();
  m_kin.ankle_goal_W = m_feet.ankle_W;
  m_kin.pelvis_yaw = 0.0;
  turnShoulderTargets();
  forwardKinematics(m_model, m_model.restAngles(), m_kin);
  m_rest_ankles_z = 0.5 * (m_feet.ankle_W[0].z() + m_feet.ankle_W[1].z());
  m_standing_head_z = m_kin.position(Joint::Head).z();
  fillPosture(m_model, m_kin, m_posture);
  m_posture.stats = SolverStats{};
  m_posture.stats.level_count = m_level_count;
  m_observer_fired = {false, false};
  m_cold = true;
}

bool PikSolver::setJointAngles(const BodyVector& q) {
  if (!q.allFinite()) return false;
  const BodyVector clamped = q.cwiseMax(m_model.limits().lower).cwiseMin(m_model.limits().upper);
  forwardKinematics(m_model, clamped, m_kin);
  fillPosture(m_model, m_kin, m_posture);
  m_cold = false;  // the caller gave the posture to track from
  return true;
}

// An error that counts for convergence: in the stall test's sum, the counted sum and the worst.
void PikSolver::countConverging(double norm, double& sum) {
  sum += norm;
  m_counted_sum += norm;
  m_worst_counted = std::max(m_worst_counted, norm);
}

double PikSolver::computeErrors(const EffectorGoals& goals) {
  double sum = 0.0;
  m_worst_counted = 0.0;
  m_counted_sum = 0.0;
  auto& com = m_ik.error(m_com_task);
  com = balanceError();
  countConverging(com.norm(), sum);
  armErrors(goals, sum);
  headError(goals, sum);
  legErrors(sum);
  facingError(goals, sum);
  extraTaskErrors(goals, sum);
  return sum;
}

void PikSolver::armErrors(const EffectorGoals& goals, double& sum) {
  const std::array<const std::optional<Eigen::Vector3d>*, 2> wrist_goal = {&goals.wrist_left_W,
                                                                           &goals.wrist_right_W};
  for (int s = 0; s < 2; ++s) {
    const Side side = static_cast<Side>(s);
    m_ik.setActive(m_wrist_task[s], wrist_goal[s]->has_value());
    std::optional<Eigen::Vector3d> target;
    if (*wrist_goal[s]) {
      auto& e = m_ik.error(m_wrist_task[s]);
      target = wristTarget(side, **wrist_goal[s]);
      e = *target - m_kin.position(wristOf(side));
      countConverging(e.norm(), sum);
    }
    reachError(s, *wrist_goal[s], target, sum);
    auto& e = m_ik.error(m_shoulder_task[s]);
    // The shoulder's place on the thorax (without the clavicle's lift): the attraction holds
    // the trunk, and must not fight the shoulder girdle's rhythm as the arm rises. On legs the
    // place is over the pelvis where it stands now (turned with it): a weight shift or a step
    // carries the upright trunk along.
    e = shoulderTarget(side) - (m_kin.position(shoulderOf(side)) - m_kin.clavicle_lift[s]);
    sum += e.norm();  // in the stall test, not in convergence: shoulders yield to the wrists
  }
}

void PikSolver::headError(const EffectorGoals& goals, double& sum) {
  if (m_head_task < 0) return;
  m_ik.setActive(m_head_task, goals.head_W.has_value());
  if (!goals.head_W) return;
  auto& e = m_ik.error(m_head_task);
  Eigen::Vector3d miss = *goals.head_W - m_kin.position(Joint::Head);
  if (pelvisBody()) miss.z() = headHeightGoal(goals.head_W->z()) - m_kin.position(Joint::Head).z();
  e = miss.head(e.size());
  sum += e.norm();  // in the stall test only: the rigid model head cannot always reach it
  // On legs the head's height is the knee bend's only evidence: the early stop waits for it
  // (the budget still bounds a head out of the legs' reach).
  if (pelvisBody()) countConverging(std::abs(miss.z()), sum);
}

void PikSolver::extraTaskErrors(const EffectorGoals& goals, double& sum) {
  m_elbow_pending = false;
  for (const ExtraTaskState& extra : m_extra) {
    if (extra.elbow_side >= 0) {
      const std::optional<ElbowGoal>& goal = extra.elbow_side == 0 ? goals.elbow_left : goals.elbow_right;
      m_ik.setActive(extra.id, goal.has_value());
      if (!goal) continue;
      auto& e = m_ik.error(extra.id);
      e = goal->p_W - m_kin.position(extra.config.joint);
      const double norm = e.norm();
      sum += norm;
      if (norm > m_settings.elbow_tolerance) m_elbow_pending = true;
      e *= goal->confidence;
      continue;
    }
    const bool from_vision = extra.config.joint == Joint::Head;
    const bool active = !from_vision || goals.head_W.has_value();
    m_ik.setActive(extra.id, active);
    if (!active) continue;
    const Eigen::Vector3d goal = from_vision ? *goals.head_W : m_model.skeleton().rest(extra.config.joint);
    auto& e = m_ik.error(extra.id);
    e = goal - m_kin.position(extra.config.joint);
    if (extra.config.counts_for_convergence)
      countConverging(e.norm(), sum);
    else
      sum += e.norm();
  }
}

Eigen::Vector2d PikSolver::balanceError() const {
  // The lateral tolerance stands in for the stance's width while the target is a fixed point
  // (the calibration CoM). A target that follows the measured CoG sideways is the person's own
  // CoM: the tolerance would only make the model's CoM stop short of it (weight-shift-knee-bend,
  // true goals: the CoM 40 mm short over the stance leg in every frame of the shift).
  const double lateral_tolerance = m_target_follows_cog ? 0.0 : m_settings.balance_lateral_tolerance;
  return ik::balanceError(m_model, m_kin, m_balance_target, lateral_tolerance);
}

void PikSolver::balanceJacobian() {
  // The CoM's trunk columns only: why the arms are left out is in balance.h (with the arms,
  // elbows were 118 mm from truth on arm-flex instead of 29).
  m_ik.jacobian(m_com_task) = ik::balanceJacobian(m_model, m_kin, m_jacobian);
}

void PikSolver::computeJacobians() {
  balanceJacobian();
  for (int s = 0; s < 2; ++s) {
    const Side side = static_cast<Side>(s);
    if (m_ik.active(m_wrist_task[s])) {
      // The wrist task steers the arm as if the shoulder were fixed; the clavicle's lift is in
      // the kinematics and the next step takes it up. Its columns are small (~0.1 of the
      // shoulder's lever, along the arm at full stretch): with them an unreachable goal drove
      // the arm's elevation in 0.35 rad two-cycles to gain millimetres of shoulder lift.
      pointJacobian(m_model, m_kin, wristOf(side), m_jacobian, ClavicleColumns::WithoutClavicle);
      m_ik.jacobian(m_wrist_task[s]) = m_jacobian;
    }
    // The shoulder's place on the thorax (see computeErrors): the trunk dofs only. On legs its
    // target moves with the pelvis' translation, so those columns cancel.
    pointJacobian(m_model, m_kin, shoulderOf(side), m_jacobian, ClavicleColumns::WithoutClavicle);
    // The reach beyond the arm moves the same point, with every column.
    if (m_reach_task[s] >= 0 && m_ik.active(m_reach_task[s])) m_ik.jacobian(m_reach_task[s]) = m_jacobian;
    if (pelvisBody())
      for (int d : {0, 1, 5}) m_jacobian.col(d).setZero();
    m_ik.jacobian(m_shoulder_task[s]) = m_jacobian;
  }
  if (m_head_task >= 0 && m_ik.active(m_head_task)) {
    pointJacobian(m_model, m_kin, Joint::Head, m_jacobian);
    auto& J = m_ik.jacobian(m_head_task);
    J = m_jacobian.topRows(J.rows());
  }
  if (pelvisBody()) legRows();
  if (m_facing_task >= 0 && m_ik.active(m_facing_task)) {
    // d heading / dθ of the thorax's forward axis f: each trunk dof turns f at a_d × f, and the
    // heading atan2(f_y, f_x) changes by (f_x ḟ_y − f_y ḟ_x) / (f_x² + f_y²). Exact for any
    // lean; the twist dof dominates, the foot and back add what their lean does to the yaw.
    const Eigen::Vector3d f = m_kin.R_W[index(Joint::Thorax)].col(0);
    const double horizontal2 = std::max(f.head<2>().squaredNorm(), 1e-6);
    auto& J = m_ik.jacobian(m_facing_task);
    if (pelvisBody()) {
      J.row(0).head<kTrunkDofs>().setZero();
      for (int k = 0; k < kPelvisStages; ++k) {  // each stage turns f by factor × axis
        const PelvisStage& stage = m_model.pelvisStage(k);
        const Eigen::Vector3d fdot = stage.factor * m_kin.stage_axis_W[k].cross(f);
        J(0, stage.dof) += (f.x() * fdot.y() - f.y() * fdot.x()) / horizontal2;
      }
    } else {
      for (int d = 0; d <= dofIndex(BodyDof::ThoraxTwist); ++d) {
        const Eigen::Vector3d fdot = m_kin.axis_W[d].cross(f);
        J(0, d) = (f.x() * fdot.y() - f.y() * fdot.x()) / horizontal2;
      }
    }
  }
  for (const ExtraTaskState& extra : m_extra) {
    if (!m_ik.active(extra.id)) continue;
    pointJacobian(m_model, m_kin, extra.config.joint, m_jacobian);
    m_ik.jacobian(extra.id) = m_jacobian;
  }
}

void PikSolver::computeOptimisation(const EffectorGoals& goals) {
  auto& z = m_ik.optimisation();
  z = -m_settings.rest_gain * (m_kin.q - m_model.restAngles());
  if (pelvisBody()) attractPelvisOverFeet();
  const double norm = z.norm();
  if (norm > m_settings.max_optimisation_norm) z *= m_settings.max_optimisation_norm / norm;
  const PikObserverSettings& obs = m_settings.observer;
  const std::array<const std::optional<Eigen::Vector3d>*, 2> wrist_goal = {&goals.wrist_left_W,
                                                                           &goals.wrist_right_W};
  for (int s = 0; s < 2; ++s) {
    const Side side = static_cast<Side>(s);
    m_observer_fired[s] = false;
    if (!obs.enabled || !*wrist_goal[s]) continue;
    const int elbow = dofIndex(elbowFlexionOf(side));
    if (m_kin.q[elbow] > obs.extension_threshold) continue;
    const Eigen::Vector3d& shoulder = m_kin.position(shoulderOf(side));
    const Eigen::Vector3d to_goal = **wrist_goal[s] - shoulder;
    const Eigen::Vector3d to_wrist = m_kin.position(wristOf(side)) - shoulder;
    const double angle = std::atan2(to_goal.cross(to_wrist).norm(), to_goal.dot(to_wrist));
    // Closer than the arm by more than the tolerance: a goal at arm's length needs no flexion.
    if (angle < obs.direction_threshold && to_goal.norm() < m_model.armLength(side) - m_settings.tolerance) {
      z[elbow] = obs.flexion_increment;
      m_observer_fired[s] = true;
    }
  }
}

bool PikSolver::correctBalance() {
  const double threshold = m_settings.balance_correction_threshold;
  bool moved = false;
  if (!(threshold > 0.0)) return moved;
  for (int pass = 0; pass < 2; ++pass) {
    auto& e = m_ik.error(m_com_task);
    e = balanceError();
    if (e.norm() <= threshold) return moved;
    balanceJacobian();
    if (pelvisBody()) legRows();
    m_ik.stepLevels(m_kin.q, m_delta, kComLevel);
    if (holdLegInRange()) m_ik.stepLevels(m_kin.q, m_delta, kComLevel);
    const BodyVector next =
        (m_kin.q + m_delta).cwiseMax(m_model.limits().lower).cwiseMin(m_model.limits().upper);
    if (!next.allFinite()) return moved;
    forwardKinematics(m_model, next, m_kin);
    moved = true;
  }
  return moved;
}

void PikSolver::writeStats(SolveStatus status, int iterations, double elapsed_us) {
  SolverStats& stats = m_posture.stats;
  stats.status = status;
  stats.iterations = iterations;
  stats.level_count = m_level_count;
  stats.level_residual.fill(0.0);
  for (int t = 0; t < m_ik.taskCount(); ++t) {
    if (!m_ik.active(t)) continue;
    const int slot = m_level_slot[m_ik.taskConfig(t).level];
    const double n = m_ik.error(t).norm();
    stats.level_residual[slot] = std::sqrt(stats.level_residual[slot] * stats.level_residual[slot] + n * n);
  }
  stats.clamped_joints = iterations > 0 ? m_step_report.clamped_count : 0;
  stats.observer_fired = m_observer_fired;
  stats.swivel_angle = {0.0, 0.0};
  stats.solve_time_us = elapsed_us;
}

const Posture& PikSolver::solve(const EffectorGoals& goals) {
  return solve(goals, m_cold ? std::max(m_settings.steps, m_settings.cold_start_steps) : m_settings.steps);
}

const Posture& PikSolver::solve(const EffectorGoals& goals, int max_steps) {
  const auto start = std::chrono::steady_clock::now();
  auto elapsed = [&] {
    return std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - start).count();
  };
  if (!finiteGoal(goals.head_W) || !finiteGoal(goals.wrist_left_W) || !finiteGoal(goals.wrist_right_W) ||
      !finiteGoal(goals.cog_W) || !finiteGoal(goals.pelvis_W) || !validElbowGoal(goals.elbow_left) ||
      !validElbowGoal(goals.elbow_right) || !validFootGoal(goals.foot_left) ||
      !validFootGoal(goals.foot_right)) {
    m_posture.stats.status = SolveStatus::InvalidInput;
    m_posture.stats.iterations = 0;
    m_posture.stats.solve_time_us = elapsed();
    return m_posture;
  }
  m_observer_fired = {false, false};
  standOnFeet(goals);
  double sum = computeErrors(goals);
  SolveStatus status = SolveStatus::MaxSteps;
  int iterations = 0;
  if (m_worst_counted <= m_settings.tolerance && !m_elbow_pending) status = SolveStatus::Converged;
  // Whole-body masses: balance is corrected before each step, not after it. The step leaves
  // the arms' share of the CoM to the corrector (balanceJacobian), and a correction after the
  // last step moved the trunk, and with it both wrists, off their goals (1.3 mm RMS on the
  // box with true goals; 0.9 mm this way). The last step's arm motion is corrected next frame.
  // The paper's massless arms keep the correction after the step, as before.
  const bool balance_first = m_model.massModel() == BodyMassModel::FullBody;
  while (status != SolveStatus::Converged && iterations < max_steps) {
    // The errors are those of m_kin already unless the corrector moved the body (computeErrors
    // is a function of the kinematics and the goals: not computing them again changes nothing).
    if (balance_first && correctBalance()) sum = computeErrors(goals);
    computeJacobians();
    computeOptimisation(goals);
    m_step_report = m_ik.step(m_kin.q, m_delta);
    if (holdLegInRange()) m_step_report = m_ik.step(m_kin.q, m_delta);
    const double largest = m_delta.cwiseAbs().maxCoeff();
    if (largest > m_settings.max_joint_step) m_delta *= m_settings.max_joint_step / largest;
    // Clamped joints are meant to land exactly on their limit; the cut removes rounding.
    const BodyVector next =
        (m_kin.q + m_delta).cwiseMax(m_model.limits().lower).cwiseMin(m_model.limits().upper);
    if (!next.allFinite()) {  // cannot happen with positive damping; never let it through
      status = SolveStatus::Singular;
      sum = computeErrors(goals);
      break;
    }
    const BodyVector start = m_kin.q;
    const double previous = sum;
    const double previous_counted = m_counted_sum;
    forwardKinematics(m_model, next, m_kin);
    sum = computeErrors(goals);
    for (int halving = 0;
         halving < 3 && m_counted_sum > previous_counted * (1.0 + m_settings.backtrack_increase) + 1e-9;
         ++halving) {
      m_delta *= 0.5;  // θ + Δθ/2 stays inside the (convex) joint box
      forwardKinematics(m_model, start + m_delta, m_kin);
      sum = computeErrors(goals);
    }
    if (!balance_first && correctBalance()) sum = computeErrors(goals);
    ++iterations;
    if (m_worst_counted <= m_settings.tolerance && !m_elbow_pending) {
      status = SolveStatus::Converged;
    } else if (std::abs(previous - sum) < m_settings.stall_threshold) {
      break;  // the error sum reached a constant value
    }
  }
  fillPosture(m_model, m_kin, m_posture);
  leadBalanceByTheHead(goals);
  status = reachBeyondTheArms(goals, status);
  m_cold = false;
  writeStats(status, iterations, elapsed());
  return m_posture;
}

}  // namespace reachlab::ik
