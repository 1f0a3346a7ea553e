// Vision in an ordinary room on small stereo scenes drawn with OpenCV (drawn_scene.h): the body
// in front of a light wall with a brown panel behind the head, segmented with the EmptyScene
// method against the empty room learned first (issue 21).
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdio>

#include "drawn_run.h"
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

PipelineSettings emptySceneSettings() {
  PipelineSettings s;
  s.segmentation.method = SegmentationMethod::EmptyScene;
  return s;
}

// The drawn body before the room, segmented against the room learned from 15 noisy empty frames.
struct RoomRun : test::DrawnRun {
  std::array<cv::Mat, 2> room_images = drawnRoom(calib);

  RoomRun() : DrawnRun(emptySceneSettings()) {
    room = &room_images;
    BackgroundLearner learner;
    learner.start(calib.image_size);
    std::string error;
    for (int i = 0; i < 15; ++i)
      EXPECT_TRUE(learner.add(noisy(room_images[0], rng), noisy(room_images[1], rng), error)) << error;
    StereoBackground background;
    EXPECT_TRUE(learner.finish(background).ok);
    vision.setBackground(background);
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

// How much of a hand half in front of cardboard of nearly its colour the segmentation keeps, as
// silhouette and as skin, with the hysteresis' `weak_fraction`.
struct HandKept {
  double silhouette = 0.0, skin = 0.0;  // shares of the hand's pixels before the cardboard
};

HandKept handBeforeCardboard(double weak_fraction) {
  const cv::Size size(160, 120);
  const cv::Rect card(80, 0, 80, 120);
  cv::Mat room(size, CV_8UC3, kWall);
  room(card).setTo(cv::Scalar(80, 132, 175));  // the lab's boxes
  PipelineSettings settings;
  settings.segmentation.method = SegmentationMethod::EmptyScene;
  settings.segmentation.scene_weak_fraction = weak_fraction;
  std::mt19937 rng(3);
  BackgroundLearner learner;
  learner.start(size);
  std::string error;
  for (int i = 0; i < 15; ++i) EXPECT_TRUE(learner.add(noisy(room, rng), noisy(room, rng), error)) << error;
  StereoBackground background;
  EXPECT_TRUE(learner.finish(background).ok);
  SceneBackgroundModel model;
  model.configure(settings.segmentation);
  model.setLearned(background.views[0]);
  ImageSegmenter segmenter;
  segmenter.configure(settings);
  segmenter.setSceneModel(&model);
  ColourClassifier classifier;
  classifier.configure(settings.segmentation, settings.skin);
  cv::Mat frame = room.clone();
  const cv::Point centre(80, 60);
  cv::ellipse(frame, centre, cv::Size(22, 12), 20.0, 0.0, 360.0, cv::Scalar(117, 145, 196), cv::FILLED);
  cv::Mat hand(size, CV_8UC1, cv::Scalar(0));
  cv::ellipse(hand, centre, cv::Size(22, 12), 20.0, 0.0, 360.0, cv::Scalar(255), cv::FILLED);
  hand(cv::Rect(0, 0, card.x, size.height)).setTo(0);  // the half before the cardboard
  std::vector<SkinBlob> blobs;
  blobs.reserve(16);
  segmenter.process(noisy(frame, rng), classifier, blobs);
  HandKept kept;
  int n = 0, silhouette = 0, skin = 0;
  const cv::Rect box = segmenter.silhouetteBox();
  for (int y = 0; y < size.height; ++y)
    for (int x = 0; x < size.width; ++x) {
      if (!hand.at<uchar>(y, x)) continue;
      ++n;
      silhouette += segmenter.silhouette().at<uchar>(y, x) != 0;
      skin += box.contains({x, y}) && segmenter.skin().at<uchar>(y, x) != 0;
    }
  kept.silhouette = static_cast<double>(silhouette) / n;
  kept.skin = static_cast<double>(skin) / n;
  return kept;
}

// Skin in front of cardboard of nearly its colour passes the empty-scene test in most pixels but
// not all: noise left it speckled and the opening erased the hand's part there (far-lateral-reach's
// right hand before the lab's boxes: 40 mm). The hysteresis keeps what passes a weaker test next
// to what passes the test.
TEST(RoomDrawn, AHandBeforeCardboardOfNearlyItsColourIsKeptWhole) {
  const HandKept with = handBeforeCardboard(SegmentationSettings{}.scene_weak_fraction);
  const HandKept without = handBeforeCardboard(1.0);
  std::printf("hand before cardboard kept: silhouette %.3f, skin %.3f (without the hysteresis %.3f, %.3f)\n",
              with.silhouette, with.skin, without.silhouette, without.skin);
  EXPECT_GE(with.silhouette, 0.98);
  EXPECT_GE(with.skin, 0.95);
  EXPECT_LT(without.skin, 0.9);  // what the hysteresis is for
}

}  // namespace
}  // namespace reachlab::pipeline
