// `collide`'s scoring, moved out of the command into pipeline evaluation (issue 19): the forward
// reach into the cube behind the bench, scored against the performer's true body.
#include "reachlab/pipeline/evaluation/collision_evaluation.h"

#include <gtest/gtest.h>

#include <cstdlib>
#include <stdexcept>
#include <string>

#include "reachlab/pipeline/scene/scene_file.h"

namespace reachlab::pipeline {
namespace {

TEST(CollisionEvaluation, ForwardReachIntoTheCubeIsFoundOnTimeByBothSolvers) {
  CollisionEvaluationOptions options;
  options.vision_goals = false;  // true goals: IK and collision alone
  const CollisionEvaluation e = evaluateCollisions(loadScene("behind-cube"), options);
  ASSERT_EQ(e.clips.size(), 1u);
  const CollisionClip& clip = e.clips[0];
  EXPECT_EQ(clip.frames, e.frames);
  EXPECT_GT(e.true_collision_frames, 30);
  ASSERT_GE(clip.first_true_collision, 0);
  EXPECT_LT(clip.truth_min_distance, 0.0);  // the true body goes into the cube
  for (std::size_t s = 0; s < 2; ++s) {
    const CollisionSolverScore& score = e.score[s];
    EXPECT_EQ(score.frames.true_positive + score.frames.false_positive + score.frames.false_negative +
                  score.frames.true_negative,
              static_cast<std::size_t>(e.frames))
        << s;
    // The true body goes 1.35 cm deep: a centimetre of the clicked skeleton decides the frames at
    // the edges. 1.0 and 0.93 (5 of 71 frames late) on the stance-prior skeleton of seed 1 (1.0 for
    // both before it), 1.0 and 0.86 (10 late) with the head prior. Over click seeds 1-10 (collide
    // --goals truth) the head prior took the numeric recall's mean 0.79 -> 0.87 (seed 8 0 -> 0.83,
    // seed 5 still 0) and the analytic's 1.0 -> 0.99 (seed 5 0.89): docs/results-history.md.
    // The neck leaning 0.75 / 0.65 of the trunk (chosen on the tuning subset) moved seed 1 to 0.96
    // and 0.75 (18 late), the ten seeds' means to 0.97 and 0.85; the stature at ease to 0.95 and
    // 0.96 (the true body, in its own sizes, 73 frames in), means 0.96 and 0.87.
    ASSERT_TRUE(score.frames.recall());
    EXPECT_GE(*score.frames.recall(), 0.7) << s;
    ASSERT_TRUE(score.frames.precision());
    EXPECT_GT(*score.frames.precision(), 0.75) << s;  // 0.88 and 0.82 when written
    ASSERT_EQ(score.onset_error.size(), 1u);
    EXPECT_LE(std::abs(score.onset_error[0]), 10) << s;  // frames early (−) or late
    ASSERT_TRUE(score.meanDepth());
    EXPECT_GT(*score.meanDepth(), 0.0);
  }
  EXPECT_EQ(e.stage_us.size(), static_cast<std::size_t>(e.frames));
  EXPECT_GT(e.reach[0].sample_counts.total(), 0u);
}

TEST(CollisionEvaluation, AnUnknownMotionIsRefusedByName) {
  CollisionEvaluationOptions options;
  options.motions = {"no-such-motion"};
  try {
    evaluateCollisions(loadScene("behind-cube"), options);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("no-such-motion"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace reachlab::pipeline
