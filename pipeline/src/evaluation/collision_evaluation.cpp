#include "reachlab/pipeline/evaluation/collision_evaluation.h"

#include <algorithm>
#include <limits>
#include <memory>
#include <optional>
#include <stdexcept>

#include "reachlab/pipeline/frame/collision_stage.h"
#include "reachlab/pipeline/frame/pipeline_builder.h"
#include "reachlab/pipeline/performer/synthetic_source.h"

namespace reachlab::pipeline {

std::optional<double> CollisionSolverScore::meanDepth() const {
  if (depth_frames == 0) return std::nullopt;
  return depth_sum / depth_frames;
}

void CollisionTally::add(const FrameResult& r) {
  ++frames;
  analytic += r.collision_analytic.colliding() ? 1 : 0;
  numeric += r.collision_numeric.colliding() ? 1 : 0;
  truth += r.collision_truth.colliding() ? 1 : 0;
  for (std::size_t side = 0; side < 2; ++side) {
    if (r.reach.analytic[side].valid) ++tags[0][static_cast<std::size_t>(r.reach.analytic[side].tag)];
    if (r.reach.numeric[side].valid) ++tags[1][static_cast<std::size_t>(r.reach.numeric[side].tag)];
  }
}

namespace {

// One clip through the shared stage: with vision the live chain, with truth goals the two
// solvers and the stage called directly (isolates IK + collision from the vision errors).
CollisionClip playClip(const std::string& motion, const CollisionEvaluationOptions& options,
                       std::shared_ptr<CollisionStage>& stage, const ik::Scene& scene,
                       CollisionEvaluation& out) {
  SyntheticSourceOptions o;
  o.motion = motion;
  o.frame_rate = options.fps;
  o.seconds = options.seconds;
  o.rig.image_size = options.image_size;
  o.appearance.seed = options.seed;
  OperatorOptions clicking = options.calibration;
  clicking.seed = options.seed;
  SyntheticSource source(o);
  source.truthAtFrame(source.emptyFrameCount() + clicking.frame);  // the calibration frame is in the clip
  // The skeleton an operator clicks on a frame of the clip, as on a person.
  const ik::Skeleton skeleton = clickCalibration(source, clicking).skeleton;
  if (!stage) stage = std::make_shared<CollisionStage>(scene, skeleton);
  stage->setSkeleton(skeleton);
  stage->setTruthSkeleton(source.trueSkeleton());  // the performer's own body is the truth
  std::optional<ik::AnalyticSolver> analytic;      // truth goals: the solvers called directly
  std::optional<ik::PikSolver> numeric;
  BuiltPipeline built;
  if (!options.vision_goals) {
    analytic.emplace(skeleton, options.analytic);
    numeric.emplace(skeleton, options.numeric);
  } else {
    PipelineSpec spec;
    spec.calibration = source.rig();
    spec.skeleton = skeleton;
    spec.analytic = options.analytic;
    spec.numeric = options.numeric;
    spec.shared_stage = stage;
    built = buildFramePipeline(spec);
  }
  CollisionClip clip;
  clip.motion = motion;
  clip.truth_min_distance = std::numeric_limits<double>::infinity();
  StereoFrame frame;
  for (;; ++clip.frames) {
    const SourceStatus status = source.next(frame);
    if (status.state == SourceState::EndOfStream) break;
    if (status.state != SourceState::Ok) throw std::runtime_error(status.message);
    FrameResult result;
    result.index = frame.index;
    result.t_s = frame.t_s;
    result.left = frame.left;
    result.right = frame.right;
    result.truth = frame.truth;
    if (options.vision_goals) {
      built.pipeline->process(frame, result);
    } else {
      const auto& p = frame.truth->p_W;
      result.goals.head_W = p[ik::index(ik::Joint::Head)];
      result.goals.wrist_left_W = p[ik::index(ik::Joint::WristLeft)];
      result.goals.wrist_right_W = p[ik::index(ik::Joint::WristRight)];
      result.goals.cog_W = frame.truth->com_W;
      result.analytic = analytic->solve(result.goals);
      result.numeric = numeric->solve(result.goals);
      stage->process(result);
    }
    out.stage_us.push_back(result.timings.collision_us + result.timings.reach_us);
    const bool truth = result.collision_truth.colliding();
    clip.truth_min_distance = std::min(clip.truth_min_distance, result.collision_truth.min_distance);
    if (truth && clip.first_true_collision < 0) clip.first_true_collision = clip.frames;
    out.true_collision_frames += truth;
    const std::array<const ik::CollisionReport*, 2> reports = {&result.collision_analytic,
                                                               &result.collision_numeric};
    for (std::size_t s = 0; s < 2; ++s) {
      if (!reports[s]->evaluated) continue;
      CollisionSolverScore& score = out.score[s];
      score.frames.add(reports[s]->colliding(), truth);
      if (reports[s]->colliding() && clip.first_detected[s] < 0) clip.first_detected[s] = clip.frames;
      if (reports[s]->colliding() && truth) {
        score.depth_sum += -reports[s]->min_distance;
        ++score.depth_frames;
      }
    }
    ++out.frames;
  }
  return clip;
}

}  // namespace

CollisionEvaluation evaluateCollisions(const ik::Scene& scene, const CollisionEvaluationOptions& options) {
  CollisionEvaluation out;
  std::shared_ptr<CollisionStage> stage;  // one stage over every clip: the clouds add up
  for (const std::string& motion : options.motions) {
    const CollisionClip clip = playClip(motion, options, stage, scene, out);
    for (std::size_t s = 0; s < 2; ++s)
      if (clip.first_true_collision >= 0 && clip.first_detected[s] >= 0)
        out.score[s].onset_error.push_back(clip.first_detected[s] - clip.first_true_collision);
    out.clips.push_back(clip);
  }
  if (stage) out.reach = {stage->summary(ik::SolverKind::Analytic), stage->summary(ik::SolverKind::Numeric)};
  return out;
}

}  // namespace reachlab::pipeline
