// The silhouette elbow cue on drawn masks (a torso and a bent arm rasterised as capsules in
// both views of the default rig), and end to end on the elbow-sweep performer: the cue must
// bring both solvers' elbows close to the truth where the wrists alone cannot.
#include <gtest/gtest.h>

#include <cmath>
#include <opencv2/imgproc.hpp>

#include "capsule_masks.h"
#include "reachlab/pipeline/evaluation/evaluation.h"
#include "reachlab/pipeline/performer/stereo_rig.h"
#include "reachlab/pipeline/vision/elbow_cue.h"

namespace {

using namespace reachlab;
using Eigen::Vector3d;

using reachlab::testing::Capsule;
using reachlab::testing::drawMask;

struct Arm {
  Vector3d shoulder, elbow, wrist;
  double l1, l2;
};

// A right arm whose elbow lies on its swivel circle at swivel `psi` (0 = down, measured toward
// n × down, the same convention as the cue's candidates).
Arm rightArm(const Vector3d& shoulder, const Vector3d& wrist, double l1, double l2, double psi) {
  const double d = (wrist - shoulder).norm();
  const Vector3d n = (wrist - shoulder) / d;
  const double ca = (l1 * l1 + d * d - l2 * l2) / (2 * l1 * d);
  const Vector3d c = shoulder + l1 * ca * n;
  const double h = l1 * std::sqrt(1 - ca * ca);
  Vector3d u = -Vector3d::UnitZ() + n.z() * n;
  u.normalize();
  const Vector3d v = n.cross(u);
  return {shoulder, c + h * (std::cos(psi) * u + std::sin(psi) * v), wrist, l1, l2};
}

std::vector<Capsule> body(const Arm& arm) {
  return {{{0, 0, 0.9}, {0, 0, 1.42}, 0.16},                         // torso
          {{0, 0, 1.55}, {0, 0, 1.65}, 0.1},                         // head
          {arm.shoulder, arm.elbow, 0.045},                          // upper arm
          {arm.elbow, arm.wrist, 0.04},                              // forearm
          {arm.wrist, arm.wrist + Vector3d(0.05, 0, -0.03), 0.04}};  // hand
}

pipeline::ElbowCueArm cueArm(const Arm& arm) {
  pipeline::ElbowCueArm a;
  a.shoulder_W = arm.shoulder;
  a.wrist_W = arm.wrist;
  a.upper_arm = arm.l1;
  a.forearm = arm.l2;
  return a;
}

// The swivel that puts the elbow farthest to the subject's right (world −y).
double outwardSwivel(const Vector3d& shoulder, const Vector3d& wrist, double l1, double l2) {
  double best = 0.0, best_y = 1e9;
  for (int k = 0; k < 3600; ++k) {
    const double psi = 2 * M_PI * k / 3600;
    const double y = rightArm(shoulder, wrist, l1, l2, psi).elbow.y();
    if (y < best_y) best_y = y, best = psi;
  }
  return best;
}

TEST(ElbowCue, FindsAnElbowSwungOutSidewaysInBothViews) {
  const pipeline::StereoCalibration rig = pipeline::makeStereoRig();
  const Vector3d shoulder(0.0, -0.2, 1.42);
  // Hands in front of the chest, the elbow lifted out to the side (and 17 degrees higher).
  // Measured: 31-35 mm off where the elbow sticks out of the outline (the support plateau
  // leans outward), 56-90 mm for the low hand, whose error is mostly depth (x): the outline
  // barely changes as the elbow moves toward the cameras.
  for (const Vector3d& wrist :
       {Vector3d(0.30, -0.12, 1.25), Vector3d(0.25, -0.05, 1.35), Vector3d(0.2, -0.3, 1.1)}) {
    const double out = outwardSwivel(shoulder, wrist, 0.3, 0.26);
    for (double tilt : {0.0, 0.3}) {
      const Arm arm = rightArm(shoulder, wrist, 0.3, 0.26, out + tilt);
      const cv::Mat left = drawMask(rig, 0, body(arm)), right = drawMask(rig, 1, body(arm));
      pipeline::ElbowCue cue;
      cue.reset();
      const pipeline::ElbowCueResult& r = cue.process(1, {&left, &right}, rig, cueArm(arm));
      ASSERT_TRUE(r.found) << "wrist " << wrist.transpose() << " tilt " << tilt << " confidence "
                           << r.confidence;
      const double error = (r.p_W - arm.elbow).norm();
      EXPECT_LT(error, wrist.z() > 1.2 ? 0.05 : 0.12) << "wrist " << wrist.transpose() << " tilt " << tilt;
      // The overlay points are the 3D elbow's projections.
      EXPECT_LT(cv::norm(r.px[0] - pipeline::projectLeft(rig, r.p_W)), 1e-6);
    }
  }
}

TEST(ElbowCue, AnArmInsideTheTorsoOutlineGivesNoGoal) {
  const pipeline::StereoCalibration rig = pipeline::makeStereoRig();
  const Arm arm = rightArm({0.0, -0.2, 1.42}, {0.3, -0.1, 1.2}, 0.3, 0.26, 0.0);  // elbow down, in front
  std::vector<Capsule> parts = body(arm);
  parts.push_back({{0, 0, 0.9}, {0, 0, 1.42}, 0.4});  // a wide torso hides every candidate's outline
  const cv::Mat left = drawMask(rig, 0, parts), right = drawMask(rig, 1, parts);
  pipeline::ElbowCue cue;
  const pipeline::ElbowCueResult& r = cue.process(1, {&left, &right}, rig, cueArm(arm));
  EXPECT_FALSE(r.found);
  EXPECT_LT(r.confidence, pipeline::ElbowCueSettings{}.min_confidence);
}

// Once seen, an elbow is held while the cue cannot see it but its arm still lies inside both
// silhouettes (the arm in front of the body); an arm gone from the silhouettes is held only
// for the short gap (five frames).
TEST(ElbowCue, HoldsTheLastElbowWhileItsArmStaysInsideTheSilhouettes) {
  const pipeline::StereoCalibration rig = pipeline::makeStereoRig();
  const Vector3d shoulder(0.0, -0.2, 1.42), wrist(0.30, -0.12, 1.25);
  const Arm arm = rightArm(shoulder, wrist, 0.3, 0.26, outwardSwivel(shoulder, wrist, 0.3, 0.26));
  const cv::Mat seen_l = drawMask(rig, 0, body(arm)), seen_r = drawMask(rig, 1, body(arm));
  std::vector<Capsule> hidden = body(arm);
  hidden.push_back({{0, 0, 0.9}, {0, 0, 1.42}, 0.6});  // every candidate's outline inside the torso's
  const cv::Mat hidden_l = drawMask(rig, 0, hidden), hidden_r = drawMask(rig, 1, hidden);
  const cv::Mat gone_l = drawMask(rig, 0, {}), gone_r = drawMask(rig, 1, {});  // nobody there

  pipeline::ElbowCue cue;
  const pipeline::ElbowCueResult first = cue.process(1, {&seen_l, &seen_r}, rig, cueArm(arm));
  ASSERT_TRUE(first.found);
  ASSERT_FALSE(first.held);
  for (int frame = 1; frame <= 40; ++frame) {
    const pipeline::ElbowCueResult& r = cue.process(1, {&hidden_l, &hidden_r}, rig, cueArm(arm));
    ASSERT_TRUE(r.found) << frame;
    EXPECT_TRUE(r.held);
    EXPECT_LT((r.p_W - first.p_W).norm(), 1e-9);
    EXPECT_NEAR(r.confidence, first.confidence * std::pow(0.97, frame), 1e-12);
  }

  cue.reset();
  ASSERT_TRUE(cue.process(1, {&seen_l, &seen_r}, rig, cueArm(arm)).found);
  for (int frame = 1; frame <= 5; ++frame) {
    const pipeline::ElbowCueResult& r = cue.process(1, {&gone_l, &gone_r}, rig, cueArm(arm));
    EXPECT_TRUE(r.found && r.held) << frame;
  }
  EXPECT_FALSE(cue.process(1, {&gone_l, &gone_r}, rig, cueArm(arm)).found);
}

TEST(ElbowCue, NoMasksOrAStraightArmGiveNoGoal) {
  const pipeline::StereoCalibration rig = pipeline::makeStereoRig();
  pipeline::ElbowCue cue;
  const Arm bent = rightArm({0.0, -0.2, 1.42}, {0.3, -0.12, 1.25}, 0.3, 0.26, 1.0);
  const cv::Mat empty;
  EXPECT_FALSE(cue.process(1, {&empty, &empty}, rig, cueArm(bent)).found);
  // Wrist at full reach: the elbow circle has no radius.
  const Vector3d shoulder(0.0, -0.2, 1.42);
  const Arm straight = {shoulder, shoulder + Vector3d(0.0, -0.28, 0.0), shoulder + Vector3d(0.0, -0.56, 0.0),
                        0.3, 0.26};
  const cv::Mat left = drawMask(rig, 0, body(straight)), right = drawMask(rig, 1, body(straight));
  EXPECT_FALSE(cue.process(1, {&left, &right}, rig, cueArm(straight)).found);
  pipeline::ElbowCueSettings off;
  off.enabled = false;
  cue.configure(off);
  const cv::Mat l2 = drawMask(rig, 0, body(bent)), r2 = drawMask(rig, 1, body(bent));
  EXPECT_FALSE(cue.process(1, {&l2, &r2}, rig, cueArm(bent)).found);
}

// End to end on the motion the wrists cannot explain: the elbow swings out while the hand
// stays. Without the cue the elbows were 273 mm (analytic) and 224 mm (PIK 5) RMS off; with it
// 91 and 24 mm were measured (the analytic elbow also carries its trunk's ~100 mm shoulder
// error). Thresholds: those with margin.
TEST(ElbowCueAcceptance, ElbowSweepElbowsFollowTheSilhouette) {
  pipeline::EvaluationOptions o;
  o.source.motion = "elbow-sweep";
  // The cue under test, not the calibration: exact clicks on the clip's first frame (the
  // default click noise moves the clicked forearm by centimetres; evaluate --suite reports it).
  o.calibration.click_noise_px = 0.0;
  const pipeline::EvaluationResult with = pipeline::runEvaluation(o);
  const double analytic = with.solver("analytic")->truth.of(ik::ComparedPoint::ElbowRight).rmse();
  const double pik5 = with.solver("pik5")->truth.of(ik::ComparedPoint::ElbowRight).rmse();
  RecordProperty("analytic_elbow_right_mm", std::to_string(1000 * analytic));
  RecordProperty("pik5_elbow_right_mm", std::to_string(1000 * pik5));
  EXPECT_LT(analytic, 0.120) << "analytic elbow RMS " << 1000 * analytic << " mm";
  EXPECT_LT(pik5, 0.040) << "pik5 elbow RMS " << 1000 * pik5 << " mm";
  // The wrists keep their accuracy: the cue only chooses among postures that reach them.
  EXPECT_LT(with.solver("analytic")->goal_reachable[1].rmse(), 0.0005);
  EXPECT_LT(with.solver("pik5")->goal_reachable[1].rmse(), 0.001);
}

}  // namespace
