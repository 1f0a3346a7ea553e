// Ground-truth evaluation of the live pipeline on the synthetic performer: the paper's Table 2
// (IK wrist error to the vision goal) and what it could not measure (errors to the true body).
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "reachlab/ik/analytic_solver.h"
#include "reachlab/ik/comparison_metrics.h"
#include "reachlab/ik/pik_solver.h"
#include "reachlab/ik/posture.h"
#include "reachlab/ik/reach.h"
#include "reachlab/ik/scene.h"
#include "reachlab/pipeline/performer/simulated_operator.h"
#include "reachlab/pipeline/performer/synthetic_source.h"
#include "reachlab/pipeline/settings/pipeline_settings.h"

namespace reachlab::pipeline {

struct EvaluationOptions {
  SyntheticSourceOptions source;  // motion, resolution, seed, appearance (loop must be false)
  PipelineSettings settings;      // vision, collision and reach thresholds; solver mode is forced to Both
  std::vector<int> pik_steps = {1, 5, 10, 20};  // PIK step budgets run side by side
  int live_pik_steps = 5;          // the budget of the PIK inside the FramePipeline (one of pik_steps)
  std::optional<ik::Scene> scene;  // collision precision/recall and reach tags when given
  // Solver variants for diagnosis (defaults: the live configuration). analytic.use_cog false is
  // the paper's "hand attraction only" trunk; pik_hierarchy Paper is Table 1's task stack
  // (no head goal, no thorax facing) for every PIK.
  ik::AnalyticSettings analytic;
  // Every PIK's settings (the default: the live ones); its steps, cold start, hierarchy and body
  // layout are overridden by live_pik_steps / pik_steps and the fields below.
  ik::PikSettings pik;
  ik::PikHierarchy pik_hierarchy = ik::PikSettings{}.hierarchy;
  // The ReachLab PIKs' body (PikSettings::body.layout): VirtualFoot or Pelvis (on legs).
  ik::BodyLayout pik_layout = ik::PikSettings{}.body.layout;
  // Steps every PIK may take on the first frame (PikSettings::cold_start_steps, default 30);
  // 0 = each PIK's own budget, the paper's protocol (every budget from the calibration posture).
  int pik_cold_start_steps = ik::PikSettings{}.cold_start_steps;
  // Diagnosis: the evaluated solvers get the true head, wrists, CoM (as the CoG) and ankles (as
  // foot goals) instead of the vision goals (goalsFromTruth), separating IK error from vision
  // error. Vision still runs (with its own elbow feedback) and is scored as usual.
  bool goals_from_truth = false;
  // How the solvers' skeleton is calibrated: a simulated operator clicking a frame of the clip
  // (simulated_operator.h). Its seed is the rendering seed unless set apart.
  OperatorOptions calibration;
};

// Where the performer is evaluated: the green chroma-key studio (the default options), or an
// ordinary textured room (AppearanceOptions::room_style) with the EmptyScene segmentation,
// which learns the empty room from the clip's first second before the performer steps in.
enum class Backdrop : int { Studio = 0, Room = 1 };
// Sets the appearance, the segmentation method and the empty frames for `backdrop`.
void applyBackdrop(EvaluationOptions& options, Backdrop backdrop);

// Frames where a solver's body collided with the scene, against the performer's true body
// (capsules from the true joints, same sizes): a frame is positive when any part touches.
struct CollisionConfusion {
  std::size_t true_positive = 0, false_positive = 0, false_negative = 0, true_negative = 0;
  void add(bool predicted, bool truth);  // one frame
  std::size_t predicted_colliding() const { return true_positive + false_positive; }
  // nullopt when undefined (nothing predicted colliding / nothing truly colliding).
  std::optional<double> precision() const;
  std::optional<double> recall() const;
};

struct SolverEvaluation {
  std::string name;  // "analytic", "pik1", "pik5", ...
  ik::SolverKind kind = ik::SolverKind::Analytic;
  int steps = 0;  // PIK step budget (0 for the analytic solver)
  // ‖solver wrist − vision wrist goal‖ per ik::Side over the frames with that goal (Table 2),
  // and the same over the frames the solver did not report Unreachable.
  std::array<ik::ErrorStatistics, 2> goal, goal_reachable;
  ik::PointErrorStatistics truth;              // against the performer's true joints and CoM
  std::array<std::size_t, 6> status_counts{};  // per ik::SolveStatus
  CollisionConfusion collision;                // with a scene
  ik::TagCounts reach;                         // both wrists' tags, with a scene
};

struct EvaluationResult {
  std::string motion;
  std::int64_t frames = 0;
  int image_width = 0, image_height = 0;
  std::uint64_t seed = 0;
  // The scene: studio or room (room_style), and the empty frames the room model learned from.
  bool chroma_key = true;
  int room_style = 0;
  std::int64_t empty_frames = 0;
  std::string skeleton_source;      // how the solvers' skeleton was obtained
  OperatorCalibration calibration;  // the clicks, the joints and the skeleton both solvers got
  // The clicked skeleton against the performer's own segment lengths (clicked - true, metres):
  // upper arm, forearm (each the left/right mean the solvers use) and shoulder width; thigh and
  // shank (left, a side the skeleton may keep apart from the right), and the height the priors
  // scale with.
  double upper_arm_error = 0.0, forearm_error = 0.0, shoulder_width_error = 0.0;
  double thigh_error = 0.0, shank_error = 0.0, height_error = 0.0;
  bool analytic_use_cog = true;  // the solver variant evaluated
  ik::PikHierarchy pik_hierarchy = ik::PikHierarchy::ReachLab;
  ik::BodyLayout pik_layout = ik::PikSettings{}.body.layout;  // as in EvaluationOptions
  int pik_cold_start_steps = 0;                               // as in EvaluationOptions
  ik::AnalyticTrunkModel analytic_trunk = ik::AnalyticTrunkModel::Balanced;
  bool goals_from_truth = false;
  // Vision goals against the true head centre and wrist joint centres, metres.
  ik::ErrorStatistics vision_head;
  std::array<ik::ErrorStatistics, 2> vision_wrist;
  // Frames where the goal was absent (effector lost, wrist not found): head, wrist L, wrist R.
  std::array<std::size_t, 3> lost_frames{};
  std::size_t frames_with_a_lost_goal = 0;
  // Frames where the true head centre is lower than the shoulders' mid-point (a deep bow or
  // squat), and of those the frames vision had no head goal.
  std::size_t head_below_shoulders_frames = 0, head_lost_below_shoulders_frames = 0;
  // How far the true pelvis (the hips' mid-point) strays horizontally from its mean over the
  // clip, metres: the in-place classification of the suite (evaluation_suite.h).
  double pelvis_travel = 0.0;
  double performer_height = 0.0;  // metres, of the performer the motion is played on
  std::string motion_note;        // what the motion says about how it was loaded (BVH height, ...)
  // Frames where a wrist goal lies closer to the other true wrist than to its own while the
  // true wrists are more than `swap_min_separation` apart: left and right labels swapped.
  std::size_t swap_frames = 0;
  double swap_min_separation = 0.10;
  // The same vision errors over the merged frames alone (hands crossing, a hand at the face:
  // a true wrist within TrackingEvaluation::kCloseDistance of the other wrist or the head, or
  // an effector hidden in a view, see isCloseFrame); they are in the totals above as well.
  std::size_t merged_frames = 0;
  ik::ErrorStatistics vision_head_merged;
  std::array<ik::ErrorStatistics, 2> vision_wrist_merged;
  std::vector<SolverEvaluation> solvers;  // analytic first, then PIK in pik_steps order
  bool has_scene = false;
  std::string scene_name;
  std::size_t obstacles = 0;
  std::size_t truth_colliding_frames = 0;
  // Per-frame stage times of the live pipeline (microseconds, medians) for context.
  double vision_median_us = 0.0, analytic_median_us = 0.0, numeric_median_us = 0.0;

  const SolverEvaluation* solver(const std::string& name) const;
};

// Plays the motion through the synthetic source and the whole live pipeline (vision on the
// rendered pairs, analytic + PIK in a FramePipeline, elbows fed back to vision; with the
// EmptyScene segmentation the clip's empty frames are learned first and not scored), runs every
// other PIK budget on the same goals, and compares everything with the ground truth. The
// solvers' skeleton is what options.calibration's simulated operator clicks on a frame of the
// clip (clickCalibration). `progress(done, total)` is called after every frame. Throws
// std::invalid_argument for bad options or an unknown motion (see SyntheticSource),
// std::runtime_error when the calibration clicks give no skeleton.
EvaluationResult runEvaluation(const EvaluationOptions& options,
                               const std::function<void(std::int64_t, std::int64_t)>& progress = {});

}  // namespace reachlab::pipeline
