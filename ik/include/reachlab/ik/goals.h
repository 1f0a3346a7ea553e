// What the vision system hands to the IK solvers each frame: 3D goals in the world frame,
// each possibly absent (occluded, lost, or a stage switched off).
#pragma once

#include <Eigen/Core>
#include <optional>

namespace reachlab::ik {

struct EffectorGoals {
  std::optional<Eigen::Vector3d> head_W;         // head centre
  std::optional<Eigen::Vector3d> wrist_left_W;   // left wrist joint centre
  std::optional<Eigen::Vector3d> wrist_right_W;  // right wrist joint centre
  std::optional<Eigen::Vector3d> cog_W;          // silhouette centre of gravity (optional stage)
};

}  // namespace reachlab::ik
