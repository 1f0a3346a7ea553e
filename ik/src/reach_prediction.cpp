// The prediction hierarchy on PrioritizedIk (see reach_prediction.h). Obstacle clearance is an
// inequality: each step is first solved without it, and only the (part, obstacle) pairs that
// step would bring closer than the margin get a row (n · J_point Δθ = margin − d, n the
// obstacle's outward normal at the part's closest point), after which the step is solved again
// — an active set, like the joint-limit clamping loop. A row that merely froze every near pair
// would stop the arm sliding along a bench edge; a repulsion field would pull the wrist off its
// goal even when nothing is touched.
#include "reachlab/ik/reach_prediction.h"

#include "balance.h"
#include "pik_task_config.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace reachlab::ik {
namespace {

constexpr int kComLevel = 0, kObstacleLevel = 1, kWristLevel = 2;

BodyModelOptions fullBody(BodyModelOptions body) {
  if (body.mass_model == BodyMassModel::FollowHierarchy) body.mass_model = BodyMassModel::FullBody;
  return body;
}

// A sphere around each obstacle (box corners or mesh vertices), for the cheap test that skips
// the exact distance of a (part, obstacle) pair far apart.
template <typename Sphere>
std::vector<Sphere> boundsOf(const Scene& scene) {
  std::vector<Sphere> out;
  for (const Obstacle& o : scene.obstacles) {
    Sphere s;
    s.centre = o.position_W;
    if (o.shape == ObstacleShape::Mesh && o.mesh) {
      const Eigen::Matrix3d R = o.orientation_W.normalized().toRotationMatrix();
      for (const Eigen::Vector3d& v : o.mesh->vertices)
        s.radius = std::max(s.radius, (R * v).norm());  // about the frame origin
    } else {
      s.radius = 0.5 * o.size.norm();
    }
    out.push_back(s);
  }
  return out;
}

void checkPositive(double value, const char* name) {
  if (!(value > 0.0 && std::isfinite(value)))
    throw std::invalid_argument(std::string("ReachPredictionSettings: ") + name +
                                " must be positive and finite");
}

}  // namespace

Eigen::Vector3d ReachGrid::point(int i, int j, int k) const {
  Eigen::Vector3d p;
  const std::array<int, 3> ijk{i, j, k};
  for (int a = 0; a < 3; ++a)
    p[a] = counts[a] <= 1 ? 0.5 * (min_W[a] + max_W[a])
                          : min_W[a] + (max_W[a] - min_W[a]) * ijk[a] / static_cast<double>(counts[a] - 1);
  return p;
}

ReachGrid envelopeGridAround(const Skeleton& skeleton, int n) {
  if (n < 1)
    throw std::invalid_argument("envelope grid: at least 1 point per axis, got " + std::to_string(n));
  ReachGrid grid;
  const Eigen::Vector3d foot = skeleton.rest(Joint::Foot);
  grid.min_W = foot + Eigen::Vector3d(-0.6, -1.1, 0.1);
  grid.max_W = foot + Eigen::Vector3d(1.2, 1.1, 2.3);
  grid.counts = {n, n, n};
  return grid;
}

ReachPredictor::ReachPredictor(const Skeleton& skeleton, const Scene& scene,
                               const ReachPredictionSettings& settings)
    : m_settings(settings),
      m_skeleton(skeleton),
      m_model(skeleton, fullBody(settings.body)),
      m_world(scene),
      m_sizes(bodySizesFor(skeleton)),
      m_ik(kBodyDofs) {
  if (settings.max_steps < 1)
    throw std::invalid_argument("ReachPredictionSettings: max_steps must be at least 1");
  if (settings.progress_window < 1)
    throw std::invalid_argument("ReachPredictionSettings: progress_window must be at least 1");
  checkPositive(settings.tolerance, "tolerance");
  checkPositive(settings.obstacle_activation, "obstacle_activation");
  checkPositive(settings.max_joint_step, "max_joint_step");
  checkPositive(settings.balance_tolerance, "balance_tolerance");
  if (!(settings.obstacle_margin >= 0.0 && settings.obstacle_margin < settings.obstacle_activation))
    throw std::invalid_argument(
        "ReachPredictionSettings: obstacle_margin must lie in [0, obstacle_activation)");
  if (!(settings.rest_gain >= 0.0 && settings.rest_gain <= 1.0))
    throw std::invalid_argument("ReachPredictionSettings: rest_gain must lie in [0, 1]");
  m_ik.setLimits(m_model.limits().lower, m_model.limits().upper);
  m_ik.setWeights(settings.joint_weights);
  m_com_task = m_ik.addTask(detail::taskConfig(kComLevel, 2, settings.com));
  for (int& task : m_obstacle_task)
    task = m_ik.addTask(detail::taskConfig(kObstacleLevel, 1, settings.obstacle));
  m_wrist_task = m_ik.addTask(detail::taskConfig(kWristLevel, 3, settings.wrist));
  m_candidates.reserve(kBodyPartCount * m_world.obstacleCount());
  m_obstacle_bounds = boundsOf<Sphere>(scene);
  m_delta.setZero();
  m_jacobian.setZero();
  m_max_reach = chainLength();
}

ReachPredictor::~ReachPredictor() = default;

double ReachPredictor::chainLength() const {
  // The longest the chain foot → back → thorax → neck → shoulder → elbow → wrist can stretch,
  // plus the clavicle's lift: no wrist goes farther from the foot point.
  const Skeleton& s = m_skeleton;
  double longest = 0.0;
  for (Side side : {Side::Left, Side::Right}) {
    const int i = static_cast<int>(side);
    const double trunk = s.foot_to_back + s.back_to_thorax + s.thorax_to_neck +
                         (s.rest(shoulderOf(side)) - s.rest(Joint::Neck)).norm() + 0.05;
    longest = std::max(longest, trunk + s.upper_arm_length[i] + s.forearm_length[i]);
  }
  return longest;
}

double ReachPredictor::stepErrors(const Eigen::Vector3d& point_W, Side hand) {
  auto& com = m_ik.error(m_com_task);
  com = balanceError(m_model, m_kin, m_settings.balance_lateral_tolerance);
  auto& wrist = m_ik.error(m_wrist_task);
  wrist = point_W - m_kin.position(wristOf(hand));
  return com.norm() + wrist.norm();
}

void ReachPredictor::stepJacobians(Side hand) {
  m_ik.jacobian(m_com_task) = balanceJacobian(m_model, m_kin, m_jacobian);
  pointJacobian(m_model, m_kin, wristOf(hand), m_jacobian, ClavicleColumns::WithoutClavicle);
  m_ik.jacobian(m_wrist_task) = m_jacobian;
}

Eigen::Matrix<double, 3, kBodyDofs> ReachPredictor::partPointJacobian(BodyPart part, double t) {
  auto J = [&](Joint joint) {
    pointJacobian(m_model, m_kin, joint, m_jacobian);
    return PointJacobian(m_jacobian);
  };
  auto segment = [&](Joint a, Joint b) { return PointJacobian((1.0 - t) * J(a) + t * J(b)); };
  switch (part) {
    case BodyPart::Head:
      return J(Joint::Head);
    case BodyPart::Trunk:
      return segment(Joint::Back, Joint::Neck);
    case BodyPart::Shoulders:
      return segment(Joint::ShoulderLeft, Joint::ShoulderRight);
    case BodyPart::Pelvis:
      return segment(Joint::HipLeft, Joint::HipRight);
    case BodyPart::ThighLeft:
    case BodyPart::ThighRight:  // the knee taken as fixed: the legs follow closed-form chains
      return PointJacobian((1.0 - t) * J(part == BodyPart::ThighLeft ? Joint::HipLeft : Joint::HipRight));
    case BodyPart::ShankLeft:
    case BodyPart::ShankRight:
      return PointJacobian::Zero();
    case BodyPart::UpperArmLeft:
      return segment(Joint::ShoulderLeft, Joint::ElbowLeft);
    case BodyPart::UpperArmRight:
      return segment(Joint::ShoulderRight, Joint::ElbowRight);
    case BodyPart::ForearmLeft:
      return segment(Joint::ElbowLeft, Joint::WristLeft);
    case BodyPart::ForearmRight:
      return segment(Joint::ElbowRight, Joint::WristRight);
    case BodyPart::HandLeft:
    case BodyPart::HandRight: {
      // The hand runs past the wrist along the forearm: tip = w + k (w − e), k = hand / forearm.
      const Side side = part == BodyPart::HandLeft ? Side::Left : Side::Right;
      const double k = m_sizes.hand_length / m_skeleton.forearm_length[static_cast<int>(side)];
      const PointJacobian Jw = J(wristOf(side));
      return PointJacobian(Jw + t * k * (Jw - J(elbowOf(side))));
    }
  }
  return PointJacobian::Zero();
}

bool ReachPredictor::mayBeNear(const Capsule& capsule, std::size_t o) const {
  const Sphere& bound = m_obstacle_bounds[o];
  const Eigen::Vector3d mid = 0.5 * (capsule.a + capsule.b);
  const double reach = 0.5 * (capsule.b - capsule.a).norm() + capsule.radius;
  return (mid - bound.centre).norm() - reach - bound.radius < m_settings.obstacle_activation;
}

void ReachPredictor::findObstacleCandidates() {
  m_candidates.clear();
  const BodyGeometry body = bodyGeometryOf(m_kin.p_W, m_sizes);
  constexpr double kStep = 1e-5;  // metres: finite-difference step of the normal
  for (std::size_t o = 0; o < m_world.obstacleCount(); ++o)
    for (std::size_t p = 0; p < kBodyPartCount; ++p) {
      const Capsule& capsule = body.parts[p];
      if (!mayBeNear(capsule, o)) continue;
      double t = 0.0;
      const double d = m_world.signedDistance(capsule, o, t);
      if (!(d < m_settings.obstacle_activation)) continue;
      // The outward normal: how the distance changes when the whole part moves (exact for a
      // rigid translation, the closest point staying at t).
      Eigen::Vector3d n;
      for (int a = 0; a < 3; ++a) {
        Capsule moved = capsule;
        moved.a[a] += kStep;
        moved.b[a] += kStep;
        n[a] = (m_world.signedDistance(moved, o) - d) / kStep;
      }
      if (!(n.norm() > 1e-6)) continue;
      Candidate c;
      c.part = static_cast<int>(p);
      c.obstacle = static_cast<int>(o);
      c.distance = d;
      c.row = n.normalized().transpose() * partPointJacobian(static_cast<BodyPart>(p), t);
      m_candidates.push_back(c);
    }
}

bool ReachPredictor::clearOfObstacles() const {
  // Pairs that are not candidates are at least the activation distance apart.
  return std::all_of(m_candidates.begin(), m_candidates.end(),
                     [](const Candidate& c) { return c.distance >= 0.0; });
}

int ReachPredictor::activateViolated(const BodyVector& delta) {
  int used = 0;
  for (int task : m_obstacle_task) used += m_ik.active(task) ? 1 : 0;
  int added = 0;
  for (Candidate& c : m_candidates) {
    if (c.part < 0) continue;  // already a row
    const double predicted = c.distance + c.row.dot(delta);
    if (!(predicted < m_settings.obstacle_margin)) continue;
    if (used >= static_cast<int>(m_obstacle_task.size())) break;
    const int task = m_obstacle_task[static_cast<std::size_t>(used++)];
    m_ik.setActive(task, true);
    m_ik.jacobian(task) = c.row;
    m_ik.error(task)[0] = m_settings.obstacle_margin - c.distance;
    c.part = -1;
    ++added;
  }
  return added;
}

void ReachPredictor::solve(const Eigen::Vector3d& point_W, Side hand, ReachPrediction& out) {
  double sum = stepErrors(point_W, hand);
  // The best collision-free posture of a blocked reach: the chattering steps against an
  // obstacle edge can end farther from the goal than they came.
  double best = std::numeric_limits<double>::infinity(), best_before_window = sum;
  BodyVector best_q = m_kin.q;
  int iterations = 0;
  while (iterations < m_settings.max_steps) {
    // Once the wrist is on its point the steps go on in its null space until the rest
    // attraction has settled the posture: the first steps from the hanging arm also lean the
    // trunk, which an early stop at the goal would keep (25° on the workbench's easy button).
    const bool met = m_ik.error(m_wrist_task).norm() <= m_settings.tolerance &&
                     m_ik.error(m_com_task).norm() <= m_settings.tolerance;
    stepJacobians(hand);
    auto& z = m_ik.optimisation();
    z = -m_settings.rest_gain * (m_kin.q - m_model.restAngles());
    const double norm = z.norm();
    if (norm > m_settings.max_optimisation_norm) z *= m_settings.max_optimisation_norm / norm;
    findObstacleCandidates();
    if (sum < best && clearOfObstacles()) {
      best = sum;
      best_q = m_kin.q;
    }
    for (int task : m_obstacle_task) m_ik.setActive(task, false);
    m_ik.step(m_kin.q, m_delta);
    for (int pass = 0; pass < 2 && activateViolated(m_delta) > 0; ++pass) m_ik.step(m_kin.q, m_delta);
    const double largest = m_delta.cwiseAbs().maxCoeff();
    if (met && largest < m_settings.settle_step) break;
    if (largest > m_settings.max_joint_step) m_delta *= m_settings.max_joint_step / largest;
    const BodyVector next =
        (m_kin.q + m_delta).cwiseMax(m_model.limits().lower).cwiseMin(m_model.limits().upper);
    if (!next.allFinite()) break;
    forwardKinematics(m_model, next, m_kin);
    const double previous = sum;
    sum = stepErrors(point_W, hand);
    ++iterations;
    if (met) continue;
    if (std::abs(previous - sum) < m_settings.stall) break;
    if (iterations % m_settings.progress_window == 0) {
      if (best_before_window - best < m_settings.progress) break;
      best_before_window = best;
    }
  }
  if (sum > best) forwardKinematics(m_model, best_q, m_kin);
  out.iterations = iterations;
}

void ReachPredictor::finish(const Eigen::Vector3d& point_W, Side hand, double radius, ReachPrediction& out) {
  out.hand = hand;
  out.residual = (m_kin.position(wristOf(hand)) - point_W).norm();
  m_world.query(bodyGeometryOf(m_kin.p_W, m_sizes), m_report);
  out.collision_free = !m_report.colliding();
  out.clearance = m_report.min_distance;
  stepErrors(point_W, hand);
  out.balance_error = m_ik.error(m_com_task).norm();
  out.balanced = out.balance_error <= m_settings.balance_tolerance;
  out.reachable =
      out.balanced && out.collision_free && out.residual <= radius + m_settings.reach.target_tolerance;
  fillPosture(m_model, m_kin, out.posture);
  out.posture.stats = SolverStats{};
  out.posture.stats.status =
      out.residual <= m_settings.tolerance ? SolveStatus::Converged : SolveStatus::MaxSteps;
  out.posture.stats.iterations = out.iterations;
  // The goals the prediction observes: only the reaching wrist, exactly.
  EffectorGoals goals;
  (hand == Side::Left ? goals.wrist_left_W : goals.wrist_right_W) = point_W;
  const PostureAngles angles = postureAngles(out.posture, m_skeleton, &goals);
  out.rula = assessRula(angles, m_settings.rula);
  out.iso = assessIso11226(angles, m_settings.iso);
}

ReachPrediction ReachPredictor::predict(const Eigen::Vector3d& point_W, Side hand, double radius, bool warm) {
  const auto start = std::chrono::steady_clock::now();
  ReachPrediction out;
  if (!point_W.allFinite()) {
    out.hand = hand;
    out.residual = std::numeric_limits<double>::infinity();
    return out;
  }
  if (!warm) forwardKinematics(m_model, m_model.restAngles(), m_kin);
  solve(point_W, hand, out);
  finish(point_W, hand, radius, out);
  out.solve_time_us =
      std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - start).count();
  return out;
}

ReachPrediction ReachPredictor::predictTarget(const ProductTarget& target) {
  const Eigen::Vector3d left = Eigen::Vector3d::UnitZ().cross(m_model.forward());
  const bool on_left = (target.position_W - m_skeleton.rest(Joint::Neck)).dot(left) > 0.0;
  const Side first = on_left ? Side::Left : Side::Right;
  ReachPrediction best = predict(target.position_W, first, target.radius);
  if (best.reachable) return best;
  const ReachPrediction other =
      predict(target.position_W, first == Side::Left ? Side::Right : Side::Left, target.radius);
  const bool better =
      other.reachable || (other.collision_free == best.collision_free && other.residual < best.residual);
  return better ? other : best;
}

ReachGridResult ReachPredictor::predictGrid(const ReachGrid& grid, const ReachProgress& progress) {
  const auto start = std::chrono::steady_clock::now();
  ReachGridResult result;
  result.grid = grid;
  result.cells.resize(grid.size());
  double volume = 1.0;
  for (int a = 0; a < 3; ++a)
    volume *= grid.counts[a] > 1 ? (grid.max_W[a] - grid.min_W[a]) / (grid.counts[a] - 1) : 0.0;
  result.cell_volume_m3 = volume;
  bool warm = false;
  const int rows = grid.counts[1] * grid.counts[2];
  for (int row = 0; row < rows && !result.cancelled; ++row) {
    const int k = row / grid.counts[1], jj = row % grid.counts[1];
    // Serpentine: each point's neighbour in the walk is its neighbour in space.
    const int j = k % 2 == 0 ? jj : grid.counts[1] - 1 - jj;
    for (int ii = 0; ii < grid.counts[0]; ++ii) {
      const int i = row % 2 == 0 ? ii : grid.counts[0] - 1 - ii;
      solveCell(grid.point(i, j, k), warm,
                result.cells[static_cast<std::size_t>((k * grid.counts[1] + j) * grid.counts[0] + i)]);
    }
    if (progress && !progress(static_cast<double>(row + 1) / rows)) result.cancelled = row + 1 < rows;
  }
  for (const ReachGridCell& cell : result.cells) result.reachable_count += cell.reachable ? 1 : 0;
  result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return result;
}

void ReachPredictor::solveCell(const Eigen::Vector3d& point_W, bool& warm, ReachGridCell& cell) {
  const Eigen::Vector3d left = Eigen::Vector3d::UnitZ().cross(m_model.forward());
  cell.point_W = point_W;
  if ((point_W - m_skeleton.rest(Joint::Foot)).norm() > m_max_reach) {
    warm = false;
    return;
  }
  cell.solved = true;
  const Side first = (point_W - m_skeleton.rest(Joint::Neck)).dot(left) > 0.0 ? Side::Left : Side::Right;
  ReachPrediction p = predict(point_W, first, 0.0, warm);
  warm = p.reachable;  // the next point starts from this posture
  if (!p.reachable) {
    warm = false;  // the solver's state is now the other hand's
    const ReachPrediction q = predict(point_W, first == Side::Left ? Side::Right : Side::Left, 0.0, false);
    if (q.reachable || q.residual < p.residual) p = q;
  }
  cell.hand = p.hand;
  cell.reachable = p.reachable;
  cell.residual = p.residual;
  cell.rula_grand = p.reachable ? p.rula.grand : 0;
}

}  // namespace reachlab::ik
