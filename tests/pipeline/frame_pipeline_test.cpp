#include "reachlab/pipeline/frame/frame_pipeline.h"

#include <gtest/gtest.h>

#include <utility>

#include "drawn_scene.h"
#include "reachlab/ik/body_mass.h"
#include "reachlab/pipeline/vision/silhouette_centroid.h"

namespace reachlab::pipeline {
namespace {

// A solver that records the goals it saw and puts its elbows where the test says.
class RecordingSolver : public ik::PostureSolver {
 public:
  explicit RecordingSolver(ik::SolverKind kind) { m_posture.solver = kind; }
  ik::SolverKind kind() const override { return m_posture.solver; }
  void reset() override { ++resets; }
  const ik::Posture& solve(const ik::EffectorGoals& goals) override {
    ++calls;
    last_goals = goals;
    m_posture.valid = true;
    m_posture.p_W[ik::index(ik::Joint::ElbowLeft)] = elbow_left;
    m_posture.p_W[ik::index(ik::Joint::ElbowRight)] = elbow_right;
    m_posture.stats.status = ik::SolveStatus::Converged;
    m_posture.stats.solve_time_us = 1.5;  // the interface's contract: the solver times itself
    return m_posture;
  }
  const ik::Posture& posture() const override { return m_posture; }
  int calls = 0, resets = 0;
  ik::EffectorGoals last_goals;
  Eigen::Vector3d elbow_left{0.0, 0.22, 1.1}, elbow_right{0.0, -0.22, 1.1};

 private:
  ik::Posture m_posture;
};

class DrawnSource : public FrameSource {
 public:
  explicit DrawnSource(int count) : m_count(count) {}
  SourceStatus next(StereoFrame& frame) override {
    if (m_next >= m_count) return {SourceState::EndOfStream, "end of drawn clip"};
    frame = test::drawFrame(m_calib, test::DrawnBody{}, m_next++, 1.0, m_rng);
    return {};
  }
  SourceStatus restart() override {
    m_next = 0;
    return {};
  }
  std::string describe() const override { return "drawn"; }
  std::optional<StereoCalibration> calibration() const override { return m_calib; }

 private:
  StereoCalibration m_calib = test::drawnRig();
  std::mt19937 m_rng{1};
  int m_count, m_next = 0;
};

TEST(FramePipeline, RunsVisionThenTheSolversOfTheModeWithTimings) {
  auto analytic = std::make_unique<RecordingSolver>(ik::SolverKind::Analytic);
  auto numeric = std::make_unique<RecordingSolver>(ik::SolverKind::Numeric);
  RecordingSolver* a = analytic.get();
  RecordingSolver* n = numeric.get();
  PipelineSettings settings;
  settings.solvers.mode = SolverMode::Analytic;
  FramePipeline pipeline(test::drawnRig(), test::drawnSkeleton(), settings, std::move(analytic),
                         std::move(numeric));
  DrawnSource source(6);
  StereoFrame frame;
  FrameResult result;
  for (int i = 0; i < 6; ++i) {
    ASSERT_EQ(source.next(frame).state, SourceState::Ok);
    result = FrameResult{};
    pipeline.process(frame, result);
  }
  EXPECT_TRUE(result.vision.valid);
  EXPECT_TRUE(result.goals.head_W.has_value());
  EXPECT_TRUE(a->last_goals.head_W.has_value());
  EXPECT_EQ(a->calls, 6);
  EXPECT_EQ(n->calls, 0);
  EXPECT_TRUE(result.analytic.valid);
  EXPECT_FALSE(result.numeric.valid);
  EXPECT_GT(result.timings.vision_us, 0.0);
  EXPECT_EQ(result.timings.analytic_us, 1.5) << "the solver's own time, not a second clock";
  EXPECT_EQ(result.timings.numeric_us, 0.0);
  // The solver's elbows come back as the wrist-line hints of the next frame.
  EXPECT_LT(cv::norm(result.vision.views[0].elbow_px[0] - projectLeft(test::drawnRig(), a->elbow_left)),
            1e-6);

  settings.solvers.mode = SolverMode::Both;
  pipeline.applySettings(settings);
  ASSERT_EQ(source.restart().state, SourceState::Ok);
  pipeline.reset();
  EXPECT_EQ(a->resets, 1);
  ASSERT_EQ(source.next(frame).state, SourceState::Ok);
  pipeline.process(frame, result);
  EXPECT_EQ(n->calls, 1);
}

class CountingStage : public PostureStage {
 public:
  void process(FrameResult& result) override {
    ++calls;
    saw_posture = result.analytic.valid;
  }
  double StageTimings::*timingField() const override { return &StageTimings::collision_us; }
  int calls = 0;
  bool saw_posture = false;
};

TEST(FramePipeline, PostureStagesRunAfterTheSolversAndAreTimed) {
  FramePipeline pipeline(test::drawnRig(), test::drawnSkeleton(), {},
                         std::make_unique<RecordingSolver>(ik::SolverKind::Analytic));
  auto stage = std::make_unique<CountingStage>();
  CountingStage* s = stage.get();
  pipeline.addPostureStage(std::move(stage));
  DrawnSource source(2);
  StereoFrame frame;
  FrameResult result;
  ASSERT_EQ(source.next(frame).state, SourceState::Ok);
  pipeline.process(frame, result);
  EXPECT_EQ(s->calls, 1);
  EXPECT_TRUE(s->saw_posture);
  EXPECT_GT(result.timings.collision_us, 0.0);
}

TEST(FramePipeline, SettingsChangeThroughARunnerCommand) {
  auto source = std::make_unique<DrawnSource>(1000);
  auto pipeline = std::make_unique<FramePipeline>(test::drawnRig(), test::drawnSkeleton());
  FramePipeline* p = pipeline.get();
  RunnerOptions options;
  options.real_time = false;
  Runner runner(std::move(source), std::move(pipeline), options);
  runner.start();
  runner.pause();
  runner.waitUntilNotRunning(10.0);
  PipelineSettings s;
  s.tracking3d.lost_after_frames = 3;
  runner.post(applySettingsCommand(s));
  runner.step();
  runner.waitUntilNotRunning(10.0);
  EXPECT_EQ(p->settings().tracking3d.lost_after_frames, 3);
  EXPECT_EQ(p->vision().settings().tracking3d.lost_after_frames, 3);
  s.tracking3d.lost_after_frames = -2;
  EXPECT_THROW(applySettingsCommand(s), SettingsError);  // refused on the caller's thread
  runner.stop();
}

}  // namespace
}  // namespace reachlab::pipeline

namespace reachlab::pipeline {
namespace {

// A solver whose posture is fixed: the drawn skeleton standing, its left arm out sideways.
class FixedPostureSolver : public ik::PostureSolver {
 public:
  explicit FixedPostureSolver(const ik::Skeleton& skeleton) {
    m_posture.solver = ik::SolverKind::Analytic;
    m_posture.p_W = skeleton.rest_W;
    const Eigen::Vector3d& shoulder = skeleton.rest(ik::Joint::ShoulderLeft);
    m_posture.p_W[ik::index(ik::Joint::ElbowLeft)] =
        shoulder + skeleton.upper_arm_length[0] * Eigen::Vector3d::UnitY();
    m_posture.p_W[ik::index(ik::Joint::WristLeft)] =
        shoulder + (skeleton.upper_arm_length[0] + skeleton.forearm_length[0]) * Eigen::Vector3d::UnitY();
    m_posture.com_W = ik::centreOfMass(m_posture.p_W, ik::massPoints(ik::SegmentMasses{}),
                                       skeleton.subject_height * Eigen::Vector3d::UnitX());
    m_posture.valid = true;
  }
  ik::SolverKind kind() const override { return ik::SolverKind::Analytic; }
  void reset() override {}
  const ik::Posture& solve(const ik::EffectorGoals& goals) override {
    last_goals = goals;
    return m_posture;
  }
  const ik::Posture& posture() const override { return m_posture; }
  ik::EffectorGoals last_goals;

 private:
  ik::Posture m_posture;
};

// The CoG goal is the silhouette centroid minus the last posture's bias, across the line of sight
// and (depth_correction) along it (and the raw centroid stays in the vision result); with the
// correction off it goes as measured.
TEST(FramePipeline, TheCogGoalLosesTheLastPosturesSilhouetteBias) {
  for (auto [correct, depth] : {std::pair{true, true}, std::pair{true, false}, std::pair{false, true}}) {
    SCOPED_TRACE(::testing::Message() << "area " << correct << " depth " << depth);
    PipelineSettings settings;
    settings.solvers.mode = SolverMode::Analytic;
    settings.cog.area_correction = correct;
    settings.cog.depth_correction = depth;
    auto solver = std::make_unique<FixedPostureSolver>(test::drawnSkeleton());
    FixedPostureSolver* s = solver.get();
    FramePipeline pipeline(test::drawnRig(), test::drawnSkeleton(), settings, std::move(solver), nullptr);
    SilhouetteCentroidModel model(test::drawnRig(), ik::bodySizesFor(test::drawnSkeleton()));
    const Eigen::Vector3d bias = *model.centroidBias(
        s->posture(), depth ? CentroidBiasParts::ArmsAcrossAndBodyDepth : CentroidBiasParts::ArmsAcrossSight);
    ASSERT_GT(bias.y(), 0.005);  // the raised left arm
    DrawnSource source(3);
    StereoFrame frame;
    FrameResult result;
    for (int i = 0; i < 3; ++i) {
      ASSERT_EQ(source.next(frame).state, SourceState::Ok);
      result = FrameResult{};
      pipeline.process(frame, result);
      ASSERT_TRUE(result.vision.cog_found);
      ASSERT_TRUE(result.goals.cog_W && s->last_goals.cog_W);
      const Eigen::Vector3d expected =
          i > 0 && correct ? Eigen::Vector3d(result.vision.cog_W - bias) : result.vision.cog_W;
      EXPECT_LT((*s->last_goals.cog_W - expected).norm(), 1e-9) << i;
      EXPECT_LT((*result.goals.cog_W - expected).norm(), 1e-9) << i;
    }
    pipeline.reset();  // forgets the bias: the next first frame goes as measured
    ASSERT_EQ(source.restart().state, SourceState::Ok);
    ASSERT_EQ(source.next(frame).state, SourceState::Ok);
    pipeline.process(frame, result);
    EXPECT_LT((*s->last_goals.cog_W - result.vision.cog_W).norm(), 1e-9);
  }
}

}  // namespace
}  // namespace reachlab::pipeline
