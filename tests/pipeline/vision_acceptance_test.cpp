// Acceptance of vision on the synthetic performer (issue 6): every built-in motion at 640x480
// with default noise; 3D error of the goals against the true head centre and wrist joint
// centres, the frames where hands cross or near the face reported apart, and no swaps.
#include <gtest/gtest.h>

#include <cstdio>

#include "reachlab/pipeline/evaluation/tracking_evaluation.h"
#include "reachlab/pipeline/frame/frame_pipeline.h"
#include "reachlab/pipeline/performer/synthetic_source.h"
#include "support/live_pipeline.h"

namespace reachlab::pipeline {
namespace {

TrackingEvaluation::Report runClip(const std::string& motion) {
  SyntheticSourceOptions options;
  options.motion = motion;
  SyntheticSource source(options);
  // Analytic IK in the loop: its elbows feed the next frame's wrist lines (paper §4).
  PipelineSettings settings;
  settings.solvers.mode = SolverMode::Analytic;
  const auto pipeline_ptr = reachlab::testing::livePipeline(source, settings);
  FramePipeline& pipeline = *pipeline_ptr;
  TrackingEvaluation evaluation;
  StereoFrame frame;
  while (source.next(frame).state == SourceState::Ok) {
    FrameResult result;
    result.index = frame.index;
    result.truth = frame.truth;
    pipeline.process(frame, result);
    evaluation.add(result);
  }
  return evaluation.report();
}

void print(const std::string& motion, const TrackingEvaluation::Report& r) {
  const char* names[3] = {"head", "wrist_left", "wrist_right"};
  std::printf("%-18s frames %d (close %d)\n", motion.c_str(), r.frames, r.close_frames);
  for (int k = 0; k < 3; ++k)
    std::printf(
        "  %-11s rmse %5.1f  median %5.1f  p95 %5.1f  max %6.1f mm [%d] | clear rmse %5.1f [%d] | close rmse "
        "%5.1f [%d] | no goal %d\n",
        names[k], r.all[k].rmse * 1e3, r.all[k].median * 1e3, r.all[k].p95 * 1e3, r.all[k].max * 1e3,
        r.all[k].count, r.clear[k].rmse * 1e3, r.clear[k].count, r.close[k].rmse * 1e3, r.close[k].count,
        r.missing_goal[k]);
  std::printf("  swaps %d/%d  lost frames head %d hand_l %d hand_r %d\n", r.swap_frames[0], r.swap_frames[1],
              r.state_frames[0][3], r.state_frames[1][3], r.state_frames[2][3]);
}

class VisionAcceptance : public ::testing::TestWithParam<std::string> {};

// Head target, no swaps, goals present, and the wrists no worse than measured with the 3D
// hand-axis wrist (worst clip 24.5-25.4 mm RMS run to run; 30 mm is the regression guard).
TEST_P(VisionAcceptance, HeadWithinTargetNoSwapsWristsBounded) {
  const TrackingEvaluation::Report r = runClip(GetParam());
  print(GetParam(), r);
  EXPECT_LE(r.all[0].rmse, 0.020);
  EXPECT_EQ(r.swap_frames[0], 0);
  EXPECT_EQ(r.swap_frames[1], 0);
  for (int k = 0; k < 3; ++k) EXPECT_LT(r.missing_goal[k], r.frames / 20) << k;  // goals present >95 %
  EXPECT_LE(r.all[1].rmse, 0.030);
  EXPECT_LE(r.all[2].rmse, 0.030);
}

// The wrist target (<= 25 mm RMS), on every clip. Worst clip elbow-sweep's right wrist,
// 23.3 mm: the hand is seen end-on there and its axis comes from the elbow prior, which the
// silhouette elbow cue (elbow_cue.h) now supplies (25.4 mm with the IK elbow alone). Vision is
// deterministic (evaluation_determinism_test.cpp), so the margin does not move run to run.
TEST_P(VisionAcceptance, WristsWithinTarget) {
  const TrackingEvaluation::Report r = runClip(GetParam());
  print(GetParam(), r);
  EXPECT_LE(r.all[1].rmse, 0.025);
  EXPECT_LE(r.all[2].rmse, 0.025);
}

INSTANTIATE_TEST_SUITE_P(BuiltinMotions, VisionAcceptance,
                         ::testing::Values("imaginary-box", "arm-flex", "lateral-reach", "far-lateral-reach",
                                           "forward-reach", "elbow-sweep", "hands-cross-face"),
                         [](const ::testing::TestParamInfo<std::string>& info) {
                           std::string n = info.param;
                           for (char& c : n)
                             if (c == '-') c = '_';
                           return n;
                         });

}  // namespace
}  // namespace reachlab::pipeline
