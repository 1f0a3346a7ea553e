// How far a pair of hands is from bimanual work, the same measure for both solvers' trunk twist:
// the analytic's twist toward the hands (paper §5.1) and the numeric IK's facing task.
#pragma once

#include <Eigen/Core>
#include <cmath>

namespace reachlab::ik::detail {

// How far the hands are from mirror images of each other across the trunk axis (through
// `head`, along `up`): their height difference along the axis and the difference of their
// distances from it, metres. Near 0 for a bimanual task, whose hand-to-hand vector then is
// the thorax's lateral axis; large when one hand reaches alone.
inline double handAsymmetry(const Eigen::Vector3d& left, const Eigen::Vector3d& right,
                            const Eigen::Vector3d& head, const Eigen::Vector3d& up) {
  const Eigen::Vector3d l = left - head, r = right - head;
  const double height = (r - l).dot(up);
  const double radial = (r - r.dot(up) * up).norm() - (l - l.dot(up) * up).norm();
  return std::sqrt(height * height + radial * radial);
}

// The weight of the hands' direction as the trunk's lateral axis: 1 for mirrored hands, falling
// as a Gaussian of their asymmetry over `scale` metres.
inline double bimanualWeight(double asymmetry, double scale) {
  const double a = asymmetry / scale;
  return std::exp(-a * a);
}

}  // namespace reachlab::ik::detail
