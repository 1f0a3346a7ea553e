// Vision on small stereo scenes drawn with OpenCV (known blobs at known 3D positions):
// tracking, labels, and the robustness cases of issue 6.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "drawn_run.h"
#include "drawn_scene.h"
#include "reachlab/pipeline/vision/vision.h"

namespace reachlab::pipeline {
namespace {

using test::DrawnBody;
using test::DrawnRun;

TEST(VisionDrawn, StaticBodyTracksHeadAndHandsOnTheirSides) {
  DrawnRun run;
  DrawnBody body;
  for (int i = 0; i < 10; ++i) run.step(body);
  for (Effector e : {Effector::Head, Effector::HandLeft, Effector::HandRight})
    EXPECT_EQ(run.out.effectors[index(e)].state, TrackState::Tracked) << effectorName(e);
  EXPECT_LT(run.error(Effector::Head, body.head_W), 0.015);
  EXPECT_LT(run.error(Effector::HandLeft, body.hand_left_W), 0.015);
  EXPECT_LT(run.error(Effector::HandRight, body.hand_right_W), 0.015);
  ASSERT_TRUE(run.goals.head_W && run.goals.wrist_left_W && run.goals.wrist_right_W && run.goals.cog_W);
  EXPECT_EQ(run.out.views[0].blobs.size(), 3u);
  // The wrist lies between the hand centre and the elbow, about a hand radius from the centre.
  const double d = (*run.goals.wrist_left_W - body.hand_left_W).norm();
  EXPECT_GT(d, 0.02);
  EXPECT_LT(d, 0.08);
  EXPECT_GT(run.goals.wrist_left_W->z(), body.hand_left_W.z());
  // Back-projection lands on the blob.
  const auto& head = run.out.effectors[0];
  EXPECT_LT(cv::norm(head.px[0] - projectLeft(run.calib, body.head_W)), 2.0);
  EXPECT_EQ(run.out.views[0].silhouette.type(), CV_8UC1);
  EXPECT_EQ(run.out.views[0].silhouette.size(), run.calib.image_size);
}

// The innovation of the accepted measurement against the filter's prediction, in standard
// deviations (it was documented but always 0): small for a still body, large for a jump, 0
// while nothing is measured.
TEST(VisionDrawn, InnovationMeasuresTheSurpriseOfEachAcceptedMeasurement) {
  DrawnRun run;
  DrawnBody body;
  for (int i = 0; i < 20; ++i) run.step(body);
  const EffectorTrack& hand = run.out.effectors[index(Effector::HandLeft)];
  ASSERT_EQ(hand.state, TrackState::Tracked);
  const double still = hand.innovation_mahalanobis;
  EXPECT_TRUE(std::isfinite(still));
  EXPECT_GE(still, 0.0);
  EXPECT_LT(still, 1.0);  // the drawn scene repeats itself: the measurement is the prediction
  body.hand_left_W += Eigen::Vector3d(0.0, 0.06, 0.06);  // 8.5 cm in one frame
  run.step(body);
  ASSERT_EQ(hand.state, TrackState::Tracked);
  EXPECT_GT(hand.innovation_mahalanobis, still + 2.0);  // 2.75 when written
  body.draw_left_hand = false;
  run.step(body);
  EXPECT_EQ(hand.state, TrackState::Predicted);
  EXPECT_EQ(hand.innovation_mahalanobis, 0.0);
}

// A head whose face turns away (a bow toward the floor shows the hair) is measured from the
// silhouette's outline: it was predicted for ten frames (CMU 115_02: 400 mm off by then) and
// lost. Here it stays tracked for two seconds while it moves down and forward.
TEST(VisionDrawn, AHeadShowingOnlyHairIsMeasuredFromTheOutline) {
  DrawnRun run;
  DrawnBody body;
  for (int i = 0; i < 10; ++i) run.step(body);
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

// A hand held up out of the top of the picture (overhead-tiptoe: the wrist 0.11 m off): its
// blob is only the part inside the image, whose centroid lies toward the inside. The hand is
// measured from its end toward the wrist, which is still seen, with the reach the whole hand
// showed: its centre stays within 8 mm while nearly half of it is above the image (5 mm when
// written; the cut centroid alone put it 12.5 mm off).
TEST(VisionDrawn, AHandCutByTheImageBorderIsMeasuredFromItsWristEnd) {
  DrawnRun run;
  DrawnBody body;
  // The hand's centre 3 px below the top image row: the camera 1.1 m high, 2.45 m from the
  // hand, f 600 px, the principal point at row 240.
  const double top_z = 1.1 + 2.45 * (240.0 - 3.0) / 600.0;
  for (int i = 0; i < 10; ++i) run.step(body);
  while (body.hand_left_W.z() < top_z - 0.3) {  // raised above the shoulder
    body.hand_left_W.z() += 0.03;
    run.step(body);
  }
  for (int i = 0; i < 20; ++i) run.step(body);  // seen whole: the hand's reach is learned
  const EffectorTrack& hand = run.out.effectors[index(Effector::HandLeft)];
  ASSERT_EQ(hand.state, TrackState::Tracked);
  while (body.hand_left_W.z() < top_z) {  // up until half the hand is above the image
    body.hand_left_W.z() += 0.01;
    run.step(body);
  }
  ASSERT_TRUE(run.goals.wrist_left_W.has_value());
  const SkinBlob* blob = nullptr;
  for (const SkinBlob& b : run.out.views[0].blobs)
    if (b.effector == static_cast<int>(index(Effector::HandLeft))) blob = &b;
  ASSERT_NE(blob, nullptr);
  EXPECT_TRUE(blob->cut & SkinBlob::kCutTop);
  for (int i = 0; i < 10; ++i) {
    run.step(body);
    EXPECT_EQ(hand.state, TrackState::Tracked);
    EXPECT_LT(run.error(Effector::HandLeft, body.hand_left_W), 0.008);
  }
  // The wrist stays below the hand, toward the shoulder.
  ASSERT_TRUE(run.goals.wrist_left_W.has_value());
  EXPECT_LT(run.goals.wrist_left_W->z(), body.hand_left_W.z() - 0.02);
}

TEST(VisionDrawn, HandLeavingTheViewForOneSecondIsLostThenReacquired) {
  DrawnRun run;
  DrawnBody body;
  for (int i = 0; i < 10; ++i) run.step(body);
  body.draw_left_hand = false;  // the hand leaves the view (out of frame) for 30 frames
  int predicted = 0, lost = 0;
  for (int i = 0; i < 30; ++i) {
    run.step(body);
    const TrackState s = run.out.effectors[1].state;
    predicted += s == TrackState::Predicted;
    lost += s == TrackState::Lost;
    EXPECT_EQ(run.out.effectors[2].state, TrackState::Tracked);
  }
  EXPECT_EQ(predicted, 10);  // lost_after_frames default
  EXPECT_EQ(lost, 20);
  EXPECT_FALSE(run.goals.wrist_left_W.has_value());  // a lost effector's goal is dropped
  body.draw_left_hand = true;
  body.hand_left_W += Eigen::Vector3d(0.1, 0.05, 0.1);  // comes back somewhere near
  for (int i = 0; i < 3; ++i) run.step(body);
  EXPECT_EQ(run.out.effectors[1].state, TrackState::Tracked);
  EXPECT_LT(run.error(Effector::HandLeft, body.hand_left_W), 0.02);
  EXPECT_LT(run.error(Effector::HandRight, body.hand_right_W), 0.02);
}

// A hand that one view loses (before a poster of its colour, behind the head) while the other
// sees it: it is measured across the seen view's ray, and its depth is held, not extrapolated
// (overhead-tiptoe's left hand before the office's portrait drifted 0.1-0.29 m in ten frames
// on the prediction alone). Here it came toward the cameras and stops in depth as the left view
// loses it, while it goes on sideways: 18.5 mm off after nine frames, nearly all in depth (the
// first hidden frame's prediction still takes one frame of the approach, 15 mm); 68 mm on the
// prediction alone, 62 mm measured across the ray but with the depth extrapolated.
TEST(VisionDrawn, AHandOneViewLosesIsMeasuredAcrossTheOtherViewsRay) {
  DrawnRun run;
  DrawnBody body;
  for (int i = 0; i < 10; ++i) run.step(body);
  const Eigen::Vector3d toward(0.015, 0.01, 0.0), sideways(0.0, 0.01, 0.0);  // metres a frame
  for (int i = 0; i < 10; ++i) {
    body.hand_left_W += toward;
    run.step(body);
  }
  const EffectorTrack& hand = run.out.effectors[index(Effector::HandLeft)];
  ASSERT_EQ(hand.state, TrackState::Tracked);
  DrawnBody hidden = body;
  for (int i = 0; i < 9; ++i) {
    body.hand_left_W += sideways;
    hidden.hand_left_W = body.hand_left_W;
    hidden.draw_left_hand = false;  // in the left view only
    StereoFrame f;
    f.index = run.next++;
    f.t_s = f.index / 30.0;
    f.left = test::drawView(run.calib, 0, hidden, 1.0, run.rng);
    f.right = test::drawView(run.calib, 1, body, 1.0, run.rng);
    run.vision.process(f, run.out, run.goals);
    ASSERT_EQ(hand.state, TrackState::Predicted) << i;
  }
  const double error = run.error(Effector::HandLeft, body.hand_left_W);
  const Eigen::Vector3d off = hand.p_W - body.hand_left_W;
  std::printf("hand seen by one view for 9 frames: %.1f mm off (x %.1f, y %.1f, z %.1f)\n", 1e3 * error,
              1e3 * off.x(), 1e3 * off.y(), 1e3 * off.z());
  EXPECT_LT(error, 0.025);
  EXPECT_LT(std::abs(off.x()), 0.025);              // the depth held (x: toward the cameras)
  EXPECT_LT(std::hypot(off.y(), off.z()), 0.006);   // across the right view's ray
  ASSERT_TRUE(run.goals.wrist_left_W.has_value());  // still published
}

TEST(VisionDrawn, HandsCrossingKeepTheirLabels) {
  DrawnRun run;
  DrawnBody body;
  body.hand_left_W = {0.35, 0.25, 1.1};
  body.hand_right_W = {0.35, -0.25, 1.1};
  for (int i = 0; i < 10; ++i) run.step(body);
  // Hands swap sides over 40 frames (1.3 s), passing each other in front of the chest.
  const Eigen::Vector3d l0 = body.hand_left_W, r0 = body.hand_right_W;
  int occluded = 0;
  for (int i = 1; i <= 40; ++i) {
    const double s = i / 40.0;
    body.hand_left_W = l0 + s * (r0 - l0) + Eigen::Vector3d(0.06, 0, 0);
    body.hand_right_W = r0 + s * (l0 - r0);
    run.step(body);
    occluded += run.out.effectors[1].state == TrackState::Occluded;
  }
  for (int i = 0; i < 5; ++i) run.step(body);
  EXPECT_GT(occluded, 0);  // they did merge in the images on the way
  EXPECT_EQ(run.out.effectors[1].state, TrackState::Tracked);
  EXPECT_LT(run.error(Effector::HandLeft, body.hand_left_W), 0.02) << "left hand swapped or lost";
  EXPECT_LT(run.error(Effector::HandRight, body.hand_right_W), 0.02) << "right hand swapped or lost";
}

TEST(VisionDrawn, SkinPatchOutsideTheSilhouetteIsIgnored) {
  DrawnRun run;
  DrawnBody body;
  for (int i = 0; i < 40; ++i) {
    StereoFrame f = test::drawFrame(run.calib, body, run.next++, 1.0, run.rng);
    // A skin-coloured poster on the background wall, larger than a hand, in both views.
    cv::rectangle(f.left, cv::Rect(20, 40, 50, 60), test::kSkin, cv::FILLED);
    cv::rectangle(f.right, cv::Rect(30, 40, 50, 60), test::kSkin, cv::FILLED);
    if (i == 20) body.draw_left_hand = false;  // even with a hand missing, the patch is not taken
    run.vision.process(f, run.out, run.goals);
    for (const SkinBlob& b : run.out.views[0].blobs) EXPECT_FALSE(b.bbox.contains(cv::Point(40, 60)));
    EXPECT_EQ(run.out.views[0].silhouette.at<unsigned char>(60, 40), 0);
  }
  EXPECT_LT(run.error(Effector::Head, body.head_W), 0.015);
  EXPECT_EQ(run.out.effectors[1].state, TrackState::Lost);
}

TEST(VisionDrawn, BrightnessStepOfThirtyPercentKeepsTracking) {
  for (double step : {0.7, 1.3}) {
    DrawnRun run;
    DrawnBody body;
    for (int i = 0; i < 10; ++i) run.step(body, 1.0 / std::max(1.0, step));
    for (int i = 0; i < 10; ++i) {
      run.step(body, step / std::max(1.0, step));
      for (Effector e : {Effector::Head, Effector::HandLeft, Effector::HandRight}) {
        EXPECT_EQ(run.out.effectors[index(e)].state, TrackState::Tracked)
            << effectorName(e) << " step " << step;
      }
      EXPECT_LT(run.error(Effector::Head, body.head_W), 0.015);
      EXPECT_LT(run.error(Effector::HandLeft, body.hand_left_W), 0.015);
    }
  }
}

TEST(VisionDrawn, DroppedFrameIsBridgedByTheFilter) {
  DrawnRun run;
  DrawnBody body;
  const Eigen::Vector3d v(0.0, 0.0, 0.6);  // left hand rises at 0.6 m/s
  for (int i = 0; i < 20; ++i) {
    body.hand_left_W = Eigen::Vector3d(0.05, 0.24, 0.76) + v * (i / 30.0);
    StereoFrame f = test::drawFrame(run.calib, body, i, 1.0, run.rng);
    if (i == 12) continue;  // the source dropped this frame: the next one comes 2/30 s later
    run.vision.process(f, run.out, run.goals);
    EXPECT_EQ(run.out.effectors[1].state, TrackState::Tracked) << "frame " << i;
  }
  EXPECT_LT(run.error(Effector::HandLeft, body.hand_left_W), 0.02);
  EXPECT_GT(run.out.effectors[1].v_W.z(), 0.3);
}

TEST(VisionDrawn, SkinTrainingFromSelectedPixels) {
  DrawnRun run;
  std::mt19937 rng(3);
  DrawnBody body;
  StereoFrame f = test::drawFrame(run.calib, body, 0, 1.0, rng);
  cv::Mat selection = cv::Mat::zeros(f.left.size(), CV_8UC1);
  const cv::Point2d head = projectLeft(run.calib, body.head_W);
  cv::circle(selection, head, 8, cv::Scalar(255), cv::FILLED);
  const ModelFitResult r = run.vision.trainSkin(f.left, selection);
  ASSERT_TRUE(r.ok) << r.error;
  const double sum = test::kSkin[0] + test::kSkin[1] + test::kSkin[2];
  EXPECT_NEAR(run.vision.settings().skin.mean_rg[0], test::kSkin[2] / sum, 0.01);
  EXPECT_NEAR(run.vision.settings().skin.mean_rg[1], test::kSkin[1] / sum, 0.01);
  for (int i = 0; i < 5; ++i) run.step(body);
  EXPECT_LT(run.error(Effector::Head, body.head_W), 0.015);
  // Too few pixels: refused, with a reason.
  cv::Mat tiny = cv::Mat::zeros(f.left.size(), CV_8UC1);
  tiny.at<unsigned char>(10, 10) = 255;
  const ModelFitResult bad = run.vision.trainSkin(f.left, tiny);
  EXPECT_FALSE(bad.ok);
  EXPECT_NE(bad.error.find("at least 20"), std::string::npos);
}

TEST(VisionDrawn, ChromaKeyLearnedFromBackgroundFrames) {
  const StereoCalibration calib = test::drawnRig();
  cv::Mat bg(calib.image_size, CV_8UC3, cv::Scalar(170, 120, 30));  // a blue-ish key instead of green
  SegmentationSettings seg;
  ASSERT_TRUE(learnChromaKey({bg}, seg).ok);
  double h = 0, s = 0, v = 0;
  cv::Mat px(1, 1, CV_8UC3, cv::Scalar(170, 120, 30)), hsv;
  cv::cvtColor(px, hsv, cv::COLOR_BGR2HSV_FULL);
  h = hsv.at<cv::Vec3b>(0)[0] * 360.0 / 256.0;
  (void)s;
  (void)v;
  EXPECT_NEAR(seg.key_hue_deg, h, 3.0);
}

TEST(VisionDrawn, BackgroundModelFallbackFindsTheSubject) {
  DrawnRun run;
  PipelineSettings s;
  s.segmentation.method = SegmentationMethod::BackgroundModel;
  run.vision.applySettings(s);
  // Empty scene for a while (the model learns it), then the subject walks in.
  std::mt19937 rng(9);
  const StereoCalibration& calib = run.calib;
  DrawnBody body;
  for (int i = 0; i < 30; ++i) {
    StereoFrame f;
    f.index = i;
    f.t_s = i / 30.0;
    f.left = cv::Mat(calib.image_size, CV_8UC3, test::kGreen);
    f.right = f.left.clone();
    run.vision.process(f, run.out, run.goals);
  }
  for (int i = 30; i < 36; ++i) {
    StereoFrame f = test::drawFrame(calib, body, i, 1.0, rng);
    run.vision.process(f, run.out, run.goals);
  }
  EXPECT_FALSE(run.out.chroma_key);
  EXPECT_EQ(run.out.effectors[0].state, TrackState::Tracked);
  EXPECT_LT(run.error(Effector::Head, body.head_W), 0.02);
}

}  // namespace
}  // namespace reachlab::pipeline
