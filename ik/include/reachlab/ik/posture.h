// One posture type that both solvers produce (analytic and numeric), so the GUI, collision,
// reach tagging and sessions treat them alike and can draw and compare them side by side.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <string_view>

#include "reachlab/ik/joints.h"

namespace reachlab::ik {

enum class SolverKind : int { Analytic = 0, Numeric = 1 };

enum class SolveStatus : int {
  Converged = 0,  // every active task met within tolerance
  MaxSteps,       // stopped at the step budget (or the error stopped falling) before tolerance
  Unreachable,    // a goal lies outside the reachable range: closest posture returned
  Singular,       // degenerate input geometry (e.g. head on the CoG): previous frame kept
  InvalidInput,   // non-finite goal or state: last valid posture kept
  NotRun,         // solver not run on this frame
};

constexpr std::string_view statusName(SolveStatus status) {
  constexpr std::array<std::string_view, 6> names = {"converged", "max_steps",     "unreachable",
                                                     "singular",  "invalid_input", "not_run"};
  return names[static_cast<std::size_t>(status)];
}

inline constexpr int kMaxPriorityLevels = 6;

// What a solver reports per frame; fields a solver does not use stay at their defaults.
struct SolverStats {
  SolveStatus status = SolveStatus::NotRun;
  int iterations = 0;  // PIK convergence steps run (1 for the analytic solver)
  std::array<double, kMaxPriorityLevels> level_residual{};  // per priority level, metres
  int level_count = 0;
  int clamped_joints = 0;                // joints held at a limit by the clamping loop
  std::array<bool, 2> observer_fired{};  // extended-arm observer, per Side
  std::array<double, 2> swivel_angle{};  // per Side, radians (analytic: chosen swivel)
  double solve_time_us = 0.0;
};

struct Posture {
  SolverKind solver = SolverKind::Analytic;
  bool valid = false;                              // false until a solver has produced a posture
  std::array<Eigen::Vector3d, kJointCount> p_W{};  // joint centres, world frame, metres
  // Orientation of the segment each joint drives, relative to the calibration posture and
  // expressed in world: identity everywhere in the calibration posture. Trunk joints (foot,
  // back, thorax, neck, head) carry the segment above them, a shoulder the upper arm, an
  // elbow and a wrist the forearm. Relative-to-calibration keeps both solvers comparable
  // without agreeing on local axis conventions.
  std::array<Eigen::Quaterniond, kJointCount> R_W{};
  Eigen::Vector3d com_W = Eigen::Vector3d::Zero();  // whole-body centre of mass
  SolverStats stats;

  const Eigen::Vector3d& position(Joint joint) const { return p_W[index(joint)]; }
};

}  // namespace reachlab::ik
