// Motions of the synthetic performer: the built-in procedural test cases of the paper and the
// posture description they (and BVH retargeting) are built from; poses keep the feet on the floor.
#pragma once

#include <Eigen/Core>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "reachlab/pipeline/performer_model.h"

namespace reachlab::pipeline {

// An arm either hangs under gravity (world vertical, elbow slightly bent) or places the wrist at
// a target; both vectors are in the chest frame, relative to the shoulder joint centre, metres.
struct ArmPosture {
  bool hang = true;
  Eigen::Vector3d wrist_C = Eigen::Vector3d(0.0, 0.0, -0.5);       // target wrist - shoulder
  Eigen::Vector3d elbow_hint_C = Eigen::Vector3d(0.0, 0.0, -1.0);  // where the elbow should point
};

// A whole-body posture in joint-space terms. Angles in radians, positive = toward the left (+y)
// for bends and twists, forward for flexion.
struct BodyPosture {
  double pelvis_yaw = 0.0;     // pelvis rotation about the vertical
  double spine_flexion = 0.0;  // forward lean of the trunk, split over abdomen and chest
  double spine_lateral = 0.0;  // lateral bend of the trunk toward +y
  double spine_twist = 0.0;    // axial twist of the trunk toward +y
  double knee_bend_drop =
      kStandingKneeBendDrop;                   // pelvis lowered by this fraction of the height (soft knees)
  std::array<double, 2> clavicle_elevation{};  // shoulder shrug, indexed by ik::Side
  std::array<ArmPosture, 2> arm;               // indexed by ik::Side
  // Shift the pelvis so the CoM stays over its place in the quiet stance (standingComXY): a
  // standing person's CoM lies a few centimetres in front of the ankles, and balancing onto the
  // ankles' mid-point instead moved the pelvis 2 cm back of the calibration from the first frame.
  bool balance = false;
  Eigen::Vector2d pelvis_shift = Eigen::Vector2d::Zero();  // extra horizontal pelvis offset
};

// Builds the pose of `posture`: feet flat at their rest place, legs by two-bone IK (the pelvis
// is lowered when a leg could not reach), arms by two-bone IK, balance by a few fixed-point
// steps on the pelvis shift. No allocation; never throws.
PerformerPose buildPose(const PerformerModel& model, const BodyPosture& posture);
// The same with the balance target given (standingComXY(model), which costs a pose of its own:
// per-frame callers compute it once).
PerformerPose buildPose(const PerformerModel& model, const BodyPosture& posture,
                        const Eigen::Vector2d& standing_com_xy);

// The calibration posture the performer stands in while the operator clicks its joints: the rest
// posture (arms straight along the body) on the soft knees of every motion, i.e. everything
// above the legs lowered by kStandingKneeBendDrop x height and the knees bent to keep the feet
// where they are. Its joint centres are trueCalibrationJoints'.
PerformerPose calibrationPose(const PerformerModel& model);
// Horizontal (x, y) of the CoM in the calibration posture: where balanced postures keep it.
Eigen::Vector2d standingComXY(const PerformerModel& model);

// A motion: pose as a function of time on [0, duration()].
class PerformerMotion {
 public:
  virtual ~PerformerMotion() = default;
  virtual std::string name() const = 0;
  virtual double duration() const = 0;  // seconds
  // The motion's own sampling rate (BVH frame rate), 0 for procedural motions.
  virtual double nativeFrameRate() const { return 0.0; }
  // Height of the performer the motion was made for (the model the poses are for), metres.
  virtual double subjectHeight() const = 0;
  // Pose at time t (clamped to [0, duration]). No allocation, never throws.
  virtual void evaluate(double t_s, PerformerPose& pose) const = 0;
};

// The names of the built-in motions: arm-flex, lateral-reach, far-lateral-reach,
// imaginary-box (the default demo), forward-reach, elbow-sweep, hands-cross-face (hands cross
// in front of the chest, then the right one goes to the face: issue 6's merge frames). Every
// per-motion acceptance test (vision, IK) runs over this list.
const std::vector<std::string>& builtinMotionNames();
// Built-in motions that play and evaluate by name (synth:NAME, --motion NAME) but are not in
// builtinMotionNames() yet because the pipeline does not pass them; none at present
// (hands-cross-face was one until vision kept its hands apart through the merges). Moving one
// into the list puts it under every acceptance test.
const std::vector<std::string>& pendingMotionNames();
bool isBuiltinMotion(std::string_view name);
// Throws std::invalid_argument naming the known motions when `name` is not one of them.
std::unique_ptr<PerformerMotion> makeBuiltinMotion(std::string_view name, const PerformerModel& model);

}  // namespace reachlab::pipeline
