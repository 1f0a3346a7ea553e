// Vision's effector tracker on its own (pipeline/src/vision/effector_tracker.h), fed skin blobs
// drawn where the test rig sees the default skeleton's head and hands: it acquires each track
// from the pairing at its calibration position, and follows a hand that moves.
#include <gtest/gtest.h>

#include <array>
#include <vector>

#include "reachlab/ik/skeleton.h"
#include "support/test_rig.h"
#include "vision/effector_tracker.h"

namespace reachlab::pipeline {
namespace {

using Eigen::Vector3d;

constexpr double kHandBelowWrist = 0.08;  // as the tracker's rest position of a hand

// A round skin blob of `area_px` centred on the image of `p_W` in `view`.
SkinBlob blobAt(const StereoCalibration& rig, int view, const Vector3d& p_W, double area_px = 400.0) {
  SkinBlob b;
  b.centroid = view == 0 ? projectLeft(rig, p_W) : projectRight(rig, p_W);
  b.area_px = area_px;
  const float diameter = static_cast<float>(2.0 * std::sqrt(area_px / 3.14159265358979));
  b.ellipse = cv::RotatedRect(cv::Point2f(b.centroid), cv::Size2f(diameter, diameter), 0.0f);
  b.bbox = b.ellipse.boundingRect();
  return b;
}

struct TrackerScene {
  StereoCalibration rig = test::testRig();
  ik::Skeleton skeleton = ik::defaultSkeleton(1.75);
  std::array<ImageSegmenter, 2> segmenters;  // never run: no blob is merged, every head is seen
  std::array<std::vector<SkinBlob>, 2> blobs;
  // Head, left hand, right hand, where the tracker first looks for them.
  std::array<Vector3d, kEffectorCount> rest() const {
    return {skeleton.rest(ik::Joint::Head),
            skeleton.rest(ik::Joint::WristLeft) - Vector3d(0, 0, kHandBelowWrist),
            skeleton.rest(ik::Joint::WristRight) - Vector3d(0, 0, kHandBelowWrist)};
  }
  void draw(const std::array<Vector3d, kEffectorCount>& p_W) {
    for (int v = 0; v < 2; ++v) {
      blobs[v].clear();
      for (const Vector3d& p : p_W) blobs[v].push_back(blobAt(rig, v, p));
    }
  }
};

TEST(EffectorTracker, AcquiresEachEffectorFromItsBlobsAndFollowsAMovingHand) {
  TrackerScene scene;
  EffectorTracker tracker(scene.rig, scene.skeleton);
  tracker.configure(Tracking2DSettings{}, Tracking3DSettings{});
  tracker.reset();
  std::array<Vector3d, kEffectorCount> p_W = scene.rest();
  scene.draw(p_W);

  tracker.track(0.0, scene.blobs, scene.segmenters, {640, 640});
  std::array<EffectorTrack, kEffectorCount> tracks{};
  tracker.report(tracks);
  for (std::size_t e = 0; e < kEffectorCount; ++e) {
    const Effector effector = static_cast<Effector>(e);
    SCOPED_TRACE(std::string(effectorName(effector)));
    EXPECT_TRUE(tracker.acquired(effector));
    EXPECT_EQ(tracks[e].state, TrackState::Tracked);
    EXPECT_LT((tracks[e].p_W - p_W[e]).norm(), 1e-3);
    // The blob the effector was paired from carries its label in both views (the overlay's).
    const EffectorMeasurement m = tracker.measurement(effector);
    ASSERT_TRUE(m.active && m.paired);
    for (int v = 0; v < 2; ++v) {
      EXPECT_EQ(m.blob[v], &scene.blobs[v][e]);
      EXPECT_EQ(scene.blobs[v][e].effector, static_cast<int>(e));
      EXPECT_FALSE(m.shared[v]);
    }
  }

  // The left hand moves 3 cm to the subject's left: tracked, not acquired again.
  p_W[index(Effector::HandLeft)] += Vector3d(0, 0.03, 0);
  scene.draw(p_W);
  tracker.track(1.0 / 30.0, scene.blobs, scene.segmenters, {640, 640});
  tracker.report(tracks);
  const EffectorTrack& hand = tracks[index(Effector::HandLeft)];
  EXPECT_FALSE(tracker.acquired(Effector::HandLeft));
  EXPECT_EQ(hand.state, TrackState::Tracked);
  EXPECT_GT(hand.innovation_mahalanobis, 0.0);
  EXPECT_GT(hand.p_W.y(), scene.rest()[index(Effector::HandLeft)].y() + 0.01);
  EXPECT_LT((tracker.measurement(Effector::HandLeft).paired_W - p_W[index(Effector::HandLeft)]).norm(), 1e-3);

  // Without blobs every track goes on predicted; after reset none is left.
  for (auto& b : scene.blobs) b.clear();
  tracker.track(2.0 / 30.0, scene.blobs, scene.segmenters, {640, 640});
  tracker.report(tracks);
  EXPECT_EQ(tracks[index(Effector::HandRight)].state, TrackState::Predicted);
  EXPECT_FALSE(tracker.measurement(Effector::HandRight).paired);
  tracker.reset();
  tracker.report(tracks);
  for (const EffectorTrack& t : tracks) EXPECT_EQ(t.state, TrackState::Lost);
}

}  // namespace
}  // namespace reachlab::pipeline
