// The statistics behind `reachlab-cli bench` and `evaluate`: timing order statistics, collision
// precision/recall, and one short evaluation whose errors must match their definitions.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numeric>
#include <random>
#include <string>
#include <vector>

#include "evaluation/truth_goals.h"
#include "reachlab/pipeline/evaluation/evaluation.h"
#include "reachlab/pipeline/evaluation/speed_benchmark.h"

namespace {

using namespace reachlab;

TEST(SpeedBenchmark, SummaryOfOneToHundredInAnyOrder) {
  std::vector<double> v(100);
  std::iota(v.begin(), v.end(), 1.0);
  std::mt19937 rng(7);
  for (int trial = 0; trial < 20; ++trial) {
    std::shuffle(v.begin(), v.end(), rng);
    const pipeline::TimingSummary s = pipeline::summarizeTimings(v);
    EXPECT_EQ(s.samples, 100u);
    EXPECT_DOUBLE_EQ(s.median, 50.5);
    EXPECT_DOUBLE_EQ(s.p95, 95.0);  // nearest rank: ceil(0.95 * 100) = 95th value
    EXPECT_DOUBLE_EQ(s.mean, 50.5);
    EXPECT_DOUBLE_EQ(s.min, 1.0);
    EXPECT_DOUBLE_EQ(s.max, 100.0);
  }
}

TEST(SpeedBenchmark, PercentilesAreSampleValuesBetweenMinAndMax) {
  std::mt19937 rng(11);
  std::lognormal_distribution<double> time(2.0, 0.8);
  for (int n = 1; n < 60; ++n) {
    std::vector<double> v(static_cast<std::size_t>(n));
    for (double& x : v) x = time(rng);
    const pipeline::TimingSummary s = pipeline::summarizeTimings(v, v);
    EXPECT_LE(s.min, s.median);
    EXPECT_LE(s.median, s.p95);
    EXPECT_LE(s.p95, s.max);
    EXPECT_NE(std::find(v.begin(), v.end(), s.p95), v.end());
    EXPECT_DOUBLE_EQ(s.cpu_median, s.median);
    EXPECT_DOUBLE_EQ(s.cpu_p95, s.p95);
  }
  const pipeline::TimingSummary empty = pipeline::summarizeTimings({});
  EXPECT_EQ(empty.samples, 0u);
  EXPECT_EQ(empty.median, 0.0);
}

TEST(Evaluation, CollisionPrecisionAndRecall) {
  pipeline::CollisionConfusion c;
  EXPECT_FALSE(c.precision());
  EXPECT_FALSE(c.recall());
  c.true_positive = 3;
  c.false_positive = 1;
  c.false_negative = 2;
  c.true_negative = 10;
  EXPECT_DOUBLE_EQ(*c.precision(), 0.75);
  EXPECT_DOUBLE_EQ(*c.recall(), 0.6);
  EXPECT_EQ(c.predicted_colliding(), 4u);
}

// 0.3 s of a built-in motion at 320x240 with the true goals: short evaluations for the tests.
pipeline::EvaluationOptions shortTruthGoalRun(const std::string& motion) {
  pipeline::EvaluationOptions o;
  o.source.motion = motion;
  o.source.seconds = 0.3;
  o.source.rig.image_size = {320, 240};
  o.goals_from_truth = true;
  return o;
}

// Solvers fed the true goals reach them: the analytic wrists sit on the true wrists, and every
// PIK budget's goal error equals its truth error for the wrists (the goals are the truth).
TEST(Evaluation, TruthGoalsMakeGoalAndTruthWristErrorsAgree) {
  const pipeline::EvaluationOptions o = shortTruthGoalRun("arm-flex");
  const pipeline::EvaluationResult r = pipeline::runEvaluation(o);
  ASSERT_EQ(r.solvers.size(), 5u);
  EXPECT_GE(r.frames, 9);
  for (const pipeline::SolverEvaluation& s : r.solvers) {
    for (int side = 0; side < 2; ++side) {
      const auto point = side == 0 ? ik::ComparedPoint::WristLeft : ik::ComparedPoint::WristRight;
      ASSERT_EQ(s.goal[side].count(), static_cast<std::size_t>(r.frames)) << s.name;
      EXPECT_NEAR(s.goal[side].rmse(), s.truth.of(point).rmse(), 1e-9) << s.name;
    }
  }
  EXPECT_DOUBLE_EQ(r.solvers.front().truth.of(ik::ComparedPoint::Head).rmse(), 0.0);
  EXPECT_THROW(pipeline::runEvaluation([] {
                 pipeline::EvaluationOptions bad;
                 bad.live_pik_steps = 7;
                 return bad;
               }()),
               std::invalid_argument);
}

// The true goals include the feet: the legged PIK steps with the true ankles. Without them
// (before goalsFromTruth) it stood on the calibration feet through side-step-reach's step,
// PIK5 pelvis 89.9 mm RMS against the truth; with them 16.7 mm was measured.
TEST(Evaluation, TruthGoalsCarryTheTrueAnklesAsFootGoals) {
  pipeline::EvaluationOptions o;
  o.source.motion = "side-step-reach";
  o.goals_from_truth = true;
  const pipeline::EvaluationResult r = pipeline::runEvaluation(o);
  const double pelvis = r.solver("pik5")->truth.of(ik::ComparedPoint::Pelvis).rmse();
  RecordProperty("pik5_pelvis_mm", std::to_string(1000 * pelvis));
  EXPECT_LT(pelvis, 0.040) << "PIK5 pelvis RMS " << 1000 * pelvis << " mm";
  // The feet as the foot cue has them: planted while on the floor.
  ik::ReferenceJoints standing;
  standing.p_W[ik::index(ik::Joint::AnkleLeft)] = {0.0, 0.1, 0.08};
  standing.p_W[ik::index(ik::Joint::AnkleRight)] = {0.0, -0.1, 0.08};
  const std::array<double, 2> first = pipeline::ankleHeights(standing);
  standing.p_W[ik::index(ik::Joint::AnkleRight)].z() += 0.05;  // the right foot lifted
  const ik::EffectorGoals goals = pipeline::goalsFromTruth(standing, first);
  ASSERT_TRUE(goals.foot_left && goals.foot_right);
  EXPECT_TRUE(goals.foot_left->planted);
  EXPECT_FALSE(goals.foot_right->planted);
  EXPECT_EQ(goals.foot_right->ankle_W, standing.p_W[ik::index(ik::Joint::AnkleRight)]);
}

// The paper's protocol (--pik-cold-start 0): every PIK budget starts from the calibration
// posture with its own steps, so one step per frame lags the box held from the first frame;
// the live default lets the first frame take 30 steps and PIK + 1 then tracks.
TEST(Evaluation, ColdStartZeroGivesEachPikItsOwnBudgetFromTheFirstFrame) {
  pipeline::EvaluationOptions o = shortTruthGoalRun("imaginary-box");
  // The paper's protocol calibrates on the symmetric stance before the task, not on the box.
  o.calibration.on_calibration_posture = true;
  const pipeline::EvaluationResult live = pipeline::runEvaluation(o);
  o.pik_cold_start_steps = 0;
  const pipeline::EvaluationResult paper = pipeline::runEvaluation(o);
  EXPECT_EQ(paper.pik_cold_start_steps, 0);
  const double live_rmse = live.solver("pik1")->goal[0].rmse(),
               paper_rmse = paper.solver("pik1")->goal[0].rmse();
  std::printf("[cold start] pik1 left wrist to goal over 0.3 s: live %.2f mm, paper protocol %.2f mm\n",
              1e3 * live_rmse, 1e3 * paper_rmse);
  EXPECT_LT(live_rmse, 0.002);
  EXPECT_GT(paper_rmse, 10.0 * live_rmse);
  o.pik_cold_start_steps = -1;
  EXPECT_THROW(pipeline::runEvaluation(o), std::invalid_argument);
}

}  // namespace
