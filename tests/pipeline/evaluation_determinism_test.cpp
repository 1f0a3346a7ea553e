// `evaluate` is a measurement: the same motion and seed must give the same numbers, in a fresh
// process or after other runs in the same one. Heap reuse once leaked into the silhouette (the
// segmenter's morphology read the stale pixels around its work box), so two runs in one process
// differed in the 4th digit and the elbow-sweep wrist moved across the 25 mm target run to run.
#include <gtest/gtest.h>

#include <cstring>
#include <optional>
#include <vector>

#include "reachlab/pipeline/evaluation/evaluation.h"
#include "reachlab/pipeline/frame/frame_pipeline.h"
#include "reachlab/pipeline/performer/synthetic_source.h"
#include "support/live_pipeline.h"

namespace {

using namespace reachlab;

pipeline::EvaluationResult evaluateElbowSweep() {
  pipeline::EvaluationOptions o;
  o.source.motion = "elbow-sweep";
  o.source.appearance.seed = 3;
  o.source.seconds = 2.0;  // the stale pixels changed results from the first frame on
  o.pik_steps = {5};
  return pipeline::runEvaluation(o);
}

void expectIdentical(const ik::ErrorStatistics& a, const ik::ErrorStatistics& b, const char* what) {
  EXPECT_EQ(a.count(), b.count()) << what;
  EXPECT_EQ(a.rmse(), b.rmse()) << what;  // bit-identical, not merely close
  EXPECT_EQ(a.max(), b.max()) << what;
}

TEST(EvaluationDeterminism, TwoRunsOfOneSeedGiveIdenticalNumbers) {
  const pipeline::EvaluationResult first = evaluateElbowSweep();
  const pipeline::EvaluationResult second = evaluateElbowSweep();
  ASSERT_EQ(first.frames, second.frames);
  ASSERT_GE(first.frames, 60);
  expectIdentical(first.vision_head, second.vision_head, "vision head");
  expectIdentical(first.vision_wrist[0], second.vision_wrist[0], "vision wrist left");
  expectIdentical(first.vision_wrist[1], second.vision_wrist[1], "vision wrist right");
  ASSERT_EQ(first.solvers.size(), second.solvers.size());
  for (std::size_t s = 0; s < first.solvers.size(); ++s)
    for (std::size_t p = 0; p < ik::kComparedPointCount; ++p) {
      const auto point = static_cast<ik::ComparedPoint>(p);
      const std::string what = first.solvers[s].name + " " + std::string(ik::comparedPointName(point));
      expectIdentical(first.solvers[s].truth.of(point), second.solvers[s].truth.of(point), what.c_str());
    }
}

// Every goal of every frame, so a difference shows where it starts.
using Goals = std::vector<ik::EffectorGoals>;

Goals goalsOf(const std::string& motion) {
  pipeline::SyntheticSourceOptions options;
  options.motion = motion;
  options.seconds = 2.0;
  pipeline::SyntheticSource source(options);
  pipeline::PipelineSettings settings;
  settings.solvers.mode = pipeline::SolverMode::Analytic;  // its elbows feed vision back
  const auto pipeline = reachlab::testing::livePipeline(source, settings);
  Goals goals;
  pipeline::StereoFrame frame;
  pipeline::FrameResult result;
  while (source.next(frame).state == pipeline::SourceState::Ok) {
    pipeline->process(frame, result);
    goals.push_back(result.goals);
  }
  return goals;
}

// Bitwise: -0.0 vs 0.0 or any last-bit difference counts.
bool sameBits(const std::optional<Eigen::Vector3d>& a, const std::optional<Eigen::Vector3d>& b) {
  if (a.has_value() != b.has_value()) return false;
  return !a || std::memcmp(a->data(), b->data(), 3 * sizeof(double)) == 0;
}

TEST(EvaluationDeterminism, SameClipGivesBitIdenticalGoalsFrameByFrameAfterOtherRuns) {
  const Goals first = goalsOf("elbow-sweep");
  goalsOf("imaginary-box");  // other images through other allocations in between
  const Goals second = goalsOf("elbow-sweep");
  ASSERT_EQ(first.size(), second.size());
  ASSERT_GE(first.size(), 60u);
  int differing = 0, first_differing = -1;
  for (std::size_t i = 0; i < first.size(); ++i) {
    const bool same = sameBits(first[i].head_W, second[i].head_W) &&
                      sameBits(first[i].wrist_left_W, second[i].wrist_left_W) &&
                      sameBits(first[i].wrist_right_W, second[i].wrist_right_W) &&
                      sameBits(first[i].cog_W, second[i].cog_W);
    if (!same && differing++ == 0) first_differing = static_cast<int>(i);
  }
  EXPECT_EQ(differing, 0) << "first differing frame " << first_differing;
}

}  // namespace
