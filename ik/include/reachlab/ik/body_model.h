// The 15-dof body of the numeric prioritized IK (paper §6.1): immutable model built from a
// Skeleton (axes, offsets, limits, masses) and a mutable kinematics workspace filled by FK.
#pragma once

#include <Eigen/Core>
#include <array>
#include <limits>
#include <string_view>

#include "reachlab/ik/body_mass.h"
#include "reachlab/ik/joints.h"
#include "reachlab/ik/posture.h"
#include "reachlab/ik/skeleton.h"

namespace reachlab::ik {

inline constexpr int kBodyDofs = 15;
inline constexpr int kTrunkDofs = 7;  // foot, back and thorax dofs: the first seven in BodyDof order
using BodyVector = Eigen::Matrix<double, kBodyDofs, 1>;     // one value per dof, radians
using PointJacobian = Eigen::Matrix<double, 3, kBodyDofs>;  // d p_W / d q, metres per radian

// How the body stands (BodyModelOptions::layout): which joints the seven trunk dofs move.
enum class BodyLayout : int {
  // Paper §6.1: a virtual foot (2 dofs) roots the rigid lower body on the floor, then back 2,
  // thorax 3. The legs hang under the rigid foot → back segment (placeLegsUnderRigidLowerBody).
  VirtualFoot = 0,
  // A floating pelvis: its centre (the mid-point of the hip joint centres) translates freely
  // (forward, left, height: metres), the legs are closed-form two-bone chains from the hips to
  // the ankles (ik/legs.h), so a knee bend, a weight shift and a step are postures of the model.
  // The back flexion also pitches the pelvis about the hips (the lumbopelvic rhythm,
  // BodyModelOptions::pelvis_rhythm); one lateral dof bends the lumbar and thoracic spine
  // together; the thorax flexes and twists. The pelvis heading (yaw) and the ankles are not
  // dofs: they come from the feet each frame (BodyKinematics::pelvis_yaw, ankle_goal_W).
  Pelvis,
};
inline constexpr std::array<const char*, 2> kBodyLayoutNames = {"virtual_foot", "pelvis"};  // by value
std::string_view layoutName(BodyLayout layout);  // "virtual_foot", "pelvis"

// Dof order. Every angle is 0 in the calibration posture except the elbows, whose value is the
// anatomical flexion (0 = fully extended), so limits read as anatomy. Positive directions:
// flexion bends forward (+x), lateral leans to the subject's left (+y), twist turns left,
// shoulder abduction raises the arm sideways, shoulder rotation is internal rotation. The arm
// dofs (7..14) mean the same in both layouts; the trunk dofs 0..6 are named for VirtualFoot,
// with the Pelvis layout's meanings as aliases at the end.
enum class BodyDof : int {
  FootFlexion = 0,  // virtual foot: whole body leans forward about the floor point
  FootLateral,
  BackFlexion,
  BackLateral,
  ThoraxFlexion,
  ThoraxLateral,
  ThoraxTwist,
  ShoulderLeftFlexion,
  ShoulderLeftAbduction,
  ShoulderLeftRotation,  // about the rest upper-arm axis
  ShoulderRightFlexion,
  ShoulderRightAbduction,
  ShoulderRightRotation,
  ElbowLeftFlexion,
  ElbowRightFlexion,
  // Pelvis layout: the pelvis centre's translation from its calibration place, metres (world
  // x, y, z); BackFlexion also pitches the pelvis; SpineLateral bends lumbar and thoracic spine.
  PelvisForward = 0,
  PelvisLeft = 1,
  SpineLateral = 3,
  PelvisHeight = 5,
};
// Whether a Pelvis-layout dof is a translation (metres) rather than a rotation.
constexpr bool isPelvisTranslation(int dof) {
  return dof == 0 || dof == 1 || dof == 5;
}

constexpr int dofIndex(BodyDof dof) {
  return static_cast<int>(dof);
}
constexpr BodyDof shoulderFlexionOf(Side side) {
  return side == Side::Left ? BodyDof::ShoulderLeftFlexion : BodyDof::ShoulderRightFlexion;
}
constexpr BodyDof elbowFlexionOf(Side side) {
  return side == Side::Left ? BodyDof::ElbowLeftFlexion : BodyDof::ElbowRightFlexion;
}
// Stable snake_case names for files and the UI (VirtualFoot names; dofName(layout, d) for either).
std::string_view dofName(BodyDof dof);
std::string_view dofName(BodyLayout layout, int dof);

// Joint ranges, radians, per dof in BodyDof order. lower < upper, and the calibration posture
// must lie inside (checked when the model is built).
struct JointLimits {
  BodyVector lower;
  BodyVector upper;
  // Anatomical defaults for a standing worker (trunk ranges from ISB-style ROM tables,
  // reduced for a virtual foot that stands for the ankles). Elbow 0..155°: the active range is
  // about 150° (AAOS), 160° passive. A hand on the cheek (hands-cross-face's phone call) takes
  // 152°; with 143° the wrist task made up the missing flexion with a 15° thorax twist and a
  // lateral S-curve, shoulders 75 / 56 mm off. The fully flexed singular posture (180°, the
  // forearm folded onto the upper arm) stays far outside.
  static JointLimits anatomical();
  // The Pelvis layout's ranges: pelvis forward/left ±0.5 m, height -0.7..+0.2 m (the legs'
  // own reach bounds it first, a level-0 task), lumbar flexion -0.35..1.0 rad (the pelvis pitches
  // pelvis_rhythm times as much on top), spine lateral ±0.6, thorax flexion and twist, arms as
  // anatomical().
  static JointLimits pelvisAnatomical();
};

// Pelvis layout: one rotation of the trunk chain. Six, in FK order: the pelvis pitch about the
// hips (BackFlexion × pelvis_rhythm), lumbar flexion and lateral bend at the back joint
// (BackFlexion, SpineLateral × lumbar_lateral_share), thoracic flexion, lateral bend and twist
// at the thorax joint (ThoraxFlexion, SpineLateral × the rest, ThoraxTwist).
struct PelvisStage {
  int dof = 0;
  double factor = 1.0;                              // radians of this stage per unit of the dof
  Eigen::Vector3d axis = Eigen::Vector3d::UnitY();  // in the frame before the stage
  double head_factor = 1.0;                         // how much of it the neck → head segment takes
  bool primary = true;                              // its world axis is BodyKinematics::axis_W[dof]
  // Set by the model: an earlier stage whose rotation is this one's at every posture (same dof,
  // factor and axis: the pelvis pitch and the lumbar flexion at pelvis_rhythm 1, the two halves of
  // the lateral bend), and the same for the head chain's; -1 for none. The kinematics reuses it.
  int rotation_of = -1;
  int head_rotation_of = -1;
};
inline constexpr int kPelvisStages = 6;

// Which mass model the body's CoM (and the PIK's balance task) uses.
enum class BodyMassModel : int {
  // Whole body (BalanceMasses: legs, back, thorax, head and both arms, Winter's fractions), for
  // the ReachLab hierarchy; Paper for the paper's hierarchy (PikSolver resolves it; a BodyModel
  // built directly treats it as FullBody).
  FollowHierarchy = 0,
  Paper,     // §6.1: 50/25/25 on the trunk segments, arms massless (MassDistribution)
  FullBody,  // BalanceMasses: the arms' reach moves the CoM, so the hips move back to balance
};
std::string_view massModelName(BodyMassModel model);  // "follow_hierarchy", "paper", "full_body"

struct BodyModelOptions {
  BodyLayout layout = BodyLayout::VirtualFoot;
  JointLimits limits = JointLimits::anatomical();               // VirtualFoot
  JointLimits pelvis_limits = JointLimits::pelvisAnatomical();  // Pelvis
  // Pelvis: the pelvis pitches forward about the hips by this many radians per radian of lumbar
  // flexion (BackFlexion). In standing trunk flexion the lumbar spine leads and the pelvis
  // catches up: over the whole bend the two contribute about equally (lumbar 40-50 degrees,
  // pelvis 50-70 degrees at full flexion: Esola et al. 1996, Spine 21:71; Tafazzol et al. 2014,
  // J Biomech 47:3005). 0 = the pelvis stays level (all flexion in the lumbar spine).
  double pelvis_rhythm = 1.0;
  // Pelvis: the share of SpineLateral taken at the back (lumbar) joint; the rest bends at the
  // thorax joint (lumbar and thoracic lateral ranges are about equal).
  double lumbar_lateral_share = 0.5;
  // Pelvis: the longest a leg may get (hip to ankle), as a fraction of thigh + shank; a
  // straighter leg is a singular two-bone chain (its knee moves 1 / sin of its flexion per unit
  // of hip motion). 0.995 leaves 10 degrees of knee flexion.
  double max_leg_extension = 0.995;
  // Pelvis: the shortest hip-to-ankle distance, the same fraction: a knee flexed to about 125
  // degrees (a deep squat).
  double min_leg_extension = 0.45;
  BodyMassModel mass_model = BodyMassModel::FollowHierarchy;
  MassDistribution mass;    // Paper
  BalanceMasses full_body;  // FullBody, VirtualFoot layout
  SegmentMasses segments;   // the Pelvis layout (always the whole body, legs segment by segment)
  // The neck -> head segment leans by this fraction of the trunk's lean (foot, back and thorax
  // flexion and lateral bend; the thorax twist is followed fully): people keep the eyes level
  // when they bend. The same reflex as the analytic solver's balanced trunk
  // (AnalyticSettings::neck_lean, its value chosen apart). 1 = head rigid on the thorax (the paper's trunk):
  // the head goal then pulled the thorax to where a rigid head would be, and the shoulders with it (PIK
  // shoulders ~30 mm off on forward- and lateral-reach even with true goals). With mass_model FollowHierarchy
  // the PIK's Paper hierarchy uses 1 (and no clavicle below). Chosen on the tuning subset (evaluate --suite,
  // 10 click seeds, PIK5 mean of the nine columns): 0.25 / 0.45 / 0.65 / 0.75 / 0.85 / 1 gave 25.07 / 19.54
  // / 18.81 / 18.80 / 19.26 / 20.46 mm; of the tied 0.65 and 0.75 the one meeting all six targets on more
  // tuning clips (27 / 26 of 50 clip-seeds; docs/results-history.md, "How far the head leans with the
  // trunk").
  double neck_lean = 0.65;
  // The clavicle's elevation (about the calibration forward axis, at the neck) per radian of
  // humerothoracic elevation past clavicle_onset: the shoulder girdle's share of raising the
  // arm, which lifts the shoulder joint 2-3 cm on an arm raised sideways. The same rhythm and
  // values as the analytic solver's (AnalyticSettings::clavicle_elevation_ratio, _onset, with
  // their sources); here it is a function of the shoulder dofs inside the kinematics, so the
  // Jacobians carry it. 0 = shoulders rigid on the thorax (the paper's PIK model).
  double clavicle_elevation_ratio = 0.1;
  double clavicle_onset = 0.5235987755982988;  // 30 degrees: the setting phase
};

// The default options with another layout (PikSettings' default body is the Pelvis one).
inline BodyModelOptions bodyOptions(BodyLayout layout) {
  BodyModelOptions options;
  options.layout = layout;
  return options;
}

// Immutable once built; share one between threads, give each thread its own BodyKinematics.
class BodyModel {
 public:
  // Throws std::invalid_argument naming the dof or field when a limit is non-finite or
  // inverted, the calibration posture lies outside the limits, or the masses are not
  // positive fractions summing to 1. Not a per-frame call.
  explicit BodyModel(const Skeleton& skeleton, const BodyModelOptions& options = {});

  const Skeleton& skeleton() const { return m_skeleton; }
  BodyLayout layout() const { return m_options.layout; }
  // The limits of the layout in use (options().limits or options().pelvis_limits).
  const JointLimits& limits() const {
    return m_options.layout == BodyLayout::Pelvis ? m_options.pelvis_limits : m_options.limits;
  }
  // The mass model actually in use (FollowHierarchy resolved to FullBody).
  BodyMassModel massModel() const { return m_mass_model; }
  // The calibration posture in dof space (zeros, elbows at their calibration flexion; the Pelvis
  // layout's pelvis height a few millimetres low, so that the legs lie within max_leg_extension).
  const BodyVector& restAngles() const { return m_rest_q; }
  // Horizontal (x, y) of the whole-body CoM in the calibration posture: the balance goal.
  const Eigen::Vector2d& restComXY() const { return m_rest_com_xy; }
  // Pelvis layout: the pelvis centre (mid-point of the hips) and the back joint's offset from it
  // in the calibration posture, the trunk's rotation stages, and per mass point how many of the
  // stages (in order) carry it (0 for the legs' points, which follow the two-bone chains).
  const Eigen::Vector3d& restPelvis() const { return m_rest_pelvis; }
  const Eigen::Vector3d& restBackFromPelvis() const { return m_back_from_pelvis; }
  const PelvisStage& pelvisStage(int k) const { return m_stages[static_cast<std::size_t>(k)]; }
  const MassPoint& segmentMassPoint(int i) const {
    return m_segment_points.point[static_cast<std::size_t>(i)];
  }
  int massStages(int i) const { return m_mass_stages[static_cast<std::size_t>(i)]; }
  double armLength(Side side) const;
  // How much of trunk dof d's rotation the neck -> head segment takes (neck_lean for the
  // tilts, 1 for the thorax twist); d < kTrunkDofs.
  double headDofFactor(int dof) const { return m_head_factor[dof]; }

  // Topology, used by FK and the Jacobians. Joint frames equal the world axes in the
  // calibration posture; a dof rotates its joint frame about axisLocal (in the frame left
  // by the previous dof of the same joint, or the parent joint's final frame).
  Joint parent(Joint joint) const { return m_parent[index(joint)]; }  // Foot: its own parent
  int firstDof(Joint joint) const { return m_first_dof[index(joint)]; }
  int dofCount(Joint joint) const { return m_dof_count[index(joint)]; }
  Joint jointOfDof(int dof) const { return m_joint_of_dof[dof]; }
  const Eigen::Vector3d& axisLocal(int dof) const { return m_axis[dof]; }
  // Calibration offset from the parent joint to this joint, in the parent's frame.
  const Eigen::Vector3d& offset(Joint joint) const { return m_offset[index(joint)]; }
  const Eigen::Vector3d& neckToHead() const { return m_neck_to_head; }
  const Eigen::Vector3d& neckToShoulder(Side side) const {
    return m_neck_to_shoulder[static_cast<int>(side)];
  }
  const Eigen::Vector3d& hangingUpperArm(Side side) const {
    return m_hanging_upper_arm[static_cast<int>(side)];
  }
  const Eigen::Vector3d& forward() const { return m_forward; }
  const BodyModelOptions& options() const { return m_options; }
  // Bit d set when dof d moves the joint (it lies on the path from the foot).
  unsigned dofsMoving(Joint joint) const { return m_moving[index(joint)]; }

  // The mass points, rigid on their carrier joints' frames; masses normalised to sum 1.
  int massPointCount() const { return m_mass_count; }
  Joint massCarrier(int point) const { return m_mass_carrier[point]; }
  const Eigen::Vector3d& massOffset(int point) const { return m_mass_offset[point]; }  // carrier frame
  const Eigen::Vector3d& massShift(int point) const { return m_mass_shift[point]; }    // world, constant
  // The calibration forward direction (horizontal, unit) times the subject height, metres:
  // what centreOfMass(p_W, points, forward_W) needs to reproduce this model's CoM.
  const Eigen::Vector3d& forwardScaled() const { return m_forward_scaled; }
  double massFraction(int point) const { return m_mass_fraction[point]; }

 private:
  void setUpPelvis(const MassPoints& points);

  Skeleton m_skeleton;
  BodyModelOptions m_options;
  BodyVector m_rest_q;
  Eigen::Vector2d m_rest_com_xy;
  std::array<Joint, kJointCount> m_parent{};
  std::array<int, kJointCount> m_first_dof{};
  std::array<int, kJointCount> m_dof_count{};
  std::array<Joint, kBodyDofs> m_joint_of_dof{};
  std::array<Eigen::Vector3d, kBodyDofs> m_axis{};
  std::array<Eigen::Vector3d, kJointCount> m_offset{};
  std::array<unsigned, kJointCount> m_moving{};
  BodyMassModel m_mass_model = BodyMassModel::FullBody;
  int m_mass_count = 0;
  std::array<Joint, kMaxMassPoints> m_mass_carrier{};
  std::array<Eigen::Vector3d, kMaxMassPoints> m_mass_offset{};
  std::array<Eigen::Vector3d, kMaxMassPoints> m_mass_shift{};
  Eigen::Vector3d m_forward_scaled = Eigen::Vector3d::Zero();
  std::array<double, kMaxMassPoints> m_mass_fraction{};
  std::array<double, kTrunkDofs> m_head_factor{};
  Eigen::Vector3d m_rest_pelvis = Eigen::Vector3d::Zero();
  Eigen::Vector3d m_back_from_pelvis = Eigen::Vector3d::Zero();
  std::array<PelvisStage, kPelvisStages> m_stages{};
  MassPoints m_segment_points;
  std::array<int, kMaxMassPoints> m_mass_stages{};
  std::array<Eigen::Vector3d, 2> m_neck_to_shoulder{};       // calibration, per side
  std::array<Eigen::Vector3d, 2> m_hanging_upper_arm{};      // calibration upper-arm direction
  Eigen::Vector3d m_forward = Eigen::Vector3d::UnitX();      // calibration forward, unit
  Eigen::Vector3d m_neck_to_head = Eigen::Vector3d::Zero();  // calibration, world = neck frame
};

// Mutable FK results for one posture (the workspace). Fixed size: never allocates.
struct BodyKinematics {
  BodyVector q = BodyVector::Zero();
  std::array<Eigen::Vector3d, kJointCount> p_W{};   // joint centres, world, metres
  std::array<Eigen::Matrix3d, kJointCount> R_W{};   // joint frames after their dofs
  std::array<Eigen::Vector3d, kBodyDofs> axis_W{};  // each dof's rotation axis, world, unit
  // The neck -> head segment's own chain (BodyModelOptions::neck_lean): trunk dof d turns it by
  // headDofFactor(d) x its angle about head_axis_W[d].
  std::array<Eigen::Vector3d, kTrunkDofs> head_axis_W{};
  // Per side: the clavicle's elevation (radians) and d(shoulder centre)/d(that side's three
  // shoulder dofs), world; the whole arm moves with the shoulder centre.
  std::array<double, 2> clavicle_elevation{};
  std::array<Eigen::Vector3d, 2> clavicle_lift{};  // shoulder centre minus its place on the rigid thorax
  std::array<Eigen::Matrix3d, 2> clavicle_jacobian{};
  std::array<Eigen::Vector3d, kMaxMassPoints> mass_W{};
  Eigen::Vector3d com_W = Eigen::Vector3d::Zero();  // whole-body centre of mass, metres
  // A cache, not a result: each dof's own rotation (about its local axis by its angle from the
  // calibration posture), recomputed by the kinematics only when axis or angle changed bit for
  // bit. The PIK's balance corrector moves the trunk alone: the arms' sines and cosines repeat.
  struct DofTurn {
    Eigen::Vector3d axis = Eigen::Vector3d::Zero();
    double angle = std::numeric_limits<double>::quiet_NaN();
    Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
  };
  std::array<DofTurn, kBodyDofs> dof_turn{};
  // The same for the Pelvis layout's heading: the rotation about +z by pelvis_yaw and the
  // pelvis' forward direction, recomputed only when pelvis_yaw changed (it changes with the feet).
  struct HeadingTurn {
    double yaw = std::numeric_limits<double>::quiet_NaN();
    Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
    Eigen::Vector3d forward = Eigen::Vector3d::UnitX();
  };
  HeadingTurn heading_turn{};

  // Pelvis layout. Inputs the FK reads, set by the solver from the feet before solving: where
  // each leg's ankle goes (indexed by Side) and the pelvis heading about +z (radians).
  std::array<Eigen::Vector3d, 2> ankle_goal_W{};
  double pelvis_yaw = 0.0;
  // Results: the pelvis centre (mid-point of the hips), the trunk's rotation stages (axis and
  // pivot, world; kPelvisStages in pelvis FK order), each leg's d knee / d hip (3x3, the
  // two-bone chain's derivative with the ankle fixed) and whether its ankle was out of reach.
  Eigen::Vector3d pelvis_W = Eigen::Vector3d::Zero();
  Eigen::Matrix3d R_pelvis = Eigen::Matrix3d::Identity();
  std::array<Eigen::Vector3d, 6> stage_axis_W{};
  std::array<Eigen::Vector3d, 6> stage_pivot_W{};
  std::array<Eigen::Vector3d, 6> head_stage_axis_W{};  // the head chain's own stage axes
  std::array<Eigen::Matrix3d, 2> knee_jacobian{};
  std::array<bool, 2> leg_out_of_reach{};

  const Eigen::Vector3d& position(Joint joint) const { return p_W[index(joint)]; }
};

// Forward kinematics at q (BodyDof order: radians, the Pelvis layout's translations metres):
// VirtualFoot: the 11 joints above the legs; Pelvis: all 17, the legs two-bone from the hips to
// kin.ankle_goal_W with the pelvis turned by kin.pelvis_yaw (set those first). The dof axes and
// the CoM. The neck is rigid on the thorax; the head leans by neck_lean of the trunk's lean
// about the neck; each shoulder centre rises on its clavicle with the arm's elevation (so the
// neck is the mid-shoulder point only while neither clavicle is raised). No allocation, no throw.
void forwardKinematics(const BodyModel& model, const BodyVector& q, BodyKinematics& kin);

// Whether a Jacobian carries the clavicle's coupling (an arm's elevation lifts its shoulder).
// Exact = the derivative of forwardKinematics; WithoutClavicle treats the shoulder as fixed
// on the thorax over the step (what the PIK's wrist and shoulder tasks steer with).
enum class ClavicleColumns : int { Exact = 0, WithoutClavicle };

// Analytic Jacobian of a joint centre's world position w.r.t. q (3x15, m/rad), from a
// kinematics workspace already filled at that q. Columns of dofs not moving it are 0.
void pointJacobian(const BodyModel& model, const BodyKinematics& kin, Joint joint, PointJacobian& J,
                   ClavicleColumns clavicle = ClavicleColumns::Exact);

// Analytic Jacobian of the whole-body CoM (3x15, m/rad): mass-weighted point Jacobians (with
// the full-body masses the arm dofs move it too).
void comJacobian(const BodyModel& model, const BodyKinematics& kin, PointJacobian& J);

// Copies positions, orientations and CoM into a Posture (solver = Numeric, valid = true); the
// VirtualFoot body's legs are placed under its rigid lower body (legs.h), the Pelvis body's are
// its own. Leaves posture.stats alone.
void fillPosture(const BodyModel& model, const BodyKinematics& kin, Posture& posture);

}  // namespace reachlab::ik
