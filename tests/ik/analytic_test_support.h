// Shared by the analytic IK tests: random valid arm postures through an independent forward
// kinematics of the analytic model, so goals are reachable within the joint limits by construction.
#pragma once

#include <Eigen/Geometry>
#include <random>

#include "reachlab/ik/analytic_solver.h"

namespace reachlab::ik::testing {

struct ArmTruth {
  Eigen::Vector3d shoulder, elbow, wrist;
};

// Arm joints for shoulder Euler angles e (ShoulderEulerLimits convention) and elbow flexion, with
// the trunk rotated by R_WT about the head and the head at head_W. Default (upright) skeletons.
inline ArmTruth armTruth(const Skeleton& sk, Side side, const std::array<double, 3>& e, double flexion,
                         const Eigen::Matrix3d& R_WT, const Eigen::Vector3d& head_W) {
  const int s = static_cast<int>(side);
  const Eigen::Vector3d rest_shoulder = sk.rest(shoulderOf(side)) - sk.rest(Joint::Head);
  const Eigen::Vector3d a0 = (sk.rest(elbowOf(side)) - sk.rest(shoulderOf(side))).normalized();
  const Eigen::Vector3d f0 = a0.cross(Eigen::Vector3d::UnitX()).normalized();
  Eigen::Matrix3d R =
      (Eigen::AngleAxisd(e[0], Eigen::Vector3d::UnitY()) * Eigen::AngleAxisd(e[1], Eigen::Vector3d::UnitX()) *
       Eigen::AngleAxisd(e[2], Eigen::Vector3d::UnitZ()))
          .toRotationMatrix();
  if (side == Side::Right) {
    const Eigen::Matrix3d M = Eigen::Vector3d(1, -1, 1).asDiagonal();
    R = M * R * M;
  }
  ArmTruth t;
  t.shoulder = head_W + R_WT * rest_shoulder;
  t.elbow = t.shoulder + sk.upper_arm_length[s] * (R_WT * R * a0);
  t.wrist = t.elbow + sk.forearm_length[s] * (R_WT * R * Eigen::AngleAxisd(flexion, f0) * a0);
  return t;
}

inline std::array<double, 3> randomEuler(std::mt19937& rng, const ShoulderEulerLimits& lim, double margin) {
  std::array<double, 3> e{};
  for (int k = 0; k < 3; ++k)
    e[k] = std::uniform_real_distribution<double>(lim.min[k] + margin, lim.max[k] - margin)(rng);
  return e;
}

inline Eigen::Matrix3d randomRotation(std::mt19937& rng, double max_angle) {
  std::normal_distribution<double> normal;
  const Eigen::Vector3d axis = Eigen::Vector3d(normal(rng), normal(rng), normal(rng)).normalized();
  return Eigen::AngleAxisd(std::uniform_real_distribution<double>(0.0, max_angle)(rng), axis)
      .toRotationMatrix();
}

inline double angleBetween(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return std::atan2(a.cross(b).norm(), a.dot(b));
}

}  // namespace reachlab::ik::testing
