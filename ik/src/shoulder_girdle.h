// The shoulder girdle's reach beyond the arm, the same for both solvers: the girdle protracts,
// elevates and depresses the shoulder joint by several centimetres (the clavicle turns 15-30
// degrees about the sternoclavicular joint), and a nearly straight arm (a hanging one, a far
// reach) puts its wrist goal just out of reach whenever the trunk places the shoulder a
// centimetre too far from it, or the clicked arm is a centimetre short.
#pragma once

#include <Eigen/Core>
#include <algorithm>

namespace reachlab::ik {

// How far the girdle may carry a shoulder toward a wrist goal beyond the straight arm, metres.
inline constexpr double kGirdleReach = 0.03;

// How much of a wrist goal's distance beyond the straight arm (metres) the girdle carries.
inline double girdleCarries(double excess) {
  return excess > 0.0 ? std::min(excess, kGirdleReach) : 0.0;
}

// The shoulder's shift toward `goal` when the arm reaches `arm_reach` from `shoulder` (world
// frame, metres): along the shoulder -> goal line by what the arm lacks, at most kGirdleReach;
// zero for a goal within reach.
inline Eigen::Vector3d girdleShift(const Eigen::Vector3d& shoulder, const Eigen::Vector3d& goal,
                                   double arm_reach) {
  const Eigen::Vector3d to_goal = goal - shoulder;
  const double distance = to_goal.norm();
  const double excess = distance - arm_reach;
  if (!(excess > 0.0)) return Eigen::Vector3d::Zero();
  return (girdleCarries(excess) / distance) * to_goal;
}

}  // namespace reachlab::ik
