// What the vision system hands to the IK solvers each frame: 3D goals in the world frame,
// each possibly absent (occluded, lost, or a stage switched off).
#pragma once

#include <Eigen/Core>
#include <optional>

namespace reachlab::ik {

// An observed elbow (the silhouette elbow cue): a soft goal. Wrist goals stay exact; the
// elbow only chooses among the postures that reach them (the analytic swivel, the PIK
// null space). `confidence` in (0, 1] scales its weight.
struct ElbowGoal {
  Eigen::Vector3d p_W = Eigen::Vector3d::Zero();  // elbow joint centre
  double confidence = 1.0;
};

struct EffectorGoals {
  std::optional<Eigen::Vector3d> head_W;         // head centre
  std::optional<Eigen::Vector3d> wrist_left_W;   // left wrist joint centre
  std::optional<Eigen::Vector3d> wrist_right_W;  // right wrist joint centre
  std::optional<Eigen::Vector3d> cog_W;          // silhouette centre of gravity (optional stage)
  // Absent (the default): the solvers behave exactly as without the cue.
  std::optional<ElbowGoal> elbow_left, elbow_right;
};

// A finite elbow goal with confidence in (0, 1] (absent counts as valid).
inline bool validElbowGoal(const std::optional<ElbowGoal>& g) {
  return !g || (g->p_W.allFinite() && g->confidence > 0.0 && g->confidence <= 1.0);
}

}  // namespace reachlab::ik
