// The numeric prioritized IK of paper §6 on the 15-dof body: Table 1's hierarchy (CoM over the
// foot > wrists > shoulders > joint-space attraction to the rest posture) with the §6.3 observer.
#pragma once

#include <algorithm>
#include <array>

#include <memory>
#include <string_view>
#include <utility>
#include <vector>

#include "reachlab/ik/body_model.h"
#include "reachlab/ik/posture_solver.h"
#include "reachlab/ik/prioritized_ik.h"
#include "reachlab/ik/support.h"

namespace reachlab::ik {

struct PikTaskSettings {
  double damping;         // λ, metres
  double max_error_norm;  // validity domain: the error is cut to this length per step, metres
};

// §6.3: an arm within `extension_threshold` of full extension whose wrist goal lies within
// `direction_threshold` of the shoulder→wrist line and closer than the arm length cannot flex
// to first order; the observer replaces the elbow's rest attraction by a flexion increment.
struct PikObserverSettings {
  bool enabled = true;
  double extension_threshold = 0.0349;  // 2°, elbow flexion below which the arm is "extended"
  // Angle between shoulder→goal and shoulder→wrist. The paper uses 10°; our default (π: any
  // direction) also frees elbows locked at full extension by goals off that line, which
  // lifts cold-start convergence from 94.8 % to 97.5 % (tests/ik/pik_convergence_test.cpp).
  double direction_threshold = 3.1416;
  double flexion_increment = 0.15;  // rad per step in the joint-space vector
};

// An optional extra point task: Joint::Head follows the vision head goal (rows dropped when
// absent); any other joint is attracted to its calibration position. Wrists are not allowed
// (they are level-2 tasks already).
struct PikExtraTask {
  Joint joint = Joint::Head;
  // 0 = CoM level, 1 = wrists, 2 = shoulders, 3.. below them, whatever the hierarchy (the
  // ReachLab facing level sits between 1 and 2 and takes no extra tasks).
  int level = 1;
  PikTaskSettings task{0.03, 0.1};
  bool counts_for_convergence = true;  // its error must reach the tolerance for "converged"
};

// Which task hierarchy the solver stacks (PikSettings::hierarchy).
enum class PikHierarchy : int {
  // Paper Table 1: CoM (x, y) over the foot > wrists > shoulders to their calibration
  // location > joint-space attraction to the rest posture. Head goal unused.
  Paper = 0,
  // ReachLab default: CoM > wrists > trunk: the vision head goal's (x, y) (1–3 mm accurate;
  // the paper leaves it unused) and the thorax facing two-handed work (twist toward the perpendicular of
  // the hands, only while both hands work in front) > shoulders to calibration > rest
  // attraction. The head fixes the trunk's lean and the facing task its twist, neither of
  // which the paper's goals observe: with truth goals its shoulders stay at their calibration
  // spots while the performer leans or turns (docs/results-history.md, "PIK task hierarchy").
  ReachLab = 1,
};
inline constexpr std::array<const char*, 2> kPikHierarchyNames = {"paper", "reachlab"};  // by value
std::string_view hierarchyName(PikHierarchy hierarchy);  // "paper", "reachlab"

// The ReachLab thorax-facing task: when both wrist goals lie in front of the neck by at least
// `min_forward` (full weight from `full_forward`) and at least `min_separation` apart, the
// thorax twist is attracted to the yaw of the horizontal perpendicular of left − right wrist
// (the paper's analytic IK orients its trunk by the same hand vector, §5.1).
struct PikFacingSettings {
  double min_forward = 0.12;     // metres in front of the neck, along the facing direction
  double full_forward = 0.25;    // metres: full weight from here
  double min_separation = 0.15;  // metres between the wrists, horizontally
  double damping = 0.1;          // λ of the 1-row twist task, radians
  double max_error = 0.1;        // radians per step
  // Only while the hands mirror each other across the trunk axis: the weight falls as
  // exp(-(a / symmetry_scale)^2) of their asymmetry a (height and distance from the axis, metres),
  // as the analytic's twist (AnalyticSettings::hand_symmetry_scale). 0 = no such test. Chosen on
  // the tuning subset (ten seeds, PIK5 mean of the nine columns): off 22.33 mm, 0.02 19.54, 0.03
  // 19.33, 0.04 19.14, 0.05 19.17, 0.06 19.15, 0.08 19.62, 0.16 22.17 (held out 27.74 off,
  // 27.51 at 0.05); the facing task removed altogether: 23.08.
  double symmetry_scale = 0.05;
};

// VirtualFoot: foot 1, back and thorax 0.1, arms 1 (BodyDof order). Pelvis: the pelvis'
// translations 1 per metre, back, spine and thorax 0.1, arms 1.
BodyVector defaultJointWeights(BodyLayout layout = BodyLayout::VirtualFoot);

// Step budgets a solver accepts: far beyond any useful budget (the paper compares 1 to 20),
// small enough that a frame always ends (tolerance 0 never stops early).
inline constexpr int kMaxPikSteps = 1000;
inline constexpr int kMaxPikColdStartSteps = 10000;

struct PikSettings {
  PikHierarchy hierarchy = PikHierarchy::ReachLab;
  // ReachLab: the vision head goal's horizontal (x, y) on the trunk level (the Pelvis body: x, y, z). Not
  // counted for convergence (the rigid model head cannot always reach it), so the early stop still means
  // "wrists and CoM met".
  PikTaskSettings head{0.03, 0.1};
  // ReachLab, Pelvis body: how far (metres) the head goal's height may stray from the standing head
  // (the calibration stance's, over the ankles where they stand) before it counts as a knee bend or a
  // rise. The head task's height goal is standing + d³ / (d² + n²) for a goal d above standing: a
  // millimetre of vision bias or click error is all but ignored, a squat's decimetres are followed
  // (3n: 90 %, 10n: 99 %). Without it a 1 mm high vision head lifted the pelvis 1–2 mm, and a hanging
  // arm (wrist held on level 1) had to straighten: its elbow moved 20–25 mm (arm-flex, elbow-sweep).
  // 0 = the raw goal height.
  double head_height_noise = 0.01;
  PikFacingSettings facing;  // ReachLab: thorax twist toward two-handed work
  int steps = 5;             // convergence steps per frame (1..kMaxPikSteps) (paper compares 1, 5, 10, 20)
  // The first solve after construction or reset() has no previous posture to track from: it
  // may take up to this many steps (early stop as usual; never fewer than `steps`). From the
  // calibration posture 5 steps left the imaginary box's first frame 15 mm off both wrist goals
  // (all later frames 0.15 mm); one frame of ~30 steps costs ~0.13 ms once.
  int cold_start_steps = 30;
  double tolerance = 0.0005;  // metres: converged when CoM (x, y), wrists and counted extras are within
  // Early stop when the summed error changes by less than this between steps (the paper's
  // "sum of the errors reaches a constant value"), metres. 0 disables it.
  double stall_threshold = 1e-6;
  // Balance corrector: when the CoM (x, y) error after a step's FK still exceeds this, a
  // CoM-only step (limits kept) follows in the same iteration. A first-order step leaves
  // ≈ r_h³ / (2 r_z²) of an offset r_h (1 mm for 12 cm); this removes it. 0 disables.
  double balance_correction_threshold = 0.0002;
  // Whole-body masses only: sideways, the balance task leaves the CoM free within this distance
  // of its calibration point (metres; 0 = strict). A standing stance is wide: people raise an
  // arm sideways (3 cm of CoM) without shifting the hips, and the strict goal pushed the hips
  // away until a lateral reach became unreachable (head 50 mm, wrist 4.8 mm off its goal with
  // true goals). Forward it stays strict: the feet are short, a forward reach moves the hips back.
  double balance_lateral_tolerance = 0.04;
  // ReachLab (Pelvis body): where balance puts the CoM, from the feet and the measured CoG
  // (support.h). The Paper hierarchy keeps the calibration CoM (Table 1).
  BalanceTargetSettings balance_target;
  PikTaskSettings com{0.002, 0.5};
  // ReachLab: each leg's hip-to-ankle distance kept within the body's leg extension range
  // (BodyModelOptions::min/max_leg_extension): a one-sided constraint on the CoM level, one
  // leg's row per step, that of the leg the step would carry farthest outside the range.
  PikTaskSettings leg{0.002, 0.05};
  PikTaskSettings wrist{0.01, 0.15};
  // Pelvis body: a wrist goal farther from the model's shoulder than its arm is met by the wrist
  // at arm's length toward it (on the wrists' level), and what neither the arm nor the girdle can
  // reach (the excess beyond kGirdleReach) is asked of the shoulder on the trunk level (in the null
  // space of balance, the wrists and the head); the posture's shoulder is then carried up to
  // kGirdleReach further toward it by the shoulder girdle
  // (ik/src/shoulder_girdle.h, as the analytic solver's; not a dof, so the next frame starts from the arm's
  // own reach), and a goal beyond that too says Unreachable. The girdle took the PIK5 tuning mean of
  // the nine columns from 18.09 to 17.76 mm over ten click seeds (held out 33.45 -> 32.98),
  // forward-reach's left wrist on seed 1 from 28.3 to 6.8 mm. Tracking, not predicting: a vision wrist the
  // clicked arm cannot reach is mostly an arm a few millimetres short, or a goal that jumped, and chasing it
  // at the wrists' level with the floating pelvis and the back folded the legged body (a goal
  // 1.7 m away: back flexion 1 rad, pelvis 0.27 m back; the posture cycled 0.2 m from frame to
  // frame while the legs' range rows were corrected twice). Chosen on the tuning subset
  // (evaluate --suite --pik-body pelvis, PIK5 mean of the nine columns, seeds 1 / 2 / 3): chased
  // 25.2 / 21.0 / 25.6 mm; the wrist at arm's length and nothing asked of the shoulder 20.5 /
  // 21.4 / 24.7 (but goals the trunk must lean for were then never reached); this 21.1 / 21.2 /
  // 23.3. Checked again with the one-sided leg row: chased 21.8 / 17.0 / 22.7, this 19.1 /
  // 16.8 / 22.0. Asking the trunk only for the excess beyond the girdle (ten seeds, with the facing
  // task's mirror test): PIK5 tuning 19.17 -> 18.48, held out 27.51 -> 27.00. The virtual-foot body
  // (and with it the Paper hierarchy) always chases the goal.
  bool wrist_within_reach = true;
  // Shoulders and the rest attraction move the body in the wrists' null space: free to first
  // order, but each step's second-order wrist error grows with their square, so they are
  // kept slow (mm and hundredths of a radian per step) and settle over frames.
  PikTaskSettings shoulder{0.05, 0.005};
  double rest_gain = 0.02;  // k of the joint-space vector −k (θ − θ_rest), per step
  // Cap on the joint-space vector's norm per step, radians: null-space motion is first-order
  // free for the tasks, but its second-order effect on them grows with its square.
  double max_optimisation_norm = 0.02;
  // Per-dof weights of the weighted least squares (BodyDof order): trunk dofs below 1 make
  // the arms, not a leaning body, take up the wrist motion. Default: foot 1, back and
  // thorax 0.1, arms 1.
  BodyVector joint_weights = defaultJointWeights();
  // The same for the ReachLab hierarchy's Pelvis body (its trunk dofs mean other things).
  BodyVector pelvis_joint_weights = defaultJointWeights(BodyLayout::Pelvis);
  double rank_tolerance = 1e-6;
  // Trust region, radians: a step moving any joint more than this is scaled down as a whole
  // (direction, priorities and limits kept). Near the stretched-arm singularity a damped
  // step can reach max_error_norm / (2 λ) radians, far outside the linearisation's validity.
  double max_joint_step = 0.5;
  // Backtracking: a step that raises the summed CoM + wrist error by more than this fraction
  // is halved (up to 3 times, one FK each), so unreachable or singular goals settle instead
  // of cycling between two postures.
  double backtrack_increase = 0.0;
  PikObserverSettings observer;
  std::vector<PikExtraTask> extra_tasks;
  // Observed elbows (EffectorGoals::elbow_*, the silhouette cue): one point task per elbow on
  // elbow_level — the lowest task level, below the shoulders, above the rest attraction —
  // with its error scaled by the goal's confidence. Rows are dropped while a goal is absent,
  // so without elbow goals the solve is unchanged. The error cap is small because the elbow
  // moves in the wrists' null space (second-order wrist drift grows with its square); the
  // swivel then settles over a few frames. A present elbow goal is "converged" within
  // elbow_tolerance (the cue is not exact: the early stop must not skip the null-space steps).
  bool elbow_goals = true;
  int elbow_level = 3;
  PikTaskSettings elbow{0.05, 0.03};
  double elbow_tolerance = 0.02;  // metres
  // Joint limits and mass model (FollowHierarchy: the paper's trunk-only masses for the Paper
  // hierarchy, the whole body, arms and head included, for ReachLab). body.layout: the ReachLab
  // hierarchy's body: Pelvis, the default (a floating pelvis on two-bone legs, so knee bends,
  // weight shifts and steps are postures; its balance aims at balance_target, its head task takes
  // the head's height too and it stands on the foot goals), or VirtualFoot (the paper's rigid
  // lower body on a virtual foot, §6.1). The Paper hierarchy always uses VirtualFoot.
  BodyModelOptions body = bodyOptions(BodyLayout::Pelvis);
};

class PikSolver final : public PostureSolver {
 public:
  // Throws std::invalid_argument (naming the field) for bad settings or a skeleton the body
  // model rejects. Allocates here only.
  explicit PikSolver(const Skeleton& skeleton, const PikSettings& settings = {});

  SolverKind kind() const override { return SolverKind::Numeric; }
  void reset() override;
  // settings().steps convergence steps from the previous posture (cold_start_steps on the
  // first solve after construction or reset()), early stop at tolerance or stall. Status: Converged; MaxSteps
  // (budget spent or stalled); Unreachable (a wrist goal farther from its shoulder than the arm); Singular
  // (non-finite step, state kept); InvalidInput (a non-finite goal: nothing changes but the status). No
  // allocation, no throw.
  const Posture& solve(const EffectorGoals& goals) override;
  const Posture& solve(const EffectorGoals& goals, int max_steps);
  const Posture& posture() const override { return m_posture; }

  const BodyModel& model() const { return m_model; }
  const PikSettings& settings() const { return m_settings; }
  const BodyVector& jointAngles() const { return m_kin.q; }
  const BodyKinematics& kinematics() const { return m_kin; }
  // Starts the next solve from q (radians), cut into the joint limits. Returns false and
  // changes nothing when q is not finite.
  bool setJointAngles(const BodyVector& q);
  void setSteps(int steps) { m_settings.steps = std::clamp(steps, 1, kMaxPikSteps); }
  void setObserverEnabled(bool enabled) { m_settings.observer.enabled = enabled; }
  // The last prioritized step's report (ranks per level, clamping passes, clamped joints).
  const IkStepReport& lastStep() const { return m_step_report; }
  // Where the last solve stood (ReachLab: its feet, and the CoM (x, y) balance aimed at).
  const FeetState& feet() const { return m_feet; }
  const Eigen::Vector2d& balanceTarget() const { return m_balance_target; }

 private:
  struct ExtraTaskState {
    PikExtraTask config;
    int id = -1;
    int elbow_side = -1;  // >= 0: follows that side's EffectorGoals elbow goal (elbow_goals)
  };
  // Fills every active task's error from m_kin; returns the summed counted error and sets
  // m_worst_counted (the largest counted error norm).
  double computeErrors(const EffectorGoals& goals);
  // Its parts, in this order (the stall test's sum adds up in it): each adds its errors to `sum`.
  void countConverging(double norm, double& sum);
  void armErrors(const EffectorGoals& goals, double& sum);  // wrists (counted), shoulders
  void headError(const EffectorGoals& goals, double& sum);
  void legErrors(double& sum);  // Pelvis body: the legs' extension range
  void facingError(const EffectorGoals& goals, double& sum);
  // Pelvis body, wrist_within_reach: the part of a wrist goal beyond `target` (the arm's reach),
  // asked of the shoulder. Off while the goal is absent.
  void reachError(int s, const std::optional<Eigen::Vector3d>& goal,
                  const std::optional<Eigen::Vector3d>& target, double& sum);
  void extraTaskErrors(const EffectorGoals& goals, double& sum);  // elbows, attractions
  // 0 when the ReachLab facing task is off for these goals, else its weight in (0, 1];
  // sets m_facing_yaw.
  double facingWeight(const EffectorGoals& goals);
  void computeJacobians();
  // Pelvis body: each leg's hip-to-ankle distance and its derivative at m_kin (m_leg_length,
  // m_leg_row); the legs' tasks are left off until holdLegInRange turns one on.
  void legRows();
  // Pelvis body: turns on the row of the leg that the step m_delta would carry farthest outside
  // its extension range, aimed at the edge; true when it did (the step is to be solved again).
  bool holdLegInRange();
  double legChange(int side, const BodyVector& delta) const;  // m_leg_row's first-order change for delta
  std::array<int, 4> legRowDofs() const;  // the dofs of m_leg_row's entries: pelvis x, y, z, pitch
  // Pelvis body: the shortest and longest hip-to-ankle distance of a leg (its extension range).
  std::pair<double, double> legRange(int side) const;
  void attractPelvisOverFeet();  // Pelvis body: the pelvis' share of the joint-space vector
  void computeOptimisation(const EffectorGoals& goals);
  bool correctBalance();  // true when it moved the body (m_kin changed)
  // The balance task's Jacobian at m_kin: the CoM's trunk columns (see pik_solver.cpp).
  void balanceJacobian();
  // The balance task's error: target CoM (x, y) − current, with the lateral tolerance.
  Eigen::Vector2d balanceError() const;
  // Pelvis body: takes the frame's feet (ankles, pelvis heading, support, balance target) into
  // the kinematics inputs and refreshes the FK.
  void standOnFeet(const EffectorGoals& goals);
  // The shoulder task's target: the calibration place, on legs carried with the pelvis.
  Eigen::Vector3d shoulderTarget(Side side) const;
  // Pelvis body: the shoulders' calibration offsets from the pelvis, turned by the pelvis heading
  // (m_shoulder_from_pelvis); again whenever the heading changes, not per error pass.
  void turnShoulderTargets();
  // How far a leg's hip-to-ankle distance lies outside the body's extension range (metres,
  // positive when too long, negative when too short, 0 inside).
  double legOvershoot(int side) const;
  // The wrist task's target for a goal (wrist_within_reach on the Pelvis body: at arm's length).
  Eigen::Vector3d wristTarget(Side side, const Eigen::Vector3d& goal) const;
  // After the solve (m_posture filled): on legs the shoulder girdle carries the posture's arm up to
  // kGirdleReach toward a wrist goal beyond it; `status` (MaxSteps or Converged) becomes Unreachable
  // for a goal beyond the arm (and the girdle). Returns the status.
  SolveStatus reachBeyondTheArms(const EffectorGoals& goals, SolveStatus status);
  // After the solve: the next frame's forward balance shift from this frame's head miss
  // (BalanceTargetSettings::head_lead_gain).
  void leadBalanceByTheHead(const EffectorGoals& goals);
  // Pelvis body: the head task's height goal for a vision head at goal_z (PikSettings::head_height_noise).
  double headHeightGoal(double goal_z) const;
  bool pelvisBody() const { return m_model.layout() == BodyLayout::Pelvis; }
  // The balance target follows this frame's measured pelvis (BalanceTargetSettings::pelvis_weight).
  bool balancesByPelvis(const EffectorGoals& goals) const {
    return goals.pelvis_W && m_settings.balance_target.pelvis_weight > 0.0;
  }
  void writeStats(SolveStatus status, int iterations, double elapsed_us);

  PikSettings m_settings;
  BodyModel m_model;
  PrioritizedIk<kBodyDofs> m_ik;
  BodyKinematics m_kin;
  Posture m_posture;
  int m_com_task = -1;
  std::array<int, 2> m_wrist_task{};
  std::array<int, 2> m_shoulder_task{};
  std::array<int, 2> m_leg_task{-1, -1};    // ReachLab: leg extension range, per side
  std::array<int, 2> m_reach_task{-1, -1};  // Pelvis body, wrist_within_reach: the shoulder toward the goal
  FeetState m_feet;
  // standOnFeet's support polygon and the feet it was built from (rebuilt when they change).
  SupportPolygon m_support;
  FeetState m_support_feet;
  bool m_support_valid = false;
  Eigen::Vector2d m_balance_target = Eigen::Vector2d::Zero();
  bool m_target_follows_cog = false;  // this frame's target follows a measured CoG sideways
  ForwardLead m_head_lead;            // of the balance target (BalanceTargetSettings::head_lead_gain)
  // The postures' CoM over their pelvis (x, y), smoothed over frames: what carries a measured
  // pelvis to a balance target (standOnFeet). Absent until the first measured pelvis.
  std::optional<Eigen::Vector2d> m_com_over_pelvis;
  Eigen::Vector2d m_rest_ankles_xy = Eigen::Vector2d::Zero();  // mid-point of the calibration ankles
  double m_rest_ankles_z = 0.0;                                // their mean height
  double m_standing_head_z = 0.0;  // the model head's height in the calibration posture
  std::array<Eigen::Vector3d, 2> m_shoulder_from_pelvis{};  // turnShoulderTargets(), by Side
  int m_head_task = -1;                                     // ReachLab only
  int m_facing_task = -1;                                   // ReachLab only
  std::vector<ExtraTaskState> m_extra;
  std::array<int, kMaxIkLevels> m_level_slot{};  // level → stats slot, −1 when unused
  int m_level_count = 0;
  double m_facing_yaw = 0.0;  // radians: the world heading the facing task turns the thorax to
  double m_worst_counted = 0.0;
  double m_counted_sum = 0.0;
  bool m_elbow_pending = false;  // an elbow goal farther than elbow_tolerance
  std::array<bool, 2> m_observer_fired{};
  bool m_cold = true;  // no solve since construction or reset(): the next one may take cold_start_steps
  IkStepReport m_step_report;
  PointJacobian m_jacobian;
  BodyVector m_delta;
  // legRows(), by Side: |hip − ankle| and its derivative, which only the pelvis' translations
  // (x, y, z) and its pitch (the last entry) have.
  std::array<double, 2> m_leg_length{};
  std::array<Eigen::Vector4d, 2> m_leg_row{};
};

}  // namespace reachlab::ik
