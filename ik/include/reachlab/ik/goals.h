// What the vision system hands to the IK solvers each frame: 3D goals in the world frame,
// each possibly absent (occluded, lost, or a stage switched off).
#pragma once

#include <Eigen/Core>
#include <cmath>
#include <optional>

namespace reachlab::ik {

// An observed elbow (the silhouette elbow cue): a soft goal. Wrist goals stay exact; the
// elbow only chooses among the postures that reach them (the analytic swivel, the PIK
// null space). `confidence` in (0, 1] scales its weight.
struct ElbowGoal {
  Eigen::Vector3d p_W = Eigen::Vector3d::Zero();  // elbow joint centre
  double confidence = 1.0;
};

// An observed foot (the silhouette's feet on the floor, or ground truth). The goal is the ankle
// joint centre: the legs end there (ik/legs.h), and a foot's floor contact follows from it and
// the foot's heading (the ankle stands `ankle_height` above the floor, the sole reaches forward
// of it). `planted`: the foot is on the floor and carries weight, so it is part of the support
// polygon balance keeps the CoM over; a lifted (stepping) foot is not.
struct FootGoal {
  Eigen::Vector3d ankle_W = Eigen::Vector3d::Zero();
  bool planted = true;
  // The foot's heading about the vertical (radians, 0 = +x, the calibration forward of a
  // subject facing the cameras); absent: the solver's own estimate (its pelvis heading).
  std::optional<double> yaw;
  // The heel raised about the ball of the foot (tiptoe), radians; 0 = the sole flat on the
  // floor. ankle_W is then the raised ankle. A raised heel leaves only the forefoot, from the
  // ball to the toes, to stand on: the support polygon shrinks to it, and balance has to put the
  // CoM over the balls of the feet.
  double heel_lift = 0.0;
};

struct EffectorGoals {
  std::optional<Eigen::Vector3d> head_W;         // head centre
  std::optional<Eigen::Vector3d> wrist_left_W;   // left wrist joint centre
  std::optional<Eigen::Vector3d> wrist_right_W;  // right wrist joint centre
  std::optional<Eigen::Vector3d> cog_W;          // silhouette centre of gravity (optional stage)
  // Absent (the default): the solvers behave exactly as without the cue.
  std::optional<ElbowGoal> elbow_left, elbow_right;
  // The pelvis's sides' mid-point (the silhouette hip band), world: its depth along the feet's
  // heading moves the balance goal to where this pelvis puts the CoM. Absent: balance as without.
  std::optional<Eigen::Vector3d> pelvis_W;
  // Absent: that foot stays where the solver had it (at first, its calibration place).
  std::optional<FootGoal> foot_left, foot_right;

  const std::optional<FootGoal>& foot(int side) const { return side == 0 ? foot_left : foot_right; }
};

// The largest heel lift a foot goal may carry, radians: the toes' joints extend ~70 degrees at most.
inline constexpr double kMaxHeelLift = 1.2;

// A finite foot goal with a heel lift in [0, kMaxHeelLift] (absent counts as valid).
inline bool validFootGoal(const std::optional<FootGoal>& g) {
  return !g || (g->ankle_W.allFinite() && (!g->yaw || std::isfinite(*g->yaw)) && g->heel_lift >= 0.0 &&
                g->heel_lift <= kMaxHeelLift);
}

// A finite elbow goal with confidence in (0, 1] (absent counts as valid).
inline bool validElbowGoal(const std::optional<ElbowGoal>& g) {
  return !g || (g->p_W.allFinite() && g->confidence > 0.0 && g->confidence <= 1.0);
}

}  // namespace reachlab::ik
