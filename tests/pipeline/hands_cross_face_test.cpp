// The hands-cross-face motion (issue 6: "frames where hands cross or touch the face"): that it
// does what it claims (hands on the wrong sides, a hand at the face) without the body passing
// through itself, and that vision keeps left and right apart through it.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>

#include "reachlab/pipeline/evaluation/evaluation.h"
#include "reachlab/pipeline/evaluation/tracking_evaluation.h"
#include "reachlab/pipeline/frame/frame_pipeline.h"
#include "reachlab/pipeline/performer/synthetic_source.h"
#include "support/live_pipeline.h"

namespace reachlab::pipeline {
namespace {

using V = Eigen::Vector3d;

// Closest distance between segments [p0, p1] and [q0, q1] (sampled finely: the segments are
// short and the check is coarse by design).
double segmentDistance(const V& p0, const V& p1, const V& q0, const V& q1) {
  double best = 1e9;
  constexpr int kSteps = 60;
  for (int i = 0; i <= kSteps; ++i) {
    const V p = p0 + (p1 - p0) * (double(i) / kSteps);
    // Closest point of the other segment to p, exactly.
    const V d = q1 - q0;
    const double t = std::clamp((p - q0).dot(d) / std::max(1e-12, d.squaredNorm()), 0.0, 1.0);
    best = std::min(best, (p - (q0 + t * d)).norm());
  }
  return best;
}

struct Forearm {
  V elbow, end;
};

Forearm forearmOf(const PerformerModel& m, const PerformerPose& pose, int s) {
  const Bone bone = static_cast<Bone>(index(Bone::ForearmLeft) + s);
  const Eigen::Isometry3d& X = pose[bone];
  return {X.translation(), X * (0.97 * m.tip_B[index(bone)])};
}

TEST(HandsCrossFace, CrossesTouchesTheFaceAndStaysPhysicallyPlausible) {
  const PerformerModel m = makePerformerModel(1.75);
  const auto motion = makeBuiltinMotion("hands-cross-face", m);
  PerformerPose pose;
  double min_forearm_gap = 1e9, min_chest_margin = 1e9, min_head_margin = 1e9;
  double min_crossed = 1e9, min_hand_face = 1e9;
  for (double t = 0.0; t <= motion->duration(); t += 0.02) {
    motion->evaluate(t, pose);
    const Forearm fl = forearmOf(m, pose, 0), fr = forearmOf(m, pose, 1);
    // Forearm capsules (radius 0.04 m at the elbow, 0.032 m at the wrist): never through each other.
    min_forearm_gap =
        std::min(min_forearm_gap, segmentDistance(fl.elbow, fl.end, fr.elbow, fr.end) - 2 * 0.04);
    // Forearms never inside the chest: the chest as an elliptic cylinder of semi-axes
    // 0.105 x 0.165 m (its largest section) in the chest frame, inflated by the forearm radius.
    const Eigen::Isometry3d X_CW = pose[Bone::Chest].inverse();
    for (const Forearm& f : {fl, fr})
      for (int i = 0; i <= 20; ++i) {
        const V p = X_CW * (f.elbow + (f.end - f.elbow) * (i / 20.0));
        if (p.z() < -0.05 || p.z() > 0.09 * m.height + 0.06) continue;
        const double e = std::hypot(p.x() / (0.105 + 0.04), p.y() / (0.165 + 0.04));
        min_chest_margin = std::min(min_chest_margin, e - 1.0);
      }
    // Hands never inside the head: hand centre outside the face ellipsoid (semi-axes 0.095,
    // 0.08, 0.115 m) grown by the hand's half thickness (0.024 m).
    const V head = headCentre(m, pose);
    const Eigen::Matrix3d R_WH = pose[Bone::Head].linear();
    const V hl = handCentre(m, pose, ik::Side::Left), hr = handCentre(m, pose, ik::Side::Right);
    for (const V& h : {hl, hr}) {
      const V p = R_WH.transpose() * (h - head);
      const double e = (p.array() / (V(0.095, 0.08, 0.115).array() + 0.024)).matrix().norm();
      min_head_margin = std::min(min_head_margin, e - 1.0);
    }
    // Crossed: the left hand (subject's left = +y) further right than the right hand.
    min_crossed = std::min(min_crossed, hl.y() - hr.y());
    min_hand_face = std::min(min_hand_face, (hr - head).norm());
  }
  std::printf("forearm gap %.3f m, chest margin %.3f, head margin %.3f, crossed %.3f m, hand-face %.3f m\n",
              min_forearm_gap, min_chest_margin, min_head_margin, min_crossed, min_hand_face);
  EXPECT_GT(min_forearm_gap, 0.0);
  EXPECT_GT(min_chest_margin, 0.0);
  EXPECT_GT(min_head_margin, 0.0);
  EXPECT_LT(min_crossed, -0.10);   // the hands really swap sides (hand centres 10 cm past each other)
  EXPECT_LT(min_hand_face, 0.16);  // and the right hand reaches the face
}

// Vision through the crossing and the hand on the face (640x480, default noise, analytic IK
// feeding the elbows back): no swaps, no goal lost, and the issue 6 targets (head <= 20 mm,
// wrists <= 25 mm RMS) over all frames, the close ones (hands together, a hand at the face)
// printed apart. Before the joint two-view association and the split of merged blobs this
// clip had 23 swap frames and the right wrist at 559 mm RMS: a pairing of one hand's blob in
// the left image with the other's in the right made a ghost point up to a metre off.
// Measured now: head 3.3 mm, wrists 10.8 / 21.0 mm RMS (close frames 20.7 / 26.0 mm), 86
// occluded hand-frames; evaluate (both solvers feeding back) 3.3 / 12.2 / 20.9 mm. The right
// wrist's largest share is the crossed hold: the hand axis lies near the epipolar planes there
// and its tilt toward the cameras comes from the priors (22 degrees off).
TEST(HandsCrossFace, VisionKeepsLeftAndRightApartThroughMergesWithBoundedErrors) {
  SyntheticSourceOptions options;
  options.motion = "hands-cross-face";
  SyntheticSource source(options);
  PipelineSettings settings;
  settings.solvers.mode = SolverMode::Analytic;
  const auto pipeline = reachlab::testing::livePipeline(source, settings);
  TrackingEvaluation evaluation;
  StereoFrame frame;
  int occluded_hand_frames = 0;
  while (source.next(frame).state == SourceState::Ok) {
    FrameResult result;
    result.index = frame.index;
    result.truth = frame.truth;
    pipeline->process(frame, result);
    evaluation.add(result);
    for (Effector e : {Effector::HandLeft, Effector::HandRight})
      if (result.vision.effectors[index(e)].state == TrackState::Occluded) ++occluded_hand_frames;
  }
  const TrackingEvaluation::Report r = evaluation.report();
  const char* names[3] = {"head", "wrist_left", "wrist_right"};
  std::printf("frames %d, close %d, occluded hand-frames %d, swaps %d/%d\n", r.frames, r.close_frames,
              occluded_hand_frames, r.swap_frames[0], r.swap_frames[1]);
  for (int k = 0; k < 3; ++k)
    std::printf(
        "  %-11s all rmse %5.1f max %6.1f [%d] | clear rmse %5.1f max %6.1f [%d] | close rmse %5.1f max "
        "%6.1f [%d] | no goal %d\n",
        names[k], r.all[k].rmse * 1e3, r.all[k].max * 1e3, r.all[k].count, r.clear[k].rmse * 1e3,
        r.clear[k].max * 1e3, r.clear[k].count, r.close[k].rmse * 1e3, r.close[k].max * 1e3, r.close[k].count,
        r.missing_goal[k]);
  EXPECT_GE(r.close_frames, 30);        // the clip really has crossing / face frames
  EXPECT_GE(occluded_hand_frames, 30);  // and vision saw them merged
  EXPECT_EQ(r.swap_frames[0], 0);
  EXPECT_EQ(r.swap_frames[1], 0);
  for (int k = 0; k < 3; ++k) EXPECT_EQ(r.missing_goal[k], 0) << names[k];
  EXPECT_LE(r.all[0].rmse, 0.020);
  EXPECT_LE(r.all[1].rmse, 0.025);
  EXPECT_LE(r.all[2].rmse, 0.025);
}

// evaluate reports the merged frames (hands crossing, a hand at the face) apart: the crossing
// of the first 2.5 s has them, and their errors are a subset of the totals.
TEST(HandsCrossFace, EvaluationReportsTheMergedFramesApart) {
  EvaluationOptions o;
  o.source.motion = "hands-cross-face";
  o.source.seconds = 2.5;
  o.pik_steps = {5};
  const EvaluationResult r = runEvaluation(o);
  EXPECT_GE(r.merged_frames, 10u);
  EXPECT_LT(r.merged_frames, static_cast<std::size_t>(r.frames));
  EXPECT_EQ(r.vision_head_merged.count() + r.lost_frames[0] >= r.merged_frames, true);
  EXPECT_LE(r.vision_head_merged.count(), r.vision_head.count());
  for (int s = 0; s < 2; ++s) {
    EXPECT_GT(r.vision_wrist_merged[s].count(), 0u);
    EXPECT_LE(r.vision_wrist_merged[s].count(), r.merged_frames);
    EXPECT_LE(r.vision_wrist_merged[s].max(), r.vision_wrist[s].max());
  }
}

}  // namespace
}  // namespace reachlab::pipeline
