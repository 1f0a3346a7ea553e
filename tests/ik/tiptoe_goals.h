// Foot goals of a subject up on the balls of both feet (tests of the solvers' heel lift).
#pragma once

#include <Eigen/Core>

#include "reachlab/ik/goals.h"
#include "reachlab/ik/skeleton.h"
#include "reachlab/ik/support.h"

namespace reachlab::ik::testing {

// Sets both foot goals of `goals` to the skeleton's rest ankles raised by `lift` radians about the
// balls (facing +x, planted, ik::FootPrint's proportions); returns the ankles' rise, metres.
inline double raiseBothHeels(const Skeleton& sk, double lift, EffectorGoals& goals) {
  const FootPrint print;
  const double h = sk.subject_height, ankle_height = print.ankle_height * h;
  double rise = 0.0;
  for (int s = 0; s < 2; ++s) {
    const Eigen::Vector3d ankle = sk.rest(ankleOf(static_cast<Side>(s)));
    const Eigen::Vector3d raised = raisedAnkle(ankle, Eigen::Vector3d::UnitX(), lift, h, ankle_height);
    rise = raised.z() - ankle.z();
    (s == 0 ? goals.foot_left : goals.foot_right) = FootGoal{raised, true, std::nullopt, lift};
  }
  return rise;
}

}  // namespace reachlab::ik::testing
