// The silhouette hip band on drawn masks (a pelvis, trunk and legs rasterised as capsules in both
// views of the default rig): the pelvis's depth is read from the sides of the hips once the hip
// width is learned, an arm hanging against the hips is not taken for their side, and a band out
// of sight keeps the last pelvis for the hold, then gives none.
#include <gtest/gtest.h>

#include <vector>

#include "capsule_masks.h"
#include "reachlab/ik/skeleton.h"
#include "reachlab/pipeline/performer/stereo_rig.h"
#include "reachlab/pipeline/vision/hip_band_cue.h"

namespace {

using namespace reachlab;
using Eigen::Vector3d;
using reachlab::testing::Capsule;
using reachlab::testing::drawMask;

constexpr double kHeight = 1.75;
// One pixel of disparity at the subject (2.5 m, f = 492 px, baseline 0.4 m): Z^2 / (f B) = 3.2 cm.
// The drawn capsules' edges are hard and vertical, so every row of the band crosses the same
// columns and their mean cannot be finer than that; the performer's rendered body measured
// 8 mm RMS (docs/results-history.md).
constexpr double kDisparityPixel = 0.035;

struct Body {
  Vector3d pelvis;  // the hip joints' mid-point
  // An arm hanging against the hip on the subject's left (0 = none): its axis's distance out from
  // the hip joint, metres (0.104 touches the hip's side).
  double left_arm_out = 0.0;
};

// The hips 0.18 m apart with the performer's pelvis radius, as wide up to the waist, a trunk
// above, two thighs below.
std::vector<Capsule> parts(const Body& b) {
  const Vector3d hl = b.pelvis + Vector3d(0, 0.09, 0), hr = b.pelvis - Vector3d(0, 0.09, 0);
  const Vector3d waist(0, 0, 0.07);
  std::vector<Capsule> p = {{hl, hr, 0.069},
                            {hl + waist, hr + waist, 0.069},
                            {b.pelvis + Vector3d(0, 0, 0.12), b.pelvis + Vector3d(0, 0, 0.5), 0.12},
                            {hl, hl + Vector3d(0, 0, -0.42), 0.06},
                            {hr, hr + Vector3d(0, 0, -0.42), 0.06}};
  if (b.left_arm_out > 0.0) {
    const Vector3d elbow = hl + Vector3d(0.02, b.left_arm_out, 0.2);
    p.push_back({elbow, elbow + Vector3d(0.03, 0, -0.27), 0.035});
  }
  return p;
}

struct Cue {
  pipeline::StereoCalibration rig = pipeline::makeStereoRig();
  pipeline::HipBandCue cue;
  explicit Cue(const pipeline::HipBandSettings& s = {}) {
    cue.configure(s);
    cue.reset();
  }
  // The arms where `b` has them (the left hanging against the hip when drawn, else out of the band).
  const pipeline::HipBandResult& run(const Body& b, const Vector3d& prior_pelvis) {
    const std::vector<Capsule> drawn = parts(b);
    const cv::Mat left = drawMask(rig, 0, drawn), right = drawMask(rig, 1, drawn);
    return runOn(left, right, b, prior_pelvis);
  }
  const pipeline::HipBandResult& runOn(const cv::Mat& left, const cv::Mat& right, const Body& b,
                                       const Vector3d& prior_pelvis) {
    std::array<pipeline::HipBandArm, 2> arms;
    const Vector3d hl = b.pelvis + Vector3d(0, 0.09, 0);
    const Vector3d shoulder_l = b.pelvis + Vector3d(0, 0.19, 0.55);
    if (b.left_arm_out > 0.0) {
      const Vector3d elbow = hl + Vector3d(0.02, b.left_arm_out, 0.2);
      arms[0] = {{shoulder_l, elbow, elbow + Vector3d(0.03, 0, -0.27), elbow + Vector3d(0.04, 0, -0.42)},
                 true};
    } else {  // raised forward, out of the band
      arms[0] = {{shoulder_l, shoulder_l + Vector3d(0.3, 0, 0), shoulder_l + Vector3d(0.55, 0, 0),
                  shoulder_l + Vector3d(0.7, 0, 0)},
                 true};
    }
    arms[1] = {{shoulder_l - Vector3d(0, 0.38, 0), shoulder_l + Vector3d(0.3, -0.38, 0),
                shoulder_l + Vector3d(0.55, -0.38, 0), shoulder_l + Vector3d(0.7, -0.38, 0)},
               true};
    const std::array<Vector3d, 2> hips = {prior_pelvis + Vector3d(0, 0.09, 0),
                                          prior_pelvis - Vector3d(0, 0.09, 0)};
    return cue.process({&left, &right}, rig, hips, arms, kHeight);
  }
};

TEST(HipBandCue, ThePelvisDepthIsReadFromTheSidesOfTheHipsOnceTheirWidthIsLearned) {
  const pipeline::HipBandSettings settings;
  Cue c(settings);
  const Body standing{Vector3d(0.0, 0.0, 0.93)};
  for (int frame = 0; frame < settings.learn_frames; ++frame) {
    EXPECT_FALSE(c.run(standing, standing.pelvis).found) << "learning the hip width, frame " << frame;
  }
  // The capsules' sides: 0.18 + 2 x 0.069 m apart.
  EXPECT_NEAR(c.cue.learnedWidth(), 0.318, 0.012);
  const pipeline::HipBandResult& r = c.run(standing, standing.pelvis);
  ASSERT_TRUE(r.found);
  EXPECT_FALSE(r.held);
  EXPECT_GE(r.rows, settings.min_rows);
  EXPECT_NEAR(r.p_W.x(), 0.0, kDisparityPixel);
  EXPECT_NEAR(r.p_W.y(), 0.0, 0.005);
  // The whole body leaning 0.17 m toward the cameras over its feet (the lean before a rise onto
  // the toes), read with last frame's hips 3 cm behind: the depth follows within a pixel of
  // disparity. (Without the band both solvers hold the CoM's depth at the standing place: the
  // silhouettes' centroid depth is 2-6 cm off.)
  for (double forward : {0.06, 0.12, 0.17}) {
    const Body leaning{Vector3d(forward, -0.01, 0.92)};
    const pipeline::HipBandResult& lean = c.run(leaning, leaning.pelvis - Vector3d(0.03, 0, 0));
    ASSERT_TRUE(lean.found) << forward;
    EXPECT_NEAR(lean.p_W.x(), forward, kDisparityPixel) << forward;
    EXPECT_NEAR(lean.p_W.y(), -0.01, 0.005) << forward;
  }
  // And the hips going back 0.1 m (a bow's, or a reach's counterweight).
  const pipeline::HipBandResult& back = c.run(Body{Vector3d(-0.1, 0.0, 0.93)}, Vector3d(-0.07, 0.0, 0.93));
  EXPECT_FALSE(back.held);
  ASSERT_TRUE(back.found);
  EXPECT_NEAR(back.p_W.x(), -0.1, kDisparityPixel);
}

// A real person's arm hangs against the hip: the run's edge is then the arm's, 4-9 cm ahead of
// the hips (CMU 115_02 without this check: its goal 85 mm off). The rows where the arm passes an
// edge are left out; without the check the arm's edge is taken for the hips'.
// A cue with `settings` that has learned the standing hips' width.
Cue learnedOn(const Body& standing, const pipeline::HipBandSettings& settings) {
  Cue cue(settings);
  for (int frame = 0; frame < settings.learn_frames; ++frame) cue.run(standing, standing.pelvis);
  return cue;
}

TEST(HipBandCue, AnArmHangingAgainstTheHipIsNotTakenForItsSide) {
  const Body standing{Vector3d(0.0, 0.0, 0.93)};
  const Body arm_down{standing.pelvis, 0.1};
  pipeline::HipBandSettings settings;
  Cue checked = learnedOn(standing, settings);
  settings.arm_clearance_m = 0.0;
  Cue unchecked = learnedOn(standing, settings);
  ASSERT_TRUE(checked.run(standing, standing.pelvis).found);
  ASSERT_TRUE(unchecked.run(standing, standing.pelvis).found);
  // The hanging arm's run is wider than the hips, so the width alone already drops most rows;
  // what the check adds is that no row with the arm at its edge is kept.
  const pipeline::HipBandResult& with = checked.run(arm_down, standing.pelvis);
  EXPECT_FALSE(with.found && !with.held) << "measured through the arm at " << with.p_W.transpose();
  settings.arm_clearance_m = 0.06;
  settings.width_tolerance = 0.5;  // a tolerant width: only the arm check is left to refuse it
  Cue wide_checked = learnedOn(standing, settings);
  settings.arm_clearance_m = 0.0;
  Cue wide_unchecked = learnedOn(standing, settings);
  const pipeline::HipBandResult& taken = wide_unchecked.run(arm_down, standing.pelvis);
  ASSERT_TRUE(taken.found);
  EXPECT_FALSE(taken.held);
  EXPECT_GT(taken.width_m, wide_unchecked.cue.learnedWidth() + 0.03) << "the arm's edge was taken";
  const pipeline::HipBandResult& refused = wide_checked.run(arm_down, standing.pelvis);
  EXPECT_FALSE(refused.found && !refused.held) << refused.rows << " rows, width " << refused.width_m;
}

TEST(HipBandCue, ABandOutOfSightKeepsTheLastPelvisForTheHoldThenGivesNone) {
  const pipeline::HipBandSettings settings;
  Cue c(settings);
  const Body standing{Vector3d(0.05, 0.0, 0.93)};
  for (int frame = 0; frame <= settings.learn_frames; ++frame) c.run(standing, standing.pelvis);
  ASSERT_TRUE(c.cue.result().found);
  const Vector3d last = c.cue.result().p_W;
  const cv::Mat empty(c.rig.image_size, CV_8UC1, cv::Scalar(0));
  for (int frame = 1; frame <= settings.hold_frames; ++frame) {
    const pipeline::HipBandResult& r = c.runOn(empty, empty, standing, standing.pelvis);
    ASSERT_TRUE(r.found && r.held) << frame;
    EXPECT_EQ(r.p_W, last);
  }
  EXPECT_FALSE(c.runOn(empty, empty, standing, standing.pelvis).found);
  // A mask of the wrong type, or none at all, is no evidence either (and no crash).
  const cv::Mat wrong(c.rig.image_size, CV_8UC3, cv::Scalar(255, 255, 255));
  EXPECT_FALSE(c.runOn(wrong, wrong, standing, standing.pelvis).found);
  // After a reset the width is learned again.
  c.cue.reset();
  EXPECT_EQ(c.cue.learnedWidth(), 0.0);
  EXPECT_FALSE(c.run(standing, standing.pelvis).found);
}

}  // namespace
