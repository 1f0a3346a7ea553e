// The subject's skeleton as identified at calibration (paper §4, §6.1, §6.3): segment lengths
// and the rest (calibration) position of every joint. One type shared by both IK solvers.
#pragma once

#include <Eigen/Core>
#include <array>
#include <optional>
#include <string>

#include "reachlab/ik/joints.h"

namespace reachlab::ik {

// The triangulated joint centres clicked by the operator while the subject stands symmetric
// with the arms along the body. World frame, metres.
struct CalibrationJoints {
  Eigen::Vector3d shoulder_left_W = Eigen::Vector3d::Zero();
  Eigen::Vector3d shoulder_right_W = Eigen::Vector3d::Zero();
  Eigen::Vector3d elbow_left_W = Eigen::Vector3d::Zero();
  Eigen::Vector3d elbow_right_W = Eigen::Vector3d::Zero();
  Eigen::Vector3d wrist_left_W = Eigen::Vector3d::Zero();
  Eigen::Vector3d wrist_right_W = Eigen::Vector3d::Zero();
  std::optional<Eigen::Vector3d> back_W;  // optional click on the back/pelvis joint
  std::optional<Eigen::Vector3d> head_W;  // head centre, used to estimate the height
  std::optional<double> subject_height;   // entered by the operator, metres
};

// Constant body proportions, as fractions of the subject height (Drillis & Contini style
// anthropometry) and of the back-to-mid-shoulder distance (paper §6.3).
struct SkeletonOptions {
  double back_height_ratio = 0.575;          // back joint height / subject height
  double mid_shoulder_height_ratio = 0.818;  // mid-shoulder height / subject height
  double head_centre_height_ratio = 0.936;   // head centre height / subject height
  double thorax_fraction = 0.5;              // thorax joint at this fraction of back → mid-shoulders
  bool average_left_right = true;            // symmetric lengths averaged left/right
  double max_left_right_ratio = 1.15;        // longer/shorter arm segment beyond this: rejected
  double min_segment_length = 0.10;          // any arm segment shorter than this: rejected
  double max_segment_length = 0.60;          // any arm segment longer than this: rejected
};

struct Skeleton {
  double subject_height = 1.75;
  std::array<double, 2> upper_arm_length{};  // indexed by Side
  std::array<double, 2> forearm_length{};    // indexed by Side
  double shoulder_width = 0.0;
  double back_to_thorax = 0.0;
  double thorax_to_neck = 0.0;
  double foot_to_back = 0.0;
  double neck_to_head = 0.0;
  // Joint positions in the calibration posture (upright, arms along the body), world frame.
  std::array<Eigen::Vector3d, kJointCount> rest_W{};

  const Eigen::Vector3d& rest(Joint joint) const { return rest_W[index(joint)]; }
};

struct SkeletonResult {
  std::optional<Skeleton> skeleton;  // absent when the input was rejected
  std::string error;                 // what was wrong, naming the joint or segment
};

// Builds the skeleton from the clicked joints. Rejects non-finite input, implausible segment
// lengths and left/right arms differing beyond the set ratio, with a message saying which.
// The subject height is, in order: entered, from the head click, from the shoulder height.
// The virtual foot joint lies on the floor (z = 0) under the back joint.
SkeletonResult buildSkeleton(const CalibrationJoints& joints, const SkeletonOptions& options = {});

// A plausible adult skeleton standing at the origin facing +x, for demos and tests.
Skeleton defaultSkeleton(double subject_height = 1.75);

// The calibration joints a skeleton was built from (inverse of buildSkeleton for the six
// arm joints), used by tests and the synthetic performer.
CalibrationJoints calibrationJointsOf(const Skeleton& skeleton);

}  // namespace reachlab::ik
