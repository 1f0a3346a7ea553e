// Vision in an ordinary room on small stereo scenes drawn with OpenCV (drawn_scene.h): the body
// in front of a light wall with a brown panel behind the head, segmented with the EmptyScene
// method against the empty room learned first (issue 21).
#include <gtest/gtest.h>

#include <array>
#include <cmath>

#include "drawn_scene.h"
#include "reachlab/pipeline/vision/scene_background.h"
#include "reachlab/pipeline/vision/vision.h"

namespace reachlab::pipeline {
namespace {

using test::DrawnBody;

// The panel: test::kHair (30, 45, 70) is its colour at 61 % of its brightness, so before it the
// hair reads as the panel in shadow (as the office's brown panel behind a bowed head).
const cv::Scalar kWall(200, 205, 210), kPanel(41, 69, 120);

// A light wall 1 m behind the subject with a brown panel from 1.2 m to 2 m high behind the head.
std::array<cv::Mat, 2> drawnRoom(const StereoCalibration& calib) {
  std::array<cv::Mat, 2> room;
  const std::array<Eigen::Vector3d, 4> corners = {
      Eigen::Vector3d(-1.0, 0.5, 2.0), Eigen::Vector3d(-1.0, -0.5, 2.0), Eigen::Vector3d(-1.0, -0.5, 1.2),
      Eigen::Vector3d(-1.0, 0.5, 1.2)};
  for (int v = 0; v < 2; ++v) {
    room[static_cast<std::size_t>(v)] = cv::Mat(calib.image_size, CV_8UC3, kWall);
    std::vector<cv::Point> panel;
    for (const Eigen::Vector3d& c : corners) {
      const cv::Point2d q = v == 0 ? projectLeft(calib, c) : projectRight(calib, c);
      panel.emplace_back(cvRound(q.x), cvRound(q.y));
    }
    cv::fillConvexPoly(room[static_cast<std::size_t>(v)], panel, kPanel);
  }
  return room;
}

cv::Mat noisy(const cv::Mat& image, std::mt19937& rng) {
  cv::Mat noise(image.size(), CV_16SC3), wide;
  cv::theRNG().state = rng();
  cv::randn(noise, 0, 3.0);  // the drawn scenes' sensor noise
  image.convertTo(wide, CV_16SC3);
  wide += noise;
  cv::Mat out;
  wide.convertTo(out, CV_8UC3);
  return out;
}

struct RoomRun {
  StereoCalibration calib = test::drawnRig();
  std::array<cv::Mat, 2> room = drawnRoom(calib);
  PipelineSettings settings = [] {
    PipelineSettings s;
    s.segmentation.method = SegmentationMethod::EmptyScene;
    return s;
  }();
  Vision vision{calib, test::drawnSkeleton(), settings};
  VisionResult out;
  ik::EffectorGoals goals;
  std::mt19937 rng{5};
  std::int64_t next = 0;

  RoomRun() {
    BackgroundLearner learner;
    learner.start(calib.image_size);
    std::string error;
    for (int i = 0; i < 15; ++i)
      EXPECT_TRUE(learner.add(noisy(room[0], rng), noisy(room[1], rng), error)) << error;
    StereoBackground background;
    EXPECT_TRUE(learner.finish(background).ok);
    vision.setBackground(background);
  }
  void step(const DrawnBody& body) {
    StereoFrame f = test::drawFrame(calib, body, next++, 1.0, rng, &room);
    vision.process(f, out, goals);
  }
  double error(Effector e, const Eigen::Vector3d& truth) const {
    return (out.effectors[pipeline::index(e)].p_W - truth).norm();
  }
};

// A bowed head shows hair only. In front of the panel the empty-scene test takes the hair for the
// panel in shadow, so the silhouette ends at the neck and an outline on it put the head a radius
// too low, then lost it (bend-low-shelf in the office: 39 of 211 frames). The test's shaded
// pixels are the hair there: the head stays tracked while it moves down and forward.
TEST(RoomDrawn, ABowedHeadsHairBeforeAPanelOfItsColourIsKept) {
  RoomRun run;
  DrawnBody body;
  for (int i = 0; i < 10; ++i) run.step(body);
  ASSERT_EQ(run.out.effectors[index(Effector::Head)].state, TrackState::Tracked);
  EXPECT_LT(run.error(Effector::Head, body.head_W), 0.015);
  body.face_seen = false;
  double worst = 0.0;
  for (int i = 0; i < 60; ++i) {
    body.head_W += Eigen::Vector3d(0.002, 0.0, -0.002);  // 12 cm forward and down in all
    run.step(body);
    const EffectorTrack& head = run.out.effectors[index(Effector::Head)];
    ASSERT_EQ(head.state, TrackState::Tracked) << "frame " << i;
    ASSERT_TRUE(run.goals.head_W.has_value());
    worst = std::max(worst, run.error(Effector::Head, body.head_W));
  }
  EXPECT_LT(worst, 0.03);
}

}  // namespace
}  // namespace reachlab::pipeline
