// The per-frame collision + reach stage: fills every report of a FrameResult consistently with
// direct queries, tags wrists, accumulates the clouds, and does not allocate after warm-up.
#include "reachlab/pipeline/frame/collision_stage.h"

#include <gtest/gtest.h>

#include <random>

#include "reachlab/pipeline/frame/pipeline_builder.h"
#include "reachlab/pipeline/performer/synthetic_source.h"
#include "reachlab/pipeline/scene/scene_file.h"
#include "support/allocation_counter.h"

namespace reachlab::pipeline {
namespace {

ik::Posture restPosture(const ik::Skeleton& s, ik::SolverKind kind) {
  ik::Posture p;
  p.solver = kind;
  p.valid = true;
  p.p_W = s.rest_W;
  return p;
}

// A true body: the skeleton's rest joints, each but the foot moved up to 30 cm per axis.
GroundTruth jostled(const ik::Skeleton& skeleton, std::mt19937& rng) {
  std::uniform_real_distribution<double> j(-0.3, 0.3);
  GroundTruth truth;
  truth.p_W = skeleton.rest_W;
  for (std::size_t i = 1; i < ik::kJointCount; ++i) truth.p_W[i] += Eigen::Vector3d(j(rng), j(rng), j(rng));
  return truth;
}

TEST(CollisionStage, FlagsTheHipsInTheBehindCubeAndTagsTheWrists) {
  const ik::Skeleton skeleton = ik::defaultSkeleton(1.75);
  CollisionStage stage(loadScene("behind-cube"), skeleton);
  FrameResult frame;
  frame.index = 7;
  frame.analytic = restPosture(skeleton, ik::SolverKind::Analytic);
  frame.numeric = restPosture(skeleton, ik::SolverKind::Numeric);
  // Numeric posture: hips pushed 15 cm back into the cube.
  for (ik::Joint joint : {ik::Joint::Back, ik::Joint::HipLeft, ik::Joint::HipRight})
    frame.numeric.p_W[ik::index(joint)].x() -= 0.15;
  frame.goals.wrist_left_W = skeleton.rest(ik::Joint::WristLeft);
  frame.goals.wrist_right_W = skeleton.rest(ik::Joint::WristRight) + Eigen::Vector3d(0.05, 0, 0);
  stage.process(frame);
  ASSERT_TRUE(frame.collision_analytic.evaluated);
  EXPECT_FALSE(frame.collision_analytic.colliding()) << frame.collision_analytic.min_distance;
  EXPECT_GT(frame.collision_analytic.min_distance, 0.0);
  ASSERT_TRUE(frame.collision_numeric.colliding());
  EXPECT_TRUE(frame.collision_numeric.partColliding(ik::BodyPart::Pelvis));
  EXPECT_FALSE(frame.collision_truth.evaluated);  // no ground truth on this frame
  EXPECT_EQ(frame.reach.analytic[0].tag, ik::ReachTag::Reachable);
  EXPECT_EQ(frame.reach.analytic[1].tag, ik::ReachTag::Unreachable);  // 5 cm residual
  EXPECT_EQ(frame.reach.numeric[0].tag, ik::ReachTag::Collision);
  EXPECT_EQ(frame.reach.numeric[0].frame, 7);
  EXPECT_EQ(stage.cloud(ik::SolverKind::Analytic).samples().size(), 2u);
  EXPECT_EQ(stage.cloud(ik::SolverKind::Numeric).sampleCounts()[ik::ReachTag::Collision], 2u);
  EXPECT_GE(frame.timings.collision_us, 0.0);
}

TEST(CollisionStage, TruthReportUsesTheSameGeometryAsTheDirectQuery) {
  const ik::Skeleton skeleton = ik::defaultSkeleton(1.75);
  const ik::Scene scene = loadScene("side-box");
  CollisionStage stage(scene, skeleton);
  ik::CollisionWorld world(scene);
  std::mt19937 rng(4);
  for (int trial = 0; trial < 100; ++trial) {
    FrameResult frame;
    const GroundTruth truth = jostled(skeleton, rng);
    frame.truth = truth;
    stage.process(frame);
    ik::CollisionReport direct;
    world.query(ik::bodyGeometryOf(truth.p_W, stage.bodySizes()), direct);
    ASSERT_TRUE(frame.collision_truth.evaluated);
    EXPECT_EQ(frame.collision_truth.colliding(), direct.colliding());
    EXPECT_DOUBLE_EQ(frame.collision_truth.min_distance, direct.min_distance);
    EXPECT_FALSE(frame.collision_analytic.evaluated);  // no posture: not checked
    EXPECT_FALSE(frame.reach.analytic[0].valid);
  }
}

// The truth body is the performer's own: its sizes are its skeleton's, not the clicked one's.
TEST(CollisionStage, TheTruthBodyTakesItsOwnSkeletonsSizes) {
  const ik::Skeleton clicked = ik::defaultSkeleton(1.5), performer = ik::defaultSkeleton(1.95);
  const ik::Scene scene = loadScene("side-box");
  CollisionStage stage(scene, clicked);
  stage.setTruthSkeleton(performer);
  stage.setSkeleton(clicked);  // a new calibration keeps the truth's sizes
  ik::CollisionWorld world(scene);
  std::mt19937 rng(5);
  int differ = 0;
  for (int trial = 0; trial < 200; ++trial) {
    FrameResult frame;
    const GroundTruth truth = jostled(performer, rng);
    frame.truth = truth;
    stage.process(frame);
    ik::CollisionReport own, clicked_sizes;
    world.query(ik::bodyGeometryOf(truth.p_W, ik::bodySizesFor(performer)), own);
    world.query(ik::bodyGeometryOf(truth.p_W, ik::bodySizesFor(clicked)), clicked_sizes);
    EXPECT_DOUBLE_EQ(frame.collision_truth.min_distance, own.min_distance);
    differ += own.min_distance != clicked_sizes.min_distance;
  }
  EXPECT_GT(differ, 100) << "the two skeletons' sizes must tell the bodies apart";
}

// The live sites (the workstation, track, the recorder) build the stage through
// buildFramePipeline: the source's truth skeleton (a synthetic performer's) reaches the stage;
// without one the truth takes the clicked sizes. A file or camera source knows no truth skeleton.
TEST(CollisionStage, ThePipelineBuilderHandsTheSourcesTruthSkeletonToTheStage) {
  const ik::Skeleton clicked = ik::defaultSkeleton(1.5);
  SyntheticSourceOptions options;
  options.motion = "forward-reach";
  const SyntheticSource source(options);
  const std::optional<ik::Skeleton> performer = source.truthSkeleton();
  ASSERT_TRUE(performer);
  EXPECT_EQ(performer->subject_height, source.trueSkeleton().subject_height);
  PipelineSpec spec;
  spec.calibration = source.rig();
  spec.skeleton = clicked;
  spec.scene = loadScene("behind-cube");
  spec.truth_skeleton = performer;
  const BuiltPipeline built = buildFramePipeline(spec);
  ASSERT_TRUE(built.collision);
  EXPECT_EQ(built.collision->truthBodySizes().radius, ik::bodySizesFor(*performer).radius);
  EXPECT_NE(built.collision->truthBodySizes().radius, ik::bodySizesFor(clicked).radius);
  spec.truth_skeleton.reset();
  EXPECT_EQ(buildFramePipeline(spec).collision->truthBodySizes().radius, ik::bodySizesFor(clicked).radius);
}

TEST(CollisionStage, ProcessDoesNotAllocateAfterWarmUp) {
  const ik::Skeleton skeleton = ik::defaultSkeleton(1.75);
  CollisionStage stage(loadScene("workbench"), skeleton);
  std::vector<FrameResult> frames(60);
  std::mt19937 rng(12);
  std::uniform_real_distribution<double> j(-0.2, 0.2);
  for (std::size_t k = 0; k < frames.size(); ++k) {
    FrameResult& f = frames[k];
    f.index = static_cast<std::int64_t>(k);
    f.analytic = restPosture(skeleton, ik::SolverKind::Analytic);
    f.numeric = restPosture(skeleton, ik::SolverKind::Numeric);
    for (std::size_t i = 1; i < ik::kJointCount; ++i)
      f.numeric.p_W[i] += Eigen::Vector3d(j(rng), j(rng), j(rng));
    f.goals.wrist_left_W = skeleton.rest(ik::Joint::WristLeft);
    f.goals.wrist_right_W = skeleton.rest(ik::Joint::WristRight);
    GroundTruth truth;
    truth.p_W = f.numeric.p_W;
    f.truth = truth;
  }
  stage.process(frames[0]);
  test::AllocationScope scope;
  for (std::size_t k = 1; k < frames.size(); ++k) stage.process(frames[k]);
  EXPECT_EQ(scope.count(), 0u);
  EXPECT_EQ(stage.cloud(ik::SolverKind::Numeric).samples().size(), 2 * frames.size());
}

TEST(CollisionStage, PostureStagesSplitTheWorkAndNameTheirTimingFields) {
  const ik::Skeleton skeleton = ik::defaultSkeleton(1.75);
  auto stage = std::make_shared<CollisionStage>(loadScene("behind-cube"), skeleton);
  auto stages = collisionPostureStages(stage);
  EXPECT_EQ(stages.first->timingField(), &StageTimings::collision_us);
  EXPECT_EQ(stages.second->timingField(), &StageTimings::reach_us);
  FrameResult frame;
  frame.numeric = restPosture(skeleton, ik::SolverKind::Numeric);
  for (ik::Joint joint : {ik::Joint::Back, ik::Joint::HipLeft, ik::Joint::HipRight})
    frame.numeric.p_W[ik::index(joint)].x() -= 0.15;
  frame.goals.wrist_left_W = skeleton.rest(ik::Joint::WristLeft);
  stages.first->process(frame);
  EXPECT_TRUE(frame.collision_numeric.colliding());
  EXPECT_FALSE(frame.reach.numeric[0].valid);  // not tagged yet
  stages.second->process(frame);
  EXPECT_EQ(frame.reach.numeric[0].tag, ik::ReachTag::Collision);
  EXPECT_EQ(stage->cloud(ik::SolverKind::Numeric).samples().size(), 1u);
  EXPECT_THROW(collisionPostureStages(nullptr), std::invalid_argument);
}
}  // namespace
}  // namespace reachlab::pipeline
