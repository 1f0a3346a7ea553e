// The analytic IK of paper §5: trunk placed from head, CoG and hands, then each arm in closed
// form (align, law of cosines, swivel sampled against a shoulder Euler mid-range cost).
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <string>
#include <vector>

#include "reachlab/ik/body_mass.h"
#include "reachlab/ik/posture_solver.h"
#include "reachlab/ik/skeleton.h"
#include "reachlab/ik/support.h"

namespace reachlab::ik {

// Shoulder rotation relative to the trunk, as Euler angles R = Ry(a0)·Rx(a1)·Rz(a2) in the
// trunk's calibration axes (x forward, y left, z up), identity in the calibration posture:
//   a0 about the lateral axis (negative = flexion, arm forward/up), a1 about the forward axis
//   (positive = abduction), a2 about the upper-arm axis (twist). Written for the left arm; the
//   right arm uses the mirror image through the sagittal plane, so the same numbers apply.
// The y-x-z order puts the gimbal lock at ±90° abduction (arm horizontal sideways) rather than
// at forward reaching, the workbench's common posture.
struct ShoulderEulerLimits {
  std::array<double, 3> min = {-3.1, -0.6, -1.6};
  std::array<double, 3> max = {1.0, 1.5707963267948966, 1.6};
};

// How the trunk and lower body are placed from the head, CoG and hand goals.
enum class AnalyticTrunkModel : int {
  // Paper §5.1: one rigid body, longitudinal axis L = normalise(head − CoG), lateral axis from
  // the hands, translated so the head sits on the head goal.
  Paper = 0,
  // The IK body's own trunk: the lower body tilts at the virtual foot (kept on the floor at its
  // calibration place), the back and thorax lean above it and the neck leans less (the eyes
  // stay level), so that the head lies on the head goal and the whole-body CoM (BalanceMasses,
  // arms included) on the CoG. The hands turn the thorax only while they are mirror images of
  // each other across the trunk (a bimanual task): one hand reaching alone says nothing about
  // the trunk's twist.
  Balanced,
};
inline constexpr std::array<const char*, 2> kAnalyticTrunkModelNames = {"paper", "balanced"};

// The balanced trunk weighs the whole body segment by segment (SegmentMasses, body_mass.h, as the
// numeric IK's Pelvis body): pelvis, abdomen, thorax, head, arms and both legs, each leg solved
// two-bone from its hip to its ankle inside the fit, so the knees coming forward in a squat carry
// the thighs' mass ahead of the ankles.
struct AnalyticSettings {
  // Trunk orientation from head and CoG (§5.1). Off: the paper's "hand attraction only"
  // variant, where the trunk keeps its calibration orientation and only follows the head
  // (Balanced: the lower body stays upright and the back and thorax lean to the head).
  bool use_cog = true;
  AnalyticTrunkModel trunk_model = AnalyticTrunkModel::Balanced;
  // Transversal axis T = normalise(w·Ĥ + (1 − w)·lateral), Ĥ the unit horizontal right-hand −
  // left-hand vector, lateral the current body lateral axis (pointing to the subject's right).
  double trunk_hand_weight = 0.5;
  // Balanced: the hands' weight w is scaled by exp(−(a / scale)²), a the hands' asymmetry across
  // the trunk (difference of their heights along the trunk axis and of their distances from it),
  // metres.
  double hand_symmetry_scale = 0.08;
  // Balanced: the neck → head segment leans by this fraction of the thorax's lean (people keep
  // the eyes level when they bend; 1 = head rigid on the thorax, as the paper's trunk). Chosen
  // on the tuning subset (evaluate --suite, 10 click seeds, analytic mean of the nine columns):
  // 0.25 / 0.45 / 0.65 / 0.75 / 0.85 / 1 gave 23.75 / 20.00 / 18.48 / 18.25 / 18.36 / 19.04 mm
  // (docs/results-history.md, "How far the head leans with the trunk").
  double neck_lean = 0.75;
  // Balanced: where the whole-body CoM is put in the horizontal plane, between the measured CoG
  // (0) and the support point (1: static balance, as the numeric IK's CoM task). The frontal
  // stereo pair sees the silhouette centroid's depth poorly, and the centroid weighs the body
  // by its image area, not its mass: leaning or holding the arms in front moves it 5–7 cm ahead
  // of the true CoM, which a standing person keeps over the feet; an arm raised sideways (thin,
  // so large in the image for its mass) moves it 2.5–4 cm further to that side than the true
  // CoM, and a CoG taken as measured sideways over-tilts the thorax (the hanging arm's shoulder
  // 3 cm low on a lateral reach). The support point is where the CoM stands in the calibration
  // posture, as the numeric IK's balance goal: a standing person's CoM lies a few centimetres in
  // front of the ankles (the virtual foot under the back put the hips 2 cm behind a performer
  // balancing like that). 0.9 since the support point moved there, measured on the built-in
  // motions with vision goals: 0.8 left the centroid's forward bias in the hips, which then
  // missed forward-reach's behind-cube contact at 640x480 (0 % recall); 0.9 gives 93 % with all
  // shoulders <= 26 mm; 1.0 gives 100 % recall but 90 % precision and lateral-reach's shoulder
  // at 28.6 mm.
  double support_weight = 0.9;
  // Balanced: the same pull sideways (along the calibration lateral axis), a fraction in [0, 1],
  // where the frontal
  // pair measures the centroid well and a weight shift from one leg to the other moves the CoM
  // 5–10 cm: support_weight there holds the hips over the calibration stance through a shift.
  // 0 chosen on the tuning subset
  // with the segment masses (worst tuning CoM / pelvis for 0.9, 0.6, 0.3, 0.15, 0: 64.7 / 115.4,
  // 48.4 / 86.4, 33.0 / 58.7, 26.0 / 46.1, 25.9 / 44.3 mm; docs/results-history.md): the sideways
  // centroid is trusted as measured, and a sideways-raised arm's area in it goes through (the
  // held-out far-lateral-reach's pelvis 42 → 62 mm).
  double lateral_support_weight = 0.0;
  // Balanced: the planted feet lead the CoM goal forward. The standing support point is a prior;
  // the feet on the floor are not. When the trunk balanced on the CoM goal puts the hips beyond
  // the legs' reach of the planted ankles (the hips held back while the person leans onto the
  // balls of the feet: the ankles then hang off the floor), the legs' forward miss moves the next
  // frame's CoM goal along the heading by leg_lead_gain of it, leg_lead_leak of the shift going
  // each frame, within the support polygon. 0 / 0: off. The leak 0.05 chosen on the tuning subset,
  // ten click seeds (docs/results-history.md): analytic tuning mean 20.90 mm off, 18.43 at 1 / 0.1,
  // 18.01 at 2 / 0.1, 17.81 at 2 / 0.05, 17.90 at 2 / 0.02. The gain again with the PIK's facing
  // mirror test and girdle margin in (leak 0.05): 17.88 at 2, 17.77 at 3, 17.71 at 4, 17.70 at 6,
  // 17.69 at 8; 4, the smallest within 0.05 mm of the best (held out 24.65 at 2, 24.30 here).
  double leg_lead_gain = 4.0;
  double leg_lead_leak = 0.05;
  // Balanced: with a measured pelvis (EffectorGoals::pelvis_W) the balanced trunk's forward
  // residual is this share the pelvis's miss and the rest the CoM's (balanceResidual); 0: off.
  double pelvis_weight = 1.0;
  // Balanced: largest tilt of the lower body from upright, and of the thorax sideways or
  // backward, radians.
  double max_trunk_tilt = 1.0;
  // Balanced: largest forward flexion of the thorax from upright, radians. A bow to a low shelf
  // or the floor flexes the trunk 70–100° (hips and spine together); 1.6 rad ≈ 92°.
  double max_trunk_flexion = 1.6;
  // Balanced: the pelvis' share of the thorax's forward flexion (hip flexion: the pelvis turns
  // about the hips' mid-point, which stay over the legs), the lumbar segment taking half of the
  // rest on top of the pelvis. A bend from the hips is mostly hip flexion: the lumbar spine gives
  // 40–60° of a full forward bend, the hips 50–70° (lumbopelvic rhythm; Esola et al. 1996, Spine
  // 21:71). 0 = the pelvis stays upright (the back bends half of the thorax's lean). Chosen on the
  // tuning subset (docs/results-history.md).
  double pelvis_flexion_share = 0.55;
  SegmentMasses segment_masses;
  double swivel_coarse_step = 0.1;      // radians, over the full turn
  double swivel_fine_step = 0.01;       // radians, around the best coarse sample
  double swivel_fine_half_range = 0.1;  // radians: refine within [S − h, S + h]
  // How many of the best coarse local minima S are refined. The paper refines one; near the
  // shoulder's gimbal lock the global minimum often lies in the second basin, so we refine two
  // (20 more candidates per arm). 1 to 4.
  int swivel_refined_minima = 2;
  ShoulderEulerLimits shoulder_limits;  // radians
  // Elbow flexion range, radians (0 = straight). 2.70 (155°) as the numeric IK's anatomical
  // limit (JointLimits::anatomical: active ~150°, passive ~160°); at 2.6 (149°) a hand on the
  // cheek (hands-cross-face) was out of the analytic arm's reach in 43 of 271 frames.
  double elbow_min = 0.0;
  double elbow_max = 2.70;
  // Weight of the squared limit violation (normalised by the half range) in the swivel cost:
  // large, so a swivel inside the limits always wins when one exists.
  double limit_penalty = 1e6;
  // A wrist farther than this from its goal after the solve reports Unreachable (metres).
  double reach_tolerance = 1e-4;
  MassDistribution masses;
  // Observed elbow (EffectorGoals::elbow_*, the silhouette cue): the swivel cost gains
  // confidence · |elbow(ψ) − observed|² / σ², minus its minimum over ψ. σ in metres: small
  // against the elbow's circle (radius up to ~0.25 m) so a confident cue decides the swivel,
  // while the limit penalty still keeps the shoulder inside its range.
  double elbow_goal_sigma = 0.05;
  // Balanced: the clavicle's elevation at the sternoclavicular joint (taken at the neck joint,
  // the mid-shoulder point) per radian of humerothoracic elevation (the upper arm's angle from
  // its hanging calibration direction), the shoulder girdle's share of raising the arm. In
  // vivo the clavicle elevates nearly linearly with the humerus, 11–15° by full elevation
  // (Ludewig et al. 2004, JOSPT 34:140), about 0.1 per unit of elevation past the setting
  // phase below, lifting the shoulder joint by 2–3 cm on an arm raised sideways; without it a
  // raised arm's shoulder sits too low and the shoulder → wrist distance comes out wrong, which
  // bends a straight arm. The elevation follows the previous frame's upper arm (no second arm
  // solve). Clavicle retraction (15–29° in the same study) is not modelled. 0 = the shoulders
  // rigid on the thorax. The paper's trunk has none.
  double clavicle_elevation_ratio = 0.1;
  // Below this humerothoracic elevation (radians) the clavicle stays: the "setting phase" of
  // the first ~30° of abduction, where the scapula and clavicle hardly move (Inman et al. 1944);
  // a hanging arm beside a leaning trunk does not lift its shoulder.
  double clavicle_onset = 0.5235987755982988;
};

// Empty when the settings are usable, else a message naming the first bad field.
std::string validateAnalyticSettings(const AnalyticSettings& settings);

// The per-arm state kept between frames, in the trunk's calibration axes.
struct AnalyticArmState {
  Eigen::Matrix3d R_TS = Eigen::Matrix3d::Identity();  // shoulder rotation rel. calibration
  double flexion = 0.0;                                // elbow, radians
  double swivel = 0.0;                                 // radians, about shoulder→wrist
  std::array<double, 3> euler{};                       // ShoulderEulerLimits convention
};

class AnalyticSolver final : public PostureSolver {
 public:
  // Throws std::invalid_argument naming the field when the settings are invalid. Allocates
  // the swivel sample tables here (and only here).
  explicit AnalyticSolver(const Skeleton& skeleton, const AnalyticSettings& settings = {});

  SolverKind kind() const override { return SolverKind::Analytic; }
  void reset() override;
  // See PostureSolver::solve. Status: Converged; Unreachable (a wrist goal out of reach or only
  // reachable outside the joint limits: that arm is stretched/clamped toward it); Singular
  // (head on the CoG or another degenerate trunk input: previous orientation kept, rest
  // solved); InvalidInput (a non-finite goal: nothing changes). An absent wrist keeps that
  // arm's previous posture relative to the trunk; an absent head keeps the trunk where it was.
  const Posture& solve(const EffectorGoals& goals) override;
  const Posture& posture() const override { return m_posture; }

  const AnalyticSettings& settings() const { return m_settings; }
  const Skeleton& skeleton() const { return m_skeleton; }
  const AnalyticArmState& armState(Side side) const { return m_arm[static_cast<int>(side)]; }

  // The swivel cost of paper §5.2 for one arm and one wrist goal, at swivel angle psi, exposed
  // so tests can compare the sampled search with brute force. goal_T: wrist goal relative to
  // the shoulder in the trunk's calibration axes, metres. Returns the cost (dimensionless).
  double swivelCost(Side side, const Eigen::Vector3d& goal_T, double psi) const;
  // The swivel the sampled search picks for that goal (radians in [0, 2π)).
  double searchSwivel(Side side, const Eigen::Vector3d& goal_T) const;

  // Shoulder Euler angles (ShoulderEulerLimits convention) of a shoulder rotation R_TS given
  // in the trunk's calibration axes.
  static std::array<double, 3> shoulderEuler(Side side, const Eigen::Matrix3d& R_TS);

 private:
  struct ArmFrame;
  struct ArmSolution;
  struct ElbowTerm;
  ArmFrame armFrame(Side side, const Eigen::Vector3d& goal_T) const;
  double searchSwivel(Side side, const ArmFrame& frame, double* best_cost,
                      const ElbowTerm* elbow = nullptr) const;
  // elbow_T: the observed elbow relative to the shoulder in the trunk's calibration axes.
  ArmSolution solveArm(Side side, const Eigen::Vector3d& goal_T, const ElbowGoal* elbow_T = nullptr) const;
  void placeArm(Side side);
  bool solveArms(const EffectorGoals& goals);  // both arms onto their goals; true: a wrist short of it
  void placeTrunk();
  // Balanced: sets m_clavicle and m_R_clavicle from the current upper-arm directions of the
  // arms that have a wrist goal (the others keep theirs).
  void updateClavicles(const EffectorGoals& goals);
  // A shoulder on the thorax rotated by R (world ← calibration axes) about the neck p_neck,
  // with its clavicle's elevation.
  Eigen::Vector3d shoulderOnThorax(Side side, const Eigen::Matrix3d& R, const Eigen::Vector3d& p_thorax,
                                   const Eigen::Vector3d& p_neck) const;
  // The trunk solves: each sets m_R_lower, m_R_back, m_R_WT, m_R_neck and m_head_W and returns
  // Converged or Singular (degenerate input: previous trunk kept).
  SolveStatus solveTrunkPaper(const EffectorGoals& goals);
  SolveStatus solveTrunkBalanced(const EffectorGoals& goals);
  // The standing support point (the calibration CoM, x y) where the feet stand now.
  Eigen::Vector2d standingComOverFeet() const;
  // After the solve (the legs stood on the feet): the next frame's forward CoM-goal shift from the
  // supporting legs' miss of their ankles (AnalyticSettings::leg_lead_gain).
  void leadTheComByTheLegs();
  // Balanced: where the arms' mass sits during the trunk fit. Each elbow is held relative to
  // its shoulder; each wrist is either fixed in the world (its goal) or held relative to the
  // shoulder (no goal: the arm keeps its posture relative to the trunk).
  struct ArmMassInput {
    std::array<Eigen::Vector3d, 2> elbow_from_shoulder{};
    std::array<Eigen::Vector3d, 2> wrist{};  // world, or relative to the shoulder
    std::array<bool, 2> wrist_in_world{};
  };
  ArmMassInput armMassInput(const EffectorGoals& goals) const;
  // Balanced: the thorax twist (m_twist) one filter step toward the hands' direction.
  void updateTwist(const EffectorGoals& goals, const Eigen::Matrix3d& R_thorax, const Eigen::Vector3d& up);
  // Balanced: the trunk joints (foot to shoulders, before the head shift) for the lower-body tilt
  // x.head(2) and the thorax tilt x.tail(2) (rotation vectors about horizontal axes, radians).
  void balancedTrunk(const Eigen::Vector4d& x, std::array<Eigen::Vector3d, kJointCount>& p) const;
  // Balanced: the hips' mid-point on the legs tilted by R_lower about p's Foot, the pelvis turned
  // by R_pelvis about that point; writes Back and both hips into p.
  void placePelvis(const Eigen::Matrix3d& R_lower, const Eigen::Matrix3d& R_pelvis,
                   std::array<Eigen::Vector3d, kJointCount>& p) const;
  // Balanced: the thorax tilt x clamped to the flexion and tilt limits; true when it was.
  bool clampThoraxTilt(Eigen::Vector2d& x) const;
  // The posture's CoM: the balanced trunk's whole body (segment masses), the paper trunk's
  // trunk-only masses.
  Eigen::Vector3d postureCom() const;
  // Balanced: the whole-body CoM (segment masses) of joint positions p (all joints read).
  Eigen::Vector3d balancedCom(const std::array<Eigen::Vector3d, kJointCount>& p) const;
  // Balanced: the head's and the CoM's horizontal misses (world x, y; head then CoM), metres.
  // With a measured pelvis (m_balance_pelvis) the CoM's miss along the heading gives way, by
  // pelvis_weight, to the pelvis's.
  Eigen::Vector4d balanceResidual(const Eigen::Vector4d& x, const Eigen::Vector3d& head_W,
                                  const Eigen::Vector3d& cog_W, const ArmMassInput& arms) const;

  Skeleton m_skeleton;
  AnalyticSettings m_settings;
  // Calibration geometry in the trunk frame, relative to the head centre.
  std::array<Eigen::Vector3d, kJointCount> m_rest_from_head{};
  Eigen::Matrix3d m_rest_axes = Eigen::Matrix3d::Identity();  // columns: forward, left, up (L)
  Eigen::Vector3d m_rest_forward = Eigen::Vector3d::UnitX();
  // The balanced trunk's mass points and their forward offset (height × m_rest_forward), fixed
  // by the settings and skeleton: built once, not in every Newton residual.
  MassPoints m_balance_points;
  Eigen::Vector3d m_balance_forward_W = Eigen::Vector3d::Zero();
  // This solve's measured pelvis (x, y; EffectorGoals::pelvis_W) and the feet's heading.
  std::optional<Eigen::Vector2d> m_balance_pelvis;
  Eigen::Vector2d m_balance_heading = Eigen::Vector2d::UnitX();
  Eigen::Vector3d m_rest_up = Eigen::Vector3d::UnitZ();         // trunk longitudinal axis L
  Eigen::Vector2d m_standing_com_xy = Eigen::Vector2d::Zero();  // balanced CoM at calibration, (x, y)
  Eigen::Vector3d m_rest_right = -Eigen::Vector3d::UnitY();     // lateral axis, to the right
  // Balanced: the horizontal axis a forward flexion turns about (the rest left axis, unit), and
  // the hips' rest mid-point the pelvis turns about.
  Eigen::Vector2d m_flexion_axis = Eigen::Vector2d::UnitY();
  // Balanced: the horizontal direction the knees bend toward (the calibration forward).
  Eigen::Vector3d m_knee_forward = Eigen::Vector3d::UnitX();
  Eigen::Vector3d m_rest_hip_mid = Eigen::Vector3d::Zero();
  std::array<Eigen::Vector3d, 2> m_a0{}, m_f0{}, m_g0{};  // rest upper-arm frame per side
  std::array<double, 2> m_reach_min{}, m_reach_max{};
  // cos/sin of the coarse samples k·step and of the fine offsets j·fine_step, j = ±1..±m.
  std::vector<double> m_coarse_cos, m_coarse_sin, m_fine_cos, m_fine_sin;
  // Workspace of the search (costs, fine candidates): one solver object per thread.
  mutable std::vector<double> m_coarse_cost, m_fine_cand_cos, m_fine_cand_sin, m_fine_cost;

  Eigen::Matrix3d m_R_WT = Eigen::Matrix3d::Identity();      // thorax (and head) rel. calibration
  Eigen::Matrix3d m_R_lower = Eigen::Matrix3d::Identity();   // foot → back segment
  Eigen::Matrix3d m_R_pelvis = Eigen::Matrix3d::Identity();  // balanced: the pelvis (hip flexion)
  Eigen::Matrix3d m_R_back = Eigen::Matrix3d::Identity();    // back → thorax segment
  Eigen::Matrix3d m_R_neck = Eigen::Matrix3d::Identity();    // neck → head segment
  // Balanced: the inverse of the residual's Jacobian in the calibration posture, for the full
  // fit and for the head-only fit (no CoG): the fallback when the Jacobian at the frame's warm
  // start is singular.
  Eigen::Matrix4d m_balance_step = Eigen::Matrix4d::Zero();
  Eigen::Matrix2d m_head_only_step = Eigen::Matrix2d::Zero();
  Eigen::Vector4d m_balance_x = Eigen::Vector4d::Zero();  // last tilts, the warm start
  double m_twist = 0.0;  // balanced: thorax twist about its axis from the untwisted tilt, radians
  Eigen::Vector3d m_head_W = Eigen::Vector3d::Zero();
  std::array<AnalyticArmState, 2> m_arm{};
  // Balanced: each clavicle's elevation this frame (radians) and its rotation in the trunk's
  // calibration axes, applied to the shoulder about the neck joint.
  std::array<double, 2> m_clavicle{};
  std::array<Eigen::Matrix3d, 2> m_R_clavicle{Eigen::Matrix3d::Identity(), Eigen::Matrix3d::Identity()};
  // Where the feet stand (the calibration stance until foot goals move them): the legs end there.
  FeetState m_feet;
  ForwardLead m_leg_lead;  // of the CoM goal (AnalyticSettings::leg_lead_gain)
  Posture m_posture;
};

}  // namespace reachlab::ik
