// The silhouette foot cue on drawn masks (shanks and shoes rasterised as capsules in both views of
// the default rig): a planted foot keeps its clicked place, a step is followed, a hand on the
// floor beside the foot is not a foot, and feet out of sight give no goal after the hold.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <opencv2/imgproc.hpp>
#include <optional>
#include <vector>

#include "capsule_masks.h"
#include "reachlab/ik/skeleton.h"
#include "reachlab/pipeline/performer/stereo_rig.h"
#include "reachlab/pipeline/vision/foot_cue.h"

namespace {

using namespace reachlab;
using Eigen::Vector3d;

using reachlab::testing::Capsule;
using reachlab::testing::drawMask;

// A shank and a shoe pointing forward (+x) about an ankle (the performer's proportions).
void addLeg(std::vector<Capsule>& parts, const Vector3d& ankle, double h) {
  parts.push_back({ankle, ankle + Vector3d(0, 0, 0.45), 0.045});
  parts.push_back(
      {ankle + Vector3d(-0.015 * h, 0, -0.018 * h), ankle + Vector3d(0.095 * h, 0, -0.018 * h), 0.021 * h});
}

// The same leg with its heel raised by `lift` radians about the ball of the shoe (tiptoe): the
// shoe turns about the ball's centre, the shank stands on the raised ankle.
void addRaisedLeg(std::vector<Capsule>& parts, const Vector3d& flat_ankle, double h, double lift) {
  const Vector3d ball = flat_ankle + Vector3d(0.095 * h, 0, -0.018 * h);
  const Eigen::Matrix3d R = Eigen::AngleAxisd(lift, Vector3d::UnitY()).toRotationMatrix();  // heel up
  const auto turned = [&](const Vector3d& p) { return Vector3d(ball + R * (p - ball)); };
  const Vector3d ankle = turned(flat_ankle);
  parts.push_back({ankle, ankle + Vector3d(0, 0, 0.45), 0.045});
  parts.push_back({turned(flat_ankle + Vector3d(-0.015 * h, 0, -0.018 * h)), ball, 0.021 * h});
}

struct Scene {
  cv::Mat left, right;
  std::array<std::vector<pipeline::SkinBlob>, 2> blobs;
};

Scene draw(const pipeline::StereoCalibration& rig, const std::array<Vector3d, 2>& ankles, double h,
           const std::vector<Capsule>& extra = {}) {
  std::vector<Capsule> parts = extra;
  for (const Vector3d& a : ankles) addLeg(parts, a, h);
  return {drawMask(rig, 0, parts), drawMask(rig, 1, parts), {}};
}

struct Cue {
  pipeline::FootCue cue;
  explicit Cue(const pipeline::FootCueSettings& s = {}) {
    cue.configure(s);
    cue.reset();
  }
  void run(const pipeline::StereoCalibration& rig, const ik::Skeleton& skeleton, const Scene& scene,
           const std::optional<Vector3d>& head_W = std::nullopt) {
    cue.process({&scene.left, &scene.right}, {&scene.blobs[0], &scene.blobs[1]}, rig, skeleton,
                {skeleton.rest(ik::Joint::AnkleLeft), skeleton.rest(ik::Joint::AnkleRight)}, head_W);
  }
};

TEST(FootCue, PlantedFeetKeepTheirClickedPlaceAndAStepIsFollowed) {
  const pipeline::StereoCalibration rig = pipeline::makeStereoRig();
  const ik::Skeleton skeleton = ik::defaultSkeleton(1.75);
  const std::array<Vector3d, 2> clicked = {skeleton.rest(ik::Joint::AnkleLeft),
                                           skeleton.rest(ik::Joint::AnkleRight)};
  Cue c;
  for (int frame = 0; frame < 5; ++frame) {
    c.run(rig, skeleton, draw(rig, clicked, 1.75));
    for (int s = 0; s < 2; ++s) {
      const pipeline::FootCueResult& r = c.cue.result(s);
      ASSERT_TRUE(r.found) << s;
      EXPECT_TRUE(r.planted) << s;
      // Learned on the first frame from the clicked ankles: exactly where they were clicked.
      EXPECT_LT((r.ankle_W - clicked[s]).norm(), 1e-9) << s << " frame " << frame;
    }
  }
  // The left foot steps 0.25 m to the side over 10 frames, lifted 6 cm in the middle.
  std::array<Vector3d, 2> ankles = clicked;
  bool lifted_seen = false;
  for (int frame = 1; frame <= 10; ++frame) {
    const double f = frame / 10.0;
    ankles[0] = clicked[0] + Vector3d(0, 0.25 * f, 0.06 * std::sin(M_PI * f));
    c.run(rig, skeleton, draw(rig, ankles, 1.75));
    lifted_seen |= c.cue.result(0).found && !c.cue.result(0).planted;
    EXPECT_LT((c.cue.result(1).ankle_W - clicked[1]).norm(), 1e-9) << "the standing foot stays";
  }
  EXPECT_TRUE(lifted_seen);
  for (int frame = 0; frame < 8; ++frame) c.run(rig, skeleton, draw(rig, ankles, 1.75));
  const pipeline::FootCueResult& left = c.cue.result(0);
  ASSERT_TRUE(left.found);
  EXPECT_TRUE(left.planted);
  EXPECT_LT((left.ankle_W - ankles[0]).head<2>().norm(), 0.03) << left.ankle_W.transpose();
  EXPECT_NEAR(left.ankle_W.z(), clicked[0].z(), 1e-9);
}

// Up on the balls of the feet: the toes stay where they were on the floor, the body rises. A head
// above what the straight legs reach on flat feet (by more than the threshold) raises both
// planted ankles by the excess, turned about the ball; a head within it (standing tall) does not,
// nor does a frame without a head goal.
TEST(FootCue, AHeadAboveTheFlatFootedStanceRaisesThePlantedHeels) {
  const pipeline::StereoCalibration rig = pipeline::makeStereoRig();
  const ik::Skeleton skeleton = ik::defaultSkeleton(1.75);
  const std::array<Vector3d, 2> clicked = {skeleton.rest(ik::Joint::AnkleLeft),
                                           skeleton.rest(ik::Joint::AnkleRight)};
  const pipeline::FootCueSettings settings;
  // The highest a flat-footed stance puts the head: the rest head plus the legs' slack.
  double slack = 1e9;
  for (int s = 0; s < 2; ++s) {
    const ik::Side side = static_cast<ik::Side>(s);
    const Vector3d d = skeleton.rest(ik::hipOf(side)) - skeleton.rest(ik::ankleOf(side));
    const double leg = skeleton.thigh_length[s] + skeleton.shank_length[s];
    slack = std::min(slack, std::sqrt(leg * leg - d.head<2>().squaredNorm()) - d.z());
  }
  const Vector3d ceiling = skeleton.rest(ik::Joint::Head) + Vector3d(0, 0, slack);
  Cue c(settings);
  c.run(rig, skeleton, draw(rig, clicked, 1.75), skeleton.rest(ik::Joint::Head));
  for (int s = 0; s < 2; ++s) EXPECT_EQ(c.cue.result(s).heel_lift, 0.0) << s;
  const double lift = 22.0 * M_PI / 180.0;  // the shoe turned about its ball: the ankle 6 cm up
  const double rise = 0.095 * 1.75 * std::sin(lift) + 0.0315 * std::cos(lift) - 0.0315;
  Scene tiptoe;
  {
    std::vector<Capsule> parts;
    for (const Vector3d& a : clicked) addRaisedLeg(parts, a, 1.75, lift);
    tiptoe = {drawMask(rig, 0, parts), drawMask(rig, 1, parts), {}};
  }
  // Standing tall within the threshold, or no head: the heels stay down.
  for (int frame = 0; frame < 3; ++frame) {
    c.run(rig, skeleton, tiptoe, ceiling + Vector3d(0, 0, 0.9 * settings.heel_rise_threshold_m));
    c.run(rig, skeleton, tiptoe);
  }
  for (int s = 0; s < 2; ++s) {
    const pipeline::FootCueResult& r = c.cue.result(s);
    ASSERT_TRUE(r.found && r.planted) << s << ": the raised foot's toe is still on the floor";
    EXPECT_EQ(r.heel_lift, 0.0) << s;
    EXPECT_LT((r.ankle_W - clicked[s]).norm(), 0.02) << s;
  }
  // The head as high as the rise puts it: both ankles go up by it, toward the toes.
  c.run(rig, skeleton, tiptoe, ceiling + Vector3d(0, 0, rise));
  for (int s = 0; s < 2; ++s) {
    const pipeline::FootCueResult& r = c.cue.result(s);
    EXPECT_GT(r.heel_lift, 0.1) << s;
    EXPECT_NEAR(r.ankle_W.z() - clicked[s].z(), rise, 1e-6) << s;
    EXPECT_GT(r.ankle_W.x() - clicked[s].x(), 0.01) << s;
    EXPECT_LT(std::abs(r.ankle_W.y() - clicked[s].y()), 0.02) << s;
  }
  // Back down below half the threshold: flat again, at the clicked height.
  c.run(rig, skeleton, draw(rig, clicked, 1.75),
        ceiling + Vector3d(0, 0, 0.4 * settings.heel_rise_threshold_m));
  for (int s = 0; s < 2; ++s) {
    EXPECT_EQ(c.cue.result(s).heel_lift, 0.0) << s;
    EXPECT_NEAR(c.cue.result(s).ankle_W.z(), clicked[s].z(), 1e-9) << s;
  }
}

TEST(FootCue, AHandOnTheFloorBesideTheFootIsNotTheFoot) {
  const pipeline::StereoCalibration rig = pipeline::makeStereoRig();
  const ik::Skeleton skeleton = ik::defaultSkeleton(1.75);
  const std::array<Vector3d, 2> clicked = {skeleton.rest(ik::Joint::AnkleLeft),
                                           skeleton.rest(ik::Joint::AnkleRight)};
  Cue c;
  c.run(rig, skeleton, draw(rig, clicked, 1.75));
  // A hand 15 cm in front of the left shoe, on the floor: lower in the image than the toe.
  const Capsule hand{clicked[0] + Vector3d(0.35, 0.0, -0.05), clicked[0] + Vector3d(0.42, 0.0, -0.05), 0.03};
  Scene scene = draw(rig, clicked, 1.75, {hand});
  for (int v = 0; v < 2; ++v) {
    const cv::Mat only_hand = drawMask(rig, v, {hand});
    pipeline::SkinBlob blob;
    blob.bbox = cv::boundingRect(only_hand);
    scene.blobs[v].push_back(blob);
  }
  c.run(rig, skeleton, scene);
  EXPECT_LT((c.cue.result(0).ankle_W - clicked[0]).norm(), 1e-9);
  // Without the skin blob the hand's outline is taken for the toe: the test can fail.
  Cue blind;
  blind.run(rig, skeleton, draw(rig, clicked, 1.75));
  for (int frame = 0; frame < 3; ++frame) blind.run(rig, skeleton, draw(rig, clicked, 1.75, {hand}));
  EXPECT_GT((blind.cue.result(0).ankle_W - clicked[0]).norm(), 0.05);
}

// Ankles clicked closer than a heading needs (feet together): the search starts facing the
// cameras instead of along a direction the clicks cannot give, and both feet are found.
TEST(FootCue, FeetClickedTogetherAreStillFound) {
  const pipeline::StereoCalibration rig = pipeline::makeStereoRig();
  ik::Skeleton skeleton = ik::defaultSkeleton(1.75);
  for (ik::Joint ankle : {ik::Joint::AnkleLeft, ik::Joint::AnkleRight})
    skeleton.rest_W[ik::index(ankle)].y() *= 0.3;  // 2.7 cm apart
  const std::array<Vector3d, 2> clicked = {skeleton.rest(ik::Joint::AnkleLeft),
                                           skeleton.rest(ik::Joint::AnkleRight)};
  Cue c;
  c.run(rig, skeleton, draw(rig, clicked, 1.75));
  for (int s = 0; s < 2; ++s) {
    ASSERT_TRUE(c.cue.result(s).found) << s;
    EXPECT_TRUE(c.cue.result(s).ankle_W.allFinite()) << s;
  }
}

TEST(FootCue, FeetOutOfSightAreHeldBrieflyThenGiveNoGoal) {
  const pipeline::StereoCalibration rig = pipeline::makeStereoRig();
  const ik::Skeleton skeleton = ik::defaultSkeleton(1.75);
  const std::array<Vector3d, 2> clicked = {skeleton.rest(ik::Joint::AnkleLeft),
                                           skeleton.rest(ik::Joint::AnkleRight)};
  pipeline::FootCueSettings settings;
  Cue c(settings);
  c.run(rig, skeleton, draw(rig, clicked, 1.75));
  const Scene empty{
      cv::Mat(rig.image_size, CV_8UC1, cv::Scalar(0)), cv::Mat(rig.image_size, CV_8UC1, cv::Scalar(0)), {}};
  for (int frame = 1; frame <= settings.hold_frames; ++frame) {
    c.run(rig, skeleton, empty);
    EXPECT_TRUE(c.cue.result(0).found) << frame;
  }
  c.run(rig, skeleton, empty);
  EXPECT_FALSE(c.cue.result(0).found);
  EXPECT_FALSE(c.cue.result(1).found);
}

}  // namespace
