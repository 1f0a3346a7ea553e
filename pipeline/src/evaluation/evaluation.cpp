#include "reachlab/pipeline/evaluation/evaluation.h"

#include <algorithm>
#include <memory>
#include <stdexcept>

#include "reachlab/ik/analytic_solver.h"
#include "reachlab/ik/body_geometry.h"
#include "reachlab/ik/collision.h"
#include "reachlab/ik/pik_solver.h"
#include "reachlab/pipeline/evaluation/statistics.h"
#include "reachlab/pipeline/evaluation/tracking_evaluation.h"
#include "reachlab/pipeline/frame/frame_pipeline.h"
#include "reachlab/pipeline/frame/pipeline_builder.h"
#include "reachlab/pipeline/vision/scene_background.h"
#include "truth_goals.h"

namespace reachlab::pipeline {
namespace {

const std::optional<Eigen::Vector3d>& wristGoal(const ik::EffectorGoals& goals, ik::Side side) {
  return side == ik::Side::Left ? goals.wrist_left_W : goals.wrist_right_W;
}

// One solver's per-frame bookkeeping: Table 2 errors, truth errors, statuses, collision, reach.
void accumulate(SolverEvaluation& e, const ik::Posture& posture, const ik::EffectorGoals& goals,
                const ik::ReferenceJoints& truth, const ik::CollisionReport* collision, bool truth_colliding,
                const ik::ReachSettings& reach_settings, std::int64_t frame) {
  e.status_counts[static_cast<std::size_t>(posture.stats.status)]++;
  const bool reachable = posture.stats.status != ik::SolveStatus::Unreachable;
  for (ik::Side side : {ik::Side::Left, ik::Side::Right}) {
    const auto s = static_cast<std::size_t>(side);
    if (const std::optional<double> err = ik::wristGoalError(posture, goals, side)) {
      e.goal[s].add(*err);
      if (reachable) e.goal_reachable[s].add(*err);
    }
  }
  if (const std::optional<ik::PointErrors> errors = ik::pointErrors(posture, truth)) e.truth.add(*errors);
  if (!collision) return;
  if (collision->evaluated) {
    const bool predicted = collision->colliding();
    e.collision.add(predicted, truth_colliding);
  }
  for (ik::Side side : {ik::Side::Left, ik::Side::Right}) {
    const ik::ReachSample sample = ik::tagWrist(posture, goals, side, *collision, reach_settings, frame);
    if (sample.valid) e.reach[sample.tag]++;
  }
}

}  // namespace

void CollisionConfusion::add(bool predicted, bool truth) {
  ++(predicted ? (truth ? true_positive : false_positive) : (truth ? false_negative : true_negative));
}

std::optional<double> CollisionConfusion::precision() const {
  const std::size_t predicted = true_positive + false_positive;
  if (predicted == 0) return std::nullopt;
  return static_cast<double>(true_positive) / static_cast<double>(predicted);
}

std::optional<double> CollisionConfusion::recall() const {
  const std::size_t actual = true_positive + false_negative;
  if (actual == 0) return std::nullopt;
  return static_cast<double>(true_positive) / static_cast<double>(actual);
}

void applyBackdrop(EvaluationOptions& options, Backdrop backdrop) {
  const bool room = backdrop == Backdrop::Room;
  options.source.appearance.chroma_key = !room;
  options.source.empty_seconds = room ? kRoomEmptySeconds : 0.0;
  options.settings.segmentation.method =
      room ? SegmentationMethod::EmptyScene : SegmentationMethod::ChromaKey;
}

const SolverEvaluation* EvaluationResult::solver(const std::string& name) const {
  for (const SolverEvaluation& s : solvers)
    if (s.name == name) return &s;
  return nullptr;
}

EvaluationResult runEvaluation(const EvaluationOptions& options,
                               const std::function<void(std::int64_t, std::int64_t)>& progress) {
  if (options.source.loop) throw std::invalid_argument("evaluation: the source must not loop");
  if (options.pik_steps.empty()) throw std::invalid_argument("evaluation: pik_steps is empty");
  for (int steps : options.pik_steps)
    if (steps < 1) throw std::invalid_argument("evaluation: every PIK step budget must be at least 1");
  if (std::find(options.pik_steps.begin(), options.pik_steps.end(), options.live_pik_steps) ==
      options.pik_steps.end())
    throw std::invalid_argument("evaluation: live_pik_steps must be one of pik_steps");

  SyntheticSource source(options.source);
  EvaluationResult r;
  r.calibration = clickCalibration(source, options.calibration);
  const ik::Skeleton& skeleton = r.calibration.skeleton;
  {
    const PerformerModel& m = source.model();
    r.upper_arm_error = skeleton.upper_arm_length[0] - m.length(Bone::UpperArmLeft);
    r.forearm_error = skeleton.forearm_length[0] - m.length(Bone::ForearmLeft);
    r.thigh_error = skeleton.thigh_length[0] - m.length(Bone::ThighLeft);
    r.shank_error = skeleton.shank_length[0] - m.length(Bone::ShankLeft);
    r.height_error = skeleton.subject_height - m.height;
    r.shoulder_width_error =
        skeleton.shoulder_width -
        (m.rest_origin_W[index(Bone::UpperArmLeft)] - m.rest_origin_W[index(Bone::UpperArmRight)]).norm();
  }
  PipelineSettings settings = options.settings;
  settings.solvers.mode = SolverMode::Both;
  ik::PikSettings pik_settings = options.pik;
  pik_settings.hierarchy = options.pik_hierarchy;
  pik_settings.body.layout = options.pik_layout;
  if (options.pik_cold_start_steps < 0)
    throw std::invalid_argument("evaluate: the PIK cold start must be 0 (each budget) or a number of steps");
  auto coldStart = [&](ik::PikSettings& s) {
    s.cold_start_steps = options.pik_cold_start_steps == 0 ? s.steps : options.pik_cold_start_steps;
  };
  ik::PikSettings live_settings = pik_settings;
  live_settings.steps = options.live_pik_steps;
  coldStart(live_settings);
  // The live chain without its collision stages: the evaluation checks every solver's posture
  // (the side-by-side PIKs too) against the scene itself, below.
  PipelineSpec spec;
  spec.calibration = source.rig();
  spec.skeleton = skeleton;
  spec.settings = settings;
  spec.analytic = options.analytic;
  spec.numeric = live_settings;
  const BuiltPipeline built = buildFramePipeline(spec);
  FramePipeline& pipeline = *built.pipeline;
  // The other PIK budgets run beside the pipeline on the same vision goals.
  std::vector<std::unique_ptr<ik::PikSolver>> side_by_side;
  for (int steps : options.pik_steps) {
    if (steps == options.live_pik_steps && !options.goals_from_truth) {
      side_by_side.push_back(nullptr);
      continue;
    }
    ik::PikSettings s = pik_settings;
    s.steps = steps;
    coldStart(s);
    side_by_side.push_back(std::make_unique<ik::PikSolver>(skeleton, s));
  }

  r.motion = source.motion().name();
  r.image_width = options.source.rig.image_size.width;
  r.image_height = options.source.rig.image_size.height;
  r.seed = options.source.appearance.seed;
  r.chroma_key = options.source.appearance.chroma_key;
  r.room_style = options.source.appearance.room_style;
  r.empty_frames = source.emptyFrameCount();
  const bool learn_scene = settings.segmentation.method == SegmentationMethod::EmptyScene;
  if (learn_scene && r.empty_frames == 0)
    throw std::invalid_argument(
        "evaluation: the empty_scene segmentation needs the clip to start with the empty scene "
        "(source.empty_seconds > 0)");
  BackgroundLearner learner;
  if (learn_scene) learner.start(source.rig().image_size);
  r.analytic_use_cog = options.analytic.use_cog;
  r.pik_hierarchy = options.pik_hierarchy;
  r.pik_layout =
      options.pik_hierarchy == ik::PikHierarchy::Paper ? ik::BodyLayout::VirtualFoot : options.pik_layout;
  r.pik_cold_start_steps = options.pik_cold_start_steps;
  r.analytic_trunk = options.analytic.trunk_model;
  r.goals_from_truth = options.goals_from_truth;
  std::optional<ik::AnalyticSolver> truth_analytic;
  if (options.goals_from_truth) truth_analytic.emplace(skeleton, options.analytic);
  r.skeleton_source = describe(r.calibration);
  r.solvers.push_back({"analytic", ik::SolverKind::Analytic, 0, {}, {}, {}, {}, {}, {}});
  for (int steps : options.pik_steps)
    r.solvers.push_back(
        {"pik" + std::to_string(steps), ik::SolverKind::Numeric, steps, {}, {}, {}, {}, {}, {}});

  std::optional<ik::CollisionWorld> world;
  ik::BodySizes sizes = ik::bodySizesFor(skeleton);
  if (options.scene) {
    world.emplace(*options.scene, options.settings.collision);
    r.has_scene = true;
    r.scene_name = options.scene->name;
    r.obstacles = options.scene->obstacles.size();
  }

  r.performer_height = source.model().height;
  r.motion_note = source.motion().note();
  const std::int64_t total = source.frameCount() - r.empty_frames;
  std::vector<Eigen::Vector2d> pelvis_path;
  StereoFrame frame;
  FrameResult result;
  ik::CollisionReport truth_report, solver_report;
  std::vector<double> vision_us, analytic_us, numeric_us;
  std::array<double, 2> first_ankle_z{};  // goalsFromTruth's planted reference (the first frame's)
  pipeline.reset();
  for (;;) {
    const SourceStatus status = source.next(frame);
    if (status.state == SourceState::EndOfStream) break;
    if (status.state != SourceState::Ok) throw std::runtime_error("evaluation source: " + status.message);
    if (!frame.truth) {  // the empty scene before the performer steps in: learned, not scored
      std::string error;
      if (learn_scene && !learner.add(frame.left, frame.right, error)) throw std::runtime_error(error);
      continue;
    }
    if (learner.frames() > 0) {
      StereoBackground background;
      const ModelFitResult fit = learner.finish(background);
      if (!fit.ok) throw std::runtime_error("evaluation: " + fit.error);
      pipeline.vision().setBackground(background);
      learner = BackgroundLearner{};
    }
    result.timings = StageTimings{};
    pipeline.process(frame, result);
    vision_us.push_back(result.timings.vision_us);
    analytic_us.push_back(result.timings.analytic_us);
    numeric_us.push_back(result.timings.numeric_us);
    ++r.frames;

    const GroundTruth& truth = *frame.truth;
    ik::ReferenceJoints reference;
    reference.p_W = truth.p_W;
    reference.com_W = truth.com_W;
    if (r.frames == 1) first_ankle_z = ankleHeights(reference);
    ik::EffectorGoals truth_goals;
    if (options.goals_from_truth) truth_goals = goalsFromTruth(reference, first_ankle_z);
    const ik::EffectorGoals& vision_goals = result.goals;
    const ik::EffectorGoals& goals = options.goals_from_truth ? truth_goals : result.goals;

    // Vision against the truth.
    const std::array<ik::Joint, 2> wrist_joint = {ik::Joint::WristLeft, ik::Joint::WristRight};
    bool lost = false;
    const bool merged = isCloseFrame(truth, TrackingEvaluation::kCloseDistance);
    if (merged) ++r.merged_frames;
    if (vision_goals.head_W) {
      const double err = (*vision_goals.head_W - truth.p_W[ik::index(ik::Joint::Head)]).norm();
      r.vision_head.add(err);
      if (merged) r.vision_head_merged.add(err);
    } else {
      ++r.lost_frames[0];
      lost = true;
    }
    const double true_separation =
        (truth.p_W[ik::index(ik::Joint::WristLeft)] - truth.p_W[ik::index(ik::Joint::WristRight)]).norm();
    bool swapped = false;
    for (ik::Side side : {ik::Side::Left, ik::Side::Right}) {
      const auto s = static_cast<std::size_t>(side);
      const std::optional<Eigen::Vector3d>& goal = wristGoal(vision_goals, side);
      if (!goal) {
        ++r.lost_frames[1 + s];
        lost = true;
        continue;
      }
      const double own = (*goal - truth.p_W[ik::index(wrist_joint[s])]).norm();
      const double other = (*goal - truth.p_W[ik::index(wrist_joint[1 - s])]).norm();
      r.vision_wrist[s].add(own);
      if (merged) r.vision_wrist_merged[s].add(own);
      if (other < own && true_separation > r.swap_min_separation) swapped = true;
    }
    if (lost) ++r.frames_with_a_lost_goal;
    if (swapped) ++r.swap_frames;
    const double shoulders_z = 0.5 * (truth.p_W[ik::index(ik::Joint::ShoulderLeft)].z() +
                                      truth.p_W[ik::index(ik::Joint::ShoulderRight)].z());
    if (truth.p_W[ik::index(ik::Joint::Head)].z() < shoulders_z) {
      ++r.head_below_shoulders_frames;
      if (!vision_goals.head_W) ++r.head_lost_below_shoulders_frames;
    }
    const PerformerPose& pose = source.lastPose();
    pelvis_path.push_back(
        0.5 * (pose[Bone::ThighLeft].translation() + pose[Bone::ThighRight].translation()).head<2>());

    bool truth_colliding = false;
    if (world) {
      world->query(ik::bodyGeometryOf(truth.p_W, sizes), truth_report);
      truth_colliding = truth_report.colliding();
      if (truth_colliding) ++r.truth_colliding_frames;
    }
    const auto check = [&](const ik::Posture& posture) -> const ik::CollisionReport* {
      if (!world) return nullptr;
      solver_report = ik::CollisionReport{};
      if (posture.valid) world->query(ik::bodyGeometryOf(posture, sizes), solver_report);
      return &solver_report;
    };

    const ik::Posture& analytic = truth_analytic ? truth_analytic->solve(goals) : result.analytic;
    accumulate(r.solvers[0], analytic, goals, reference, check(analytic), truth_colliding,
               options.settings.reach, result.index);
    for (std::size_t k = 0; k < options.pik_steps.size(); ++k) {
      const ik::Posture& posture = side_by_side[k] ? side_by_side[k]->solve(goals) : result.numeric;
      accumulate(r.solvers[1 + k], posture, goals, reference, check(posture), truth_colliding,
                 options.settings.reach, result.index);
    }
    if (progress) progress(r.frames, total);
  }
  Eigen::Vector2d mean = Eigen::Vector2d::Zero();
  for (const Eigen::Vector2d& p : pelvis_path) mean += p / static_cast<double>(pelvis_path.size());
  for (const Eigen::Vector2d& p : pelvis_path) r.pelvis_travel = std::max(r.pelvis_travel, (p - mean).norm());
  r.vision_median_us = medianOf(std::move(vision_us));
  r.analytic_median_us = medianOf(std::move(analytic_us));
  r.numeric_median_us = medianOf(std::move(numeric_us));
  return r;
}

}  // namespace reachlab::pipeline
