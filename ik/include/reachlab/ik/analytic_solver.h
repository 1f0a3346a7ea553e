// The analytic IK of paper §5: trunk placed from head, CoG and hands, then each arm in closed
// form (align, law of cosines, swivel sampled against a shoulder Euler mid-range cost).
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <string>
#include <vector>

#include "reachlab/ik/body_mass.h"
#include "reachlab/ik/posture_solver.h"
#include "reachlab/ik/skeleton.h"

namespace reachlab::ik {

// Shoulder rotation relative to the trunk, as Euler angles R = Ry(a0)·Rx(a1)·Rz(a2) in the
// trunk's calibration axes (x forward, y left, z up), identity in the calibration posture:
//   a0 about the lateral axis (negative = flexion, arm forward/up), a1 about the forward axis
//   (positive = abduction), a2 about the upper-arm axis (twist). Written for the left arm; the
//   right arm uses the mirror image through the sagittal plane, so the same numbers apply.
// The y-x-z order puts the gimbal lock at ±90° abduction (arm horizontal sideways) rather than
// at forward reaching, the workbench's common posture.
struct ShoulderEulerLimits {
  std::array<double, 3> min = {-3.1, -0.6, -1.6};
  std::array<double, 3> max = {1.0, 1.5707963267948966, 1.6};
};

struct AnalyticSettings {
  // Trunk orientation from head and CoG (§5.1). Off: the paper's "hand attraction only"
  // variant, where the trunk keeps its calibration orientation and only follows the head.
  bool use_cog = true;
  // Transversal axis T = normalise(w·Ĥ + (1 − w)·lateral), Ĥ the unit horizontal right-hand −
  // left-hand vector, lateral the current body lateral axis (pointing to the subject's right).
  double trunk_hand_weight = 0.5;
  double swivel_coarse_step = 0.1;      // radians, over the full turn
  double swivel_fine_step = 0.01;       // radians, around the best coarse sample
  double swivel_fine_half_range = 0.1;  // radians: refine within [S − h, S + h]
  // How many of the best coarse local minima S are refined. The paper refines one; near the
  // shoulder's gimbal lock the global minimum often lies in the second basin, so we refine two
  // (20 more candidates per arm). 1 to 4.
  int swivel_refined_minima = 2;
  ShoulderEulerLimits shoulder_limits;  // radians
  double elbow_min = 0.0;               // elbow flexion range, radians (0 = straight)
  double elbow_max = 2.6;
  // Weight of the squared limit violation (normalised by the half range) in the swivel cost:
  // large, so a swivel inside the limits always wins when one exists.
  double limit_penalty = 1e6;
  // A wrist farther than this from its goal after the solve reports Unreachable (metres).
  double reach_tolerance = 1e-4;
  MassDistribution masses;
  // Observed elbow (EffectorGoals::elbow_*, the silhouette cue): the swivel cost gains
  // confidence · |elbow(ψ) − observed|² / σ², minus its minimum over ψ. σ in metres: small
  // against the elbow's circle (radius up to ~0.25 m) so a confident cue decides the swivel,
  // while the limit penalty still keeps the shoulder inside its range.
  double elbow_goal_sigma = 0.05;
};

// Empty when the settings are usable, else a message naming the first bad field.
std::string validateAnalyticSettings(const AnalyticSettings& settings);

// The per-arm state kept between frames, in the trunk's calibration axes.
struct AnalyticArmState {
  Eigen::Matrix3d R_TS = Eigen::Matrix3d::Identity();  // shoulder rotation rel. calibration
  double flexion = 0.0;                                // elbow, radians
  double swivel = 0.0;                                 // radians, about shoulder→wrist
  std::array<double, 3> euler{};                       // ShoulderEulerLimits convention
};

class AnalyticSolver final : public PostureSolver {
 public:
  // Throws std::invalid_argument naming the field when the settings are invalid. Allocates
  // the swivel sample tables here (and only here).
  explicit AnalyticSolver(const Skeleton& skeleton, const AnalyticSettings& settings = {});

  SolverKind kind() const override { return SolverKind::Analytic; }
  void reset() override;
  // See PostureSolver::solve. Status: Converged; Unreachable (a wrist goal out of reach or only
  // reachable outside the joint limits: that arm is stretched/clamped toward it); Singular
  // (head on the CoG or another degenerate trunk input: previous orientation kept, rest
  // solved); InvalidInput (a non-finite goal: nothing changes). An absent wrist keeps that
  // arm's previous posture relative to the trunk; an absent head keeps the trunk where it was.
  const Posture& solve(const EffectorGoals& goals) override;
  const Posture& posture() const override { return m_posture; }

  const AnalyticSettings& settings() const { return m_settings; }
  const Skeleton& skeleton() const { return m_skeleton; }
  const AnalyticArmState& armState(Side side) const { return m_arm[static_cast<int>(side)]; }

  // The swivel cost of paper §5.2 for one arm and one wrist goal, at swivel angle psi, exposed
  // so tests can compare the sampled search with brute force. goal_T: wrist goal relative to
  // the shoulder in the trunk's calibration axes, metres. Returns the cost (dimensionless).
  double swivelCost(Side side, const Eigen::Vector3d& goal_T, double psi) const;
  // The swivel the sampled search picks for that goal (radians in [0, 2π)).
  double searchSwivel(Side side, const Eigen::Vector3d& goal_T) const;

  // Shoulder Euler angles (ShoulderEulerLimits convention) of a shoulder rotation R_TS given
  // in the trunk's calibration axes.
  static std::array<double, 3> shoulderEuler(Side side, const Eigen::Matrix3d& R_TS);

 private:
  struct ArmFrame;
  struct ArmSolution;
  struct ElbowTerm;
  ArmFrame armFrame(Side side, const Eigen::Vector3d& goal_T) const;
  double searchSwivel(Side side, const ArmFrame& frame, double* best_cost,
                      const ElbowTerm* elbow = nullptr) const;
  // elbow_T: the observed elbow relative to the shoulder in the trunk's calibration axes.
  ArmSolution solveArm(Side side, const Eigen::Vector3d& goal_T, const ElbowGoal* elbow_T = nullptr) const;
  void placeArm(Side side);
  void placeTrunk();

  Skeleton m_skeleton;
  AnalyticSettings m_settings;
  // Calibration geometry in the trunk frame, relative to the head centre.
  std::array<Eigen::Vector3d, kJointCount> m_rest_from_head{};
  Eigen::Matrix3d m_rest_axes = Eigen::Matrix3d::Identity();  // columns: forward, left, up (L)
  Eigen::Vector3d m_rest_forward = Eigen::Vector3d::UnitX();
  Eigen::Vector3d m_rest_up = Eigen::Vector3d::UnitZ();      // trunk longitudinal axis L
  Eigen::Vector3d m_rest_right = -Eigen::Vector3d::UnitY();  // lateral axis, to the right
  std::array<Eigen::Vector3d, 2> m_a0{}, m_f0{}, m_g0{};     // rest upper-arm frame per side
  std::array<double, 2> m_reach_min{}, m_reach_max{};
  // cos/sin of the coarse samples k·step and of the fine offsets j·fine_step, j = ±1..±m.
  std::vector<double> m_coarse_cos, m_coarse_sin, m_fine_cos, m_fine_sin;
  // Workspace of the search (costs, fine candidates): one solver object per thread.
  mutable std::vector<double> m_coarse_cost, m_fine_cand_cos, m_fine_cand_sin, m_fine_cost;

  Eigen::Matrix3d m_R_WT = Eigen::Matrix3d::Identity();  // trunk rotation rel. calibration
  Eigen::Vector3d m_head_W = Eigen::Vector3d::Zero();
  std::array<AnalyticArmState, 2> m_arm{};
  Posture m_posture;
};

}  // namespace reachlab::ik
