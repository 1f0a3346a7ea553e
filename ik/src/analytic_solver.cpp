#include "reachlab/ik/analytic_solver.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "analytic_trunk_geometry.h"
#include "fast_atan2.h"
#include "reachlab/ik/legs.h"
#include "shoulder_girdle.h"

namespace reachlab::ik {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kTwoPi = 2.0 * kPi;
constexpr double kTiny = 1e-9;  // metres: below this a direction is undefined

// Needed entries of the shoulder rotation for the y-x-z Euler extraction.
enum Entry { k02 = 0, k22, k12, k10, k11, kEntries };
constexpr int kRow[kEntries] = {0, 2, 1, 1, 1};
constexpr int kCol[kEntries] = {2, 2, 2, 0, 1};

// To (−π, π] for arguments in [−3π, 3π]; selects, not branches (see fast_atan2.h).
double wrapAngle(double x) {
  x = x > kPi ? x - kTwoPi : x;
  return x <= -kPi ? x + kTwoPi : x;
}

bool finite(const std::optional<Eigen::Vector3d>& v) {
  return !v || v->allFinite();
}

// Mirror through the sagittal plane (y → −y): the right arm seen as a left arm.
Eigen::Matrix3d mirrored(const Eigen::Matrix3d& R) {
  Eigen::Matrix3d M = R;
  M.row(1) *= -1.0;
  M.col(1) *= -1.0;
  return M;
}

std::array<double, 3> eulerFromEntries(double r02, double r22, double r12, double r10, double r11) {
  return {detail::fastAtan2(r02, r22), detail::fastAtan2(-r12, std::sqrt(r02 * r02 + r22 * r22)),
          detail::fastAtan2(r10, r11)};
}

Eigen::Matrix3d rotationFromEuler(const std::array<double, 3>& e) {
  return (Eigen::AngleAxisd(e[0], Eigen::Vector3d::UnitY()) *
          Eigen::AngleAxisd(e[1], Eigen::Vector3d::UnitX()) *
          Eigen::AngleAxisd(e[2], Eigen::Vector3d::UnitZ()))
      .toRotationMatrix();
}

}  // namespace

// Everything about one arm and one goal that does not depend on the swivel angle: the swivel
// circle basis and, for each needed rotation entry, R(ψ) = K + cos ψ · P + sin ψ · Q, so a
// candidate costs 15 multiply-adds and three polynomial atan2.
struct AnalyticSolver::ArmFrame {
  Eigen::Vector3d n, u, v;                  // shoulder→goal axis and the swivel circle's basis (v = n × u)
  double cos_alpha = 1.0, sin_alpha = 0.0;  // angle at the shoulder between axis and upper arm
  double reach = 0.0;                       // shoulder→wrist distance after clamping
  double flexion = 0.0;
  std::array<double, kEntries> K{}, P{}, Q{};
};

// The observed-elbow term of the swivel cost. With e(ψ) = cos ψ u + sin ψ v and the observed
// elbow o (shoulder-relative), |elbow(ψ) − o|² = const − 2 l1 sin α (cos ψ o·u + sin ψ o·v), so
// the term is weight · (r − cos ψ cu − sin ψ cv) with cu = o·u, cv = o·v, r = |(cu, cv)| (zero at
// its best ψ) and weight = confidence · 2 l1 sin α / σ².
struct AnalyticSolver::ElbowTerm {
  double cu = 0.0, cv = 0.0, r = 0.0, weight = 0.0;
};

struct AnalyticSolver::ArmSolution {
  AnalyticArmState state;
  int clamped = 0;
};

AnalyticSolver::AnalyticSolver(const Skeleton& skeleton, const AnalyticSettings& settings)
    : m_skeleton(skeleton), m_settings(settings) {
  if (const std::string error = validateAnalyticSettings(settings); !error.empty())
    throw std::invalid_argument(error);
  for (int s = 0; s < 2; ++s) {
    if (!(skeleton.upper_arm_length[s] > 0.01 && skeleton.forearm_length[s] > 0.01 &&
          std::isfinite(skeleton.upper_arm_length[s]) && std::isfinite(skeleton.forearm_length[s])))
      throw std::invalid_argument(
          "AnalyticSolver: the skeleton's arm segment lengths must be finite and > 1 cm");
  }
  for (const Eigen::Vector3d& p : skeleton.rest_W)
    if (!p.allFinite())
      throw std::invalid_argument("AnalyticSolver: the skeleton has a non-finite rest joint");

  const Eigen::Vector3d& head = skeleton.rest(Joint::Head);
  for (std::size_t j = 0; j < kJointCount; ++j) m_rest_from_head[j] = skeleton.rest_W[j] - head;
  const Eigen::Vector3d com = centreOfMass(skeleton.rest_W, settings.masses);
  m_rest_up = head - com;
  if (m_rest_up.norm() < 0.05)
    throw std::invalid_argument("AnalyticSolver: the rest head lies on the rest CoM");
  m_rest_up.normalize();
  m_rest_right = skeleton.rest(Joint::ShoulderRight) - skeleton.rest(Joint::ShoulderLeft);
  m_rest_right -= m_rest_right.dot(m_rest_up) * m_rest_up;
  if (m_rest_right.norm() < 0.05)
    throw std::invalid_argument("AnalyticSolver: the rest shoulders are not side by side");
  m_rest_right.normalize();
  m_rest_axes = detail::trunkAxes(m_rest_up, m_rest_right);
  m_rest_forward = m_rest_axes.col(0);
  m_flexion_axis = Eigen::Vector2d(-m_rest_right.x(), -m_rest_right.y());
  if (m_flexion_axis.norm() < 0.5)
    throw std::invalid_argument("AnalyticSolver: the rest shoulders' line is not horizontal");
  m_flexion_axis.normalize();
  m_rest_hip_mid = 0.5 * (skeleton.rest(Joint::HipLeft) + skeleton.rest(Joint::HipRight));
  m_balance_points = massPoints(m_settings.segment_masses);
  m_balance_forward_W = m_skeleton.subject_height * m_rest_forward;
  m_knee_forward = Eigen::Vector3d(m_rest_forward.x(), m_rest_forward.y(), 0.0).normalized();
  m_standing_com_xy = balancedCom(skeleton.rest_W).head<2>();
  m_feet = FeetState::standing(skeleton);  // the fit's legs stand on them from the first residual

  for (int s = 0; s < 2; ++s) {
    const Side side = static_cast<Side>(s);
    const double l1 = skeleton.upper_arm_length[s], l2 = skeleton.forearm_length[s];
    // The model's calibration arm is straight along the clicked upper arm; the elbow flexes
    // the forearm forward, about a0 × forward.
    m_a0[s] = (skeleton.rest(elbowOf(side)) - skeleton.rest(shoulderOf(side))).normalized();
    m_f0[s] = m_a0[s].cross(m_rest_forward);
    if (m_f0[s].norm() < 0.1)
      throw std::invalid_argument("AnalyticSolver: a rest upper arm points forward; the arms must hang");
    m_f0[s].normalize();
    m_g0[s] = m_a0[s].cross(m_f0[s]);
    m_reach_max[s] = std::sqrt(l1 * l1 + l2 * l2 + 2.0 * l1 * l2 * std::cos(settings.elbow_min));
    m_reach_min[s] =
        std::sqrt(std::max(0.0, l1 * l1 + l2 * l2 + 2.0 * l1 * l2 * std::cos(settings.elbow_max)));
  }

  const int coarse = static_cast<int>(std::floor((kTwoPi - 1e-12) / settings.swivel_coarse_step)) + 1;
  for (int k = 0; k < coarse; ++k) {
    m_coarse_cos.push_back(std::cos(k * settings.swivel_coarse_step));
    m_coarse_sin.push_back(std::sin(k * settings.swivel_coarse_step));
  }
  m_coarse_cost.assign(m_coarse_cos.size(), 0.0);
  const int fine =
      static_cast<int>(std::floor(settings.swivel_fine_half_range / settings.swivel_fine_step + 1e-9));
  for (int j = 1; j <= fine; ++j) {
    m_fine_cos.push_back(std::cos(j * settings.swivel_fine_step));
    m_fine_sin.push_back(std::sin(j * settings.swivel_fine_step));
  }
  m_fine_cand_cos.assign(2 * m_fine_cos.size(), 0.0);
  m_fine_cand_sin.assign(2 * m_fine_cos.size(), 0.0);
  m_fine_cost.assign(2 * m_fine_cos.size(), 0.0);

  // The balanced trunk's Newton step in the calibration posture: the residual's Jacobian there
  // by central differences, inverted once; the fit's fallback when the Jacobian of a frame's warm
  // start is singular, and the check that this skeleton can place head and CoM at all.
  {
    const double h = 1e-6;
    ArmMassInput arms;  // the calibration arms, wrists held in the world as by goals
    for (int s = 0; s < 2; ++s) {
      const Side side = static_cast<Side>(s);
      arms.elbow_from_shoulder[s] = skeleton.rest(elbowOf(side)) - skeleton.rest(shoulderOf(side));
      arms.wrist[s] = skeleton.rest(wristOf(side));
      arms.wrist_in_world[s] = true;
    }
    Eigen::Matrix4d J;
    for (int k = 0; k < 4; ++k) {
      const Eigen::Vector4d dx = h * Eigen::Vector4d::Unit(k);
      J.col(k) = -(balanceResidual(dx, head, com, arms) - balanceResidual(-dx, head, com, arms)) / (2.0 * h);
    }
    const Eigen::Matrix2d J_head = J.block<2, 2>(0, 2);
    if (std::fabs(J.determinant()) < 1e-8 || std::fabs(J_head.determinant()) < 1e-6)
      throw std::invalid_argument(
          "AnalyticSolver: the skeleton's trunk cannot place head and CoM independently (degenerate "
          "foot, back, thorax or head rest positions)");
    m_balance_step = J.inverse();
    m_head_only_step = J_head.inverse();
  }
  reset();
}

void AnalyticSolver::reset() {
  m_R_WT.setIdentity();
  m_R_lower.setIdentity();
  m_R_pelvis.setIdentity();
  m_R_back.setIdentity();
  m_R_neck.setIdentity();
  m_balance_x.setZero();
  m_twist = 0.0;
  m_head_W = m_skeleton.rest(Joint::Head);
  m_feet = FeetState::standing(m_skeleton);
  m_leg_lead = ForwardLead{};
  for (AnalyticArmState& arm : m_arm) arm = AnalyticArmState{};
  m_clavicle = {0.0, 0.0};
  m_R_clavicle = {Eigen::Matrix3d::Identity(), Eigen::Matrix3d::Identity()};
  m_posture = Posture{};
  m_posture.solver = SolverKind::Analytic;
  placeTrunk();
  placeArm(Side::Left);
  placeArm(Side::Right);
  m_posture.com_W = postureCom();
  m_posture.valid = true;
  m_posture.stats = SolverStats{};
}

std::array<double, 3> AnalyticSolver::shoulderEuler(Side side, const Eigen::Matrix3d& R_TS) {
  const Eigen::Matrix3d R = side == Side::Left ? R_TS : mirrored(R_TS);
  return eulerFromEntries(R(0, 2), R(2, 2), R(1, 2), R(1, 0), R(1, 1));
}

AnalyticSolver::ArmFrame AnalyticSolver::armFrame(Side side, const Eigen::Vector3d& goal_T) const {
  const int s = static_cast<int>(side);
  const double l1 = m_skeleton.upper_arm_length[s], l2 = m_skeleton.forearm_length[s];
  ArmFrame fr;
  const double distance = goal_T.norm();
  if (distance > kTiny) {
    fr.n = goal_T / distance;
  } else {
    // Goal on the shoulder: no direction to align with, keep the previous wrist direction.
    const AnalyticArmState& prev = m_arm[s];
    const Eigen::Vector3d wrist =
        prev.R_TS *
        (l1 * m_a0[s] + l2 * (std::cos(prev.flexion) * m_a0[s] - std::sin(prev.flexion) * m_g0[s]));
    fr.n = wrist.norm() > kTiny ? Eigen::Vector3d(wrist.normalized()) : m_a0[s];
  }
  fr.reach = std::clamp(distance, m_reach_min[s], m_reach_max[s]);
  const double cos_flex = std::clamp((fr.reach * fr.reach - l1 * l1 - l2 * l2) / (2.0 * l1 * l2), -1.0, 1.0);
  fr.flexion = std::clamp(std::acos(cos_flex), m_settings.elbow_min, m_settings.elbow_max);
  // At the ends of the range the flexion is set exactly, so a stretched arm is exactly straight
  // (acos near 1 would turn rounding into a 1e-8 rad bend).
  if (distance >= m_reach_max[s]) fr.flexion = m_settings.elbow_min;
  if (distance <= m_reach_min[s]) fr.flexion = m_settings.elbow_max;
  // Shoulder angle from the elbow's height over the axis (l2 sin φ) and its foot (l1 + ... ):
  // well conditioned at both ends, unlike acos of the cosine law.
  double c_alpha = (l1 * l1 + fr.reach * fr.reach - l2 * l2) / (2.0 * l1 * fr.reach);
  double s_alpha = l2 * std::sin(fr.flexion) / fr.reach;
  const double norm = std::sqrt(c_alpha * c_alpha + s_alpha * s_alpha);
  fr.cos_alpha = c_alpha / norm;
  fr.sin_alpha = s_alpha / norm;

  // Swivel 0 = elbow toward the feet, the natural reference; forward when the axis is vertical.
  Eigen::Vector3d u = -m_rest_up - (-m_rest_up).dot(fr.n) * fr.n;
  if (u.norm() < 0.3) u = m_rest_forward - m_rest_forward.dot(fr.n) * fr.n;
  fr.u = u.normalized();
  fr.v = fr.n.cross(fr.u);

  // a = cα n + sα e, f = e × n, g = a × f = cα e − sα n with e = cos ψ u + sin ψ v, and
  // R = a a0ᵀ + f f0ᵀ + g g0ᵀ.
  const Eigen::Vector3d &n = fr.n, &uu = fr.u, &v = fr.v;
  const Eigen::Vector3d &a0 = m_a0[s], &f0 = m_f0[s], &g0 = m_g0[s];
  const double ca = fr.cos_alpha, sa = fr.sin_alpha;
  for (int e = 0; e < kEntries; ++e) {
    const int i = kRow[e], j = kCol[e];
    // The right arm is evaluated as its mirror image: entries with one index on y flip.
    const double sign = (side == Side::Right && (i == 1) != (j == 1)) ? -1.0 : 1.0;
    fr.K[e] = sign * (ca * n[i] * a0[j] - sa * n[i] * g0[j]);
    fr.P[e] = sign * (sa * uu[i] * a0[j] - v[i] * f0[j] + ca * uu[i] * g0[j]);
    fr.Q[e] = sign * (sa * v[i] * a0[j] + uu[i] * f0[j] + ca * v[i] * g0[j]);
  }
  return fr;
}

namespace {

// The swivel cost's constants. The penalty starts `kPenaltyMargin` inside each limit: a
// candidate on the 0.01 rad grid that the penalty lets pass slightly beyond its start then
// still lies inside the true limit, so a reachable goal is not moved by the final clamp.
struct CostModel {
  std::array<double, 3> mid, penalty_half, inv_half;
  double penalty;
};
constexpr double kPenaltyMargin = 1e-3;  // radians

CostModel costModel(const AnalyticSettings& settings) {
  CostModel m;
  for (int k = 0; k < 3; ++k) {
    m.mid[k] = 0.5 * (settings.shoulder_limits.min[k] + settings.shoulder_limits.max[k]);
    const double half = 0.5 * (settings.shoulder_limits.max[k] - settings.shoulder_limits.min[k]);
    m.penalty_half[k] = half - std::min(kPenaltyMargin, 0.1 * half);
    m.inv_half[k] = 1.0 / half;
  }
  m.penalty = settings.limit_penalty;
  return m;
}

// The swivel cost of n candidates (cos ψ, sin ψ) at once. Written as one flat loop of selects
// so the compiler vectorises it: this loop is nearly all of the solve time.
// (Built with -fno-math-errno -fno-trapping-math, see ik/CMakeLists.txt, or it does not vectorise.)
// An AVX2 clone, picked at load time where the CPU has it, does four candidates per instruction;
// without FMA contraction (ISO mode) both clones compute bit-identical costs. Not under
// ThreadSanitizer: the clones' resolver runs while the loader relocates, before TSan's runtime
// exists, and its instrumented entry crashed every TSan binary at load.
#if defined(__GNUC__) && !defined(__clang__) && defined(__x86_64__) && !defined(__SANITIZE_THREAD__)
__attribute__((target_clones("avx2", "default")))
#endif
void swivelCosts(const CostModel& m, const std::array<double, kEntries>& K,
                 const std::array<double, kEntries>& P, const std::array<double, kEntries>& Q,
                 const double* __restrict cos_psi, const double* __restrict sin_psi, double* __restrict out,
                 std::size_t n) {
  const double K02 = K[k02], K22 = K[k22], K12 = K[k12], K10 = K[k10], K11 = K[k11];
  const double P02 = P[k02], P22 = P[k22], P12 = P[k12], P10 = P[k10], P11 = P[k11];
  const double Q02 = Q[k02], Q22 = Q[k22], Q12 = Q[k12], Q10 = Q[k10], Q11 = Q[k11];
  const double m0 = m.mid[0], m1 = m.mid[1], m2 = m.mid[2];
  const double h0 = m.penalty_half[0], h1 = m.penalty_half[1], h2 = m.penalty_half[2];
  const double i0 = m.inv_half[0], i1 = m.inv_half[1], i2 = m.inv_half[2];
  const double penalty = m.penalty;
  for (std::size_t i = 0; i < n; ++i) {
    const double c = cos_psi[i], s = sin_psi[i];
    const double r02 = K02 + c * P02 + s * Q02;
    const double r22 = K22 + c * P22 + s * Q22;
    const double r12 = K12 + c * P12 + s * Q12;
    const double r10 = K10 + c * P10 + s * Q10;
    const double r11 = K11 + c * P11 + s * Q11;
    const double d0 = wrapAngle(detail::fastAtan2(r02, r22) - m0);
    const double d1 = wrapAngle(detail::fastAtan2(-r12, std::sqrt(r02 * r02 + r22 * r22)) - m1);
    const double d2 = wrapAngle(detail::fastAtan2(r10, r11) - m2);
    const double o0 = std::fabs(d0) - h0, o1 = std::fabs(d1) - h1, o2 = std::fabs(d2) - h2;
    const double v0 = (o0 > 0.0 ? o0 : 0.0) * i0, v1 = (o1 > 0.0 ? o1 : 0.0) * i1,
                 v2 = (o2 > 0.0 ? o2 : 0.0) * i2;
    const double x0 = d0 * i0, x1 = d1 * i1, x2 = d2 * i2;
    out[i] = x0 * x0 + x1 * x1 + x2 * x2 + penalty * (v0 * v0 + v1 * v1 + v2 * v2);
  }
}

// Kept apart from swivelCosts so that without an elbow goal the search is bit-identical.
void addElbowCosts(double cu, double cv, double r, double weight, const double* __restrict cos_psi,
                   const double* __restrict sin_psi, double* __restrict out, std::size_t n) {
  for (std::size_t i = 0; i < n; ++i) out[i] += weight * (r - cos_psi[i] * cu - sin_psi[i] * cv);
}

}  // namespace

double AnalyticSolver::swivelCost(Side side, const Eigen::Vector3d& goal_T, double psi) const {
  const ArmFrame fr = armFrame(side, goal_T);
  const double c = std::cos(psi), s = std::sin(psi);
  double cost = 0.0;
  swivelCosts(costModel(m_settings), fr.K, fr.P, fr.Q, &c, &s, &cost, 1);  // the search's own kernel
  return cost;
}

double AnalyticSolver::searchSwivel(Side side, const Eigen::Vector3d& goal_T) const {
  return searchSwivel(side, armFrame(side, goal_T), nullptr);
}

double AnalyticSolver::searchSwivel(Side, const ArmFrame& fr, double* best_cost,
                                    const ElbowTerm* elbow) const {
  const CostModel cost = costModel(m_settings);
  const std::size_t coarse = m_coarse_cos.size();
  swivelCosts(cost, fr.K, fr.P, fr.Q, m_coarse_cos.data(), m_coarse_sin.data(), m_coarse_cost.data(), coarse);
  if (elbow)
    addElbowCosts(elbow->cu, elbow->cv, elbow->r, elbow->weight, m_coarse_cos.data(), m_coarse_sin.data(),
                  m_coarse_cost.data(), coarse);
  // The coarse local minima (on the circle), best first: near the Euler gimbal lock the cost
  // has two narrow basins about π apart, and the best coarse sample can sit in the shallower one.
  constexpr int kMaxMinima = 4;
  std::array<std::size_t, kMaxMinima> minima{};
  int found = 0;
  const int wanted = m_settings.swivel_refined_minima;
  for (std::size_t k = 0; k < coarse; ++k) {
    const double c = m_coarse_cost[k];
    if (coarse > 2 && (c > m_coarse_cost[(k + coarse - 1) % coarse] || c > m_coarse_cost[(k + 1) % coarse]))
      continue;
    int slot = std::min(found, wanted);
    while (slot > 0 && m_coarse_cost[minima[slot - 1]] > c) --slot;
    if (slot >= wanted) continue;
    for (int i = std::min(found, wanted - 1); i > slot; --i) minima[i] = minima[i - 1];
    minima[slot] = k;
    found = std::min(found + 1, wanted);
  }
  if (found == 0) minima[found++] = 0;  // flat cost: every sample is a plateau, keep swivel 0

  double best = std::numeric_limits<double>::infinity();
  std::size_t best_k = minima[0];
  int best_j = 0;
  const std::size_t fine = m_fine_cos.size();
  for (int m = 0; m < found; ++m) {
    const std::size_t k = minima[m];
    if (m_coarse_cost[k] < best) {
      best = m_coarse_cost[k];
      best_k = k;
      best_j = 0;
    }
    // Candidates S ± j·fine_step by angle addition from the precomputed offsets: entries
    // 0..fine−1 are S + (j+1)·step, fine..2·fine−1 are S − (j+1)·step.
    const double cS = m_coarse_cos[k], sS = m_coarse_sin[k];
    for (std::size_t j = 0; j < fine; ++j) {
      const double cj = m_fine_cos[j], sj = m_fine_sin[j];
      m_fine_cand_cos[j] = cS * cj - sS * sj;
      m_fine_cand_sin[j] = sS * cj + cS * sj;
      m_fine_cand_cos[fine + j] = cS * cj + sS * sj;
      m_fine_cand_sin[fine + j] = sS * cj - cS * sj;
    }
    swivelCosts(cost, fr.K, fr.P, fr.Q, m_fine_cand_cos.data(), m_fine_cand_sin.data(), m_fine_cost.data(),
                2 * fine);
    if (elbow)
      addElbowCosts(elbow->cu, elbow->cv, elbow->r, elbow->weight, m_fine_cand_cos.data(),
                    m_fine_cand_sin.data(), m_fine_cost.data(), 2 * fine);
    for (std::size_t j = 0; j < 2 * fine; ++j) {
      if (m_fine_cost[j] < best) {
        best = m_fine_cost[j];
        best_k = k;
        best_j = j < fine ? static_cast<int>(j + 1) : -static_cast<int>(j - fine + 1);
      }
    }
  }
  if (best_cost) *best_cost = best;
  double psi = best_k * m_settings.swivel_coarse_step + best_j * m_settings.swivel_fine_step;
  if (psi < 0.0) psi += kTwoPi;
  if (psi >= kTwoPi) psi -= kTwoPi;
  return psi;
}

AnalyticSolver::ArmSolution AnalyticSolver::solveArm(Side side, const Eigen::Vector3d& goal_T,
                                                     const ElbowGoal* elbow_T) const {
  const int s = static_cast<int>(side);
  const ArmFrame fr = armFrame(side, goal_T);
  ArmSolution out;
  ElbowTerm term;
  if (elbow_T) {
    const double sigma = m_settings.elbow_goal_sigma;
    term.cu = elbow_T->p_W.dot(fr.u);
    term.cv = elbow_T->p_W.dot(fr.v);
    term.r = std::hypot(term.cu, term.cv);
    term.weight = elbow_T->confidence * 2.0 * m_skeleton.upper_arm_length[s] * fr.sin_alpha / (sigma * sigma);
  }
  out.state.swivel = searchSwivel(side, fr, nullptr, elbow_T ? &term : nullptr);
  const Eigen::Vector3d e = std::cos(out.state.swivel) * fr.u + std::sin(out.state.swivel) * fr.v;
  const Eigen::Vector3d a = fr.cos_alpha * fr.n + fr.sin_alpha * e;
  const Eigen::Vector3d f = e.cross(fr.n);
  const Eigen::Vector3d g = a.cross(f);
  Eigen::Matrix3d current, rest;
  current << a, f, g;
  rest << m_a0[s], m_f0[s], m_g0[s];
  out.state.R_TS = current * rest.transpose();
  out.state.flexion = fr.flexion;
  out.state.euler = shoulderEuler(side, out.state.R_TS);
  const ShoulderEulerLimits& lim = m_settings.shoulder_limits;
  for (int k = 0; k < 3; ++k) {
    // Same circular reading as the cost: an angle past a limit goes to the nearer one.
    const double mid = 0.5 * (lim.min[k] + lim.max[k]), half = 0.5 * (lim.max[k] - lim.min[k]);
    const double from_mid = wrapAngle(out.state.euler[k] - mid);
    if (std::fabs(from_mid) > half) {
      out.state.euler[k] = from_mid > 0.0 ? lim.max[k] : lim.min[k];
      ++out.clamped;
    }
  }
  if (out.clamped > 0) {
    // No swivel keeps the shoulder inside its limits: hold it at them (the wrist then misses).
    const Eigen::Matrix3d R = rotationFromEuler(out.state.euler);
    out.state.R_TS = side == Side::Left ? R : mirrored(R);
  }
  return out;
}

void AnalyticSolver::placeArm(Side side) {
  const int s = static_cast<int>(side);
  const AnalyticArmState& arm = m_arm[s];
  const double l1 = m_skeleton.upper_arm_length[s], l2 = m_skeleton.forearm_length[s];
  const Eigen::Matrix3d R_WS = m_R_WT * arm.R_TS;
  const double cf = std::cos(arm.flexion), sf = std::sin(arm.flexion);
  // Forearm = upper-arm frame rotated by the flexion about f0: a0 → cos φ a0 − sin φ g0.
  const Eigen::Matrix3d R_flex =
      Eigen::AngleAxisd(arm.flexion, m_f0[s]).toRotationMatrix();  // about f0, rest axes
  const Eigen::Vector3d& shoulder = m_posture.p_W[index(shoulderOf(side))];
  const Eigen::Vector3d elbow = shoulder + l1 * (R_WS * m_a0[s]);
  m_posture.p_W[index(elbowOf(side))] = elbow;
  m_posture.p_W[index(wristOf(side))] = elbow + l2 * (R_WS * (cf * m_a0[s] - sf * m_g0[s]));
  m_posture.R_W[index(shoulderOf(side))] = Eigen::Quaterniond(R_WS);
  const Eigen::Quaterniond forearm(R_WS * R_flex);
  m_posture.R_W[index(elbowOf(side))] = forearm;
  m_posture.R_W[index(wristOf(side))] = forearm;
  m_posture.stats.swivel_angle[s] = arm.swivel;
}

// Arms (§5.2), in the trunk's calibration axes relative to the shoulder; true when a wrist
// ends farther than the reach tolerance from its goal.
bool AnalyticSolver::solveArms(const EffectorGoals& goals) {
  m_posture.stats.clamped_joints = 0;
  bool unreachable = false;
  for (int s = 0; s < 2; ++s) {
    const Side side = static_cast<Side>(s);
    const std::optional<Eigen::Vector3d>& goal = s == 0 ? goals.wrist_left_W : goals.wrist_right_W;
    if (goal) {
      Eigen::Vector3d& shoulder_W = m_posture.p_W[index(shoulderOf(side))];
      if (m_settings.trunk_model == AnalyticTrunkModel::Balanced) {
        // Balanced: the shoulder girdle carries the shoulder toward a goal beyond the arm.
        shoulder_W += girdleShift(shoulder_W, *goal, m_reach_max[s]);
      }
      const Eigen::Vector3d goal_T = m_R_WT.transpose() * (*goal - shoulder_W);
      // The observed elbow, when given, in the same shoulder-relative trunk axes.
      const std::optional<ElbowGoal>& elbow = s == 0 ? goals.elbow_left : goals.elbow_right;
      std::optional<ElbowGoal> elbow_T;
      if (elbow) elbow_T = ElbowGoal{m_R_WT.transpose() * (elbow->p_W - shoulder_W), elbow->confidence};
      const ArmSolution solution = solveArm(side, goal_T, elbow_T ? &*elbow_T : nullptr);
      m_arm[s] = solution.state;
      m_posture.stats.clamped_joints += solution.clamped;
    }
    placeArm(side);
    if (goal && (m_posture.p_W[index(wristOf(side))] - *goal).norm() > m_settings.reach_tolerance)
      unreachable = true;
  }
  return unreachable;
}

const Posture& AnalyticSolver::solve(const EffectorGoals& goals) {
  const auto start = std::chrono::steady_clock::now();
  const auto finish = [&](SolveStatus status) -> const Posture& {
    m_posture.stats.status = status;
    m_posture.stats.iterations = 1;
    m_posture.stats.solve_time_us =
        std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - start).count();
    return m_posture;
  };
  if (!finite(goals.head_W) || !finite(goals.wrist_left_W) || !finite(goals.wrist_right_W) ||
      !finite(goals.cog_W) || !finite(goals.pelvis_W) || !validElbowGoal(goals.elbow_left) ||
      !validElbowGoal(goals.elbow_right) || !validFootGoal(goals.foot_left) ||
      !validFootGoal(goals.foot_right))
    return finish(SolveStatus::InvalidInput);

  // Kept to undo the frame should arithmetic ever produce a non-finite joint.
  const Eigen::Matrix3d previous_R_WT = m_R_WT;
  const Eigen::Vector3d previous_head_W = m_head_W;
  const std::array<AnalyticArmState, 2> previous_arm = m_arm;

  const Eigen::Matrix3d previous_R_lower = m_R_lower, previous_R_back = m_R_back, previous_R_neck = m_R_neck,
                        previous_R_pelvis = m_R_pelvis;
  const Eigen::Vector4d previous_balance_x = m_balance_x;
  const double previous_twist = m_twist;
  const std::array<double, 2> previous_clavicle = m_clavicle;
  const std::array<Eigen::Matrix3d, 2> previous_R_clavicle = m_R_clavicle;
  const FeetState previous_feet = m_feet;
  updateClavicles(goals);
  m_feet.update(m_skeleton, goals);

  SolveStatus status = m_settings.trunk_model == AnalyticTrunkModel::Paper ? solveTrunkPaper(goals)
                                                                           : solveTrunkBalanced(goals);
  placeTrunk();

  const bool unreachable = solveArms(goals);
  if (unreachable && status == SolveStatus::Converged) status = SolveStatus::Unreachable;
  // The balanced trunk's CoM is the whole body's (the one it put on the CoG); the paper's trunk
  // reports the numeric body's trunk-only CoM.
  m_posture.com_W = postureCom();
  bool all_finite = m_posture.com_W.allFinite();
  for (const Eigen::Vector3d& p : m_posture.p_W) all_finite = all_finite && p.allFinite();
  if (!all_finite) {
    m_R_WT = previous_R_WT;
    m_R_lower = previous_R_lower;
    m_R_pelvis = previous_R_pelvis;
    m_R_back = previous_R_back;
    m_R_neck = previous_R_neck;
    m_balance_x = previous_balance_x;
    m_twist = previous_twist;
    m_head_W = previous_head_W;
    m_arm = previous_arm;
    m_clavicle = previous_clavicle;
    m_R_clavicle = previous_R_clavicle;
    m_feet = previous_feet;
    placeTrunk();
    placeArm(Side::Left);
    placeArm(Side::Right);
    m_posture.com_W = postureCom();
    return finish(SolveStatus::Singular);
  }
  m_posture.valid = true;
  leadTheComByTheLegs();
  return finish(status);
}

}  // namespace reachlab::ik
