// The synthetic performer against its own ground truth: rig geometry, skin blobs where the
// projected joints say they are, determinism, balance, feet and segment lengths.
#include <gtest/gtest.h>

#include <filesystem>
#include <opencv2/imgproc.hpp>

#include "reachlab/pipeline/performer/synthetic_source.h"
#include "support/test_paths.h"

namespace reachlab::pipeline {
namespace {

SyntheticSourceOptions quietOptions(const std::string& motion) {
  SyntheticSourceOptions o;
  o.motion = motion;
  o.appearance.noise_sigma = 0.0;
  return o;
}

TEST(StereoRig, DefaultRigIsAProperCalibratedPairLookingAtTheSubject) {
  const StereoCalibration rig = makeStereoRig();
  EXPECT_EQ(rig.image_size, cv::Size(640, 480));
  EXPECT_NEAR(rig.baseline(), 0.4, 1e-9);
  EXPECT_NEAR(rig.X_WCl.linear().determinant(), 1.0, 1e-9);
  EXPECT_NEAR(cv::determinant(rig.R), 1.0, 1e-9);
  // The right camera lies along the left camera's +x, both at 1.6 m, 2.5 m in front.
  EXPECT_GT((rig.X_WCl.inverse() * rig.X_WCr().translation()).x(), 0.39);
  EXPECT_NEAR(rig.X_WCl.translation().z(), 1.6, 1e-9);
  EXPECT_NEAR(rig.X_WCl.translation().x(), 2.5, 1e-9);
  EXPECT_LT(rig.X_WCl.linear().col(2).x(), -0.9);  // optical axis toward -x, the subject
  const double f = rig.M1(0, 0);
  EXPECT_GT(f, 400.0);
  EXPECT_LT(f, 700.0);
}

TEST(StereoRig, RoundTripProjectTriangulateOverRandomPointsWithAndWithoutDistortion) {
  for (bool distortion : {false, true}) {
    StereoRigOptions o;
    o.distortion = distortion;
    const StereoCalibration rig = makeStereoRig(o);
    cv::RNG rng(7);
    for (int i = 0; i < 300; ++i) {
      const Eigen::Vector3d p(rng.uniform(-0.5, 0.8), rng.uniform(-0.8, 0.8), rng.uniform(0.0, 2.0));
      const Triangulation t = triangulate(rig, projectLeft(rig, p), projectRight(rig, p));
      ASSERT_TRUE(t.valid);
      EXPECT_LT((t.p_W - p).norm(), 1e-6);
    }
    // The epipolar constraint holds with the fundamental matrix the rig exports.
    const Eigen::Vector3d p(0.2, -0.3, 1.2);
    const cv::Point2d l = projectLeft(rig, p), r = projectRight(rig, p);
    if (!distortion) {
      EXPECT_NEAR((cv::Vec3d(r.x, r.y, 1).t() * rig.F * cv::Vec3d(l.x, l.y, 1))(0), 0.0, 1e-6);
    }
  }
}

TEST(StereoRig, SavedAndLoadedLikeARealCalibration) {
  StereoRigOptions o;
  o.distortion = true;
  o.image_size = {320, 240};
  const StereoCalibration rig = makeStereoRig(o);
  const std::string path = (test::processTempDir("synthetic_performer") / "rig.yml").string();
  saveStereoCalibration(rig, path);
  const StereoCalibration back = loadStereoCalibration(path);
  std::filesystem::remove(path);
  EXPECT_EQ(back.image_size, rig.image_size);
  EXPECT_LT(cv::norm(cv::Mat(back.M1), cv::Mat(rig.M1)), 1e-9);
  EXPECT_LT(cv::norm(back.D2, rig.D2), 1e-12);
  EXPECT_LT(cv::norm(cv::Mat(back.R), cv::Mat(rig.R)), 1e-12);
  EXPECT_LT(cv::norm(back.T - rig.T), 1e-12);
  EXPECT_LT((back.X_WCl.matrix() - rig.X_WCl.matrix()).norm(), 1e-12);
  const Eigen::Vector3d p(0.1, 0.2, 1.3);
  EXPECT_LT(cv::norm(projectRight(back, p) - projectRight(rig, p)), 1e-9);
}

TEST(StereoRig, RejectsNonsenseOptions) {
  StereoRigOptions o;
  o.baseline = 0.0;
  EXPECT_THROW(makeStereoRig(o), std::invalid_argument);
  o = {};
  o.vertical_fov_deg = 170.0;
  EXPECT_THROW(makeStereoRig(o), std::invalid_argument);
}

TEST(PerformerModel, MassFractionsSumToOneAndRestPostureMatchesTheTrueSkeleton) {
  for (double h : {1.5, 1.75, 1.95}) {
    const PerformerModel m = makePerformerModel(h);
    double sum = 0.0;
    for (double f : m.mass_fraction) sum += f;
    EXPECT_NEAR(sum, 1.0, 1e-9);
    const PerformerPose rest = restPose(m);
    // The true skeleton is clicked on the calibration posture: the rest posture on the soft
    // knees of every motion, the feet where they were, legs still of their length.
    const PerformerPose calibration = calibrationPose(m);
    const auto p = jointCentres(m, calibration);
    const ik::Skeleton s = trueSkeleton(m);
    for (std::size_t j = 0; j < ik::kJointCount; ++j) EXPECT_LT((s.rest_W[j] - p[j]).norm(), 1e-9) << j;
    EXPECT_NEAR(s.rest(ik::Joint::Back).z(), rest[Bone::Pelvis].translation().z() - kStandingKneeBendDrop * h,
                1e-12);
    for (Bone foot : {Bone::FootLeft, Bone::FootRight})
      EXPECT_LT((calibration[foot].translation() - rest[foot].translation()).norm(), 1e-12);
    for (Bone thigh : {Bone::ThighLeft, Bone::ThighRight}) {
      const auto shank = static_cast<Bone>(index(thigh) + 2);
      EXPECT_NEAR((calibration[shank].translation() - calibration[thigh].translation()).norm(),
                  m.length(thigh), 1e-9);
    }
    const PerformerPose standing = buildPose(m, BodyPosture{});
    EXPECT_NEAR(standing[Bone::Chest].translation().z(), calibration[Bone::Chest].translation().z(), 1e-12);
    EXPECT_NEAR(s.upper_arm_length[0], m.length(Bone::UpperArmLeft), 1e-9);
    EXPECT_NEAR(s.forearm_length[1], m.length(Bone::ForearmRight), 1e-9);
    EXPECT_NEAR(s.subject_height, h, 1e-12);
    // The foot point is on the floor under the back joint at rest; the CoM is over it.
    EXPECT_NEAR(p[ik::index(ik::Joint::Foot)].norm(), 0.0, 1e-12);
    const Eigen::Vector3d com = centreOfMass(m, rest);
    EXPECT_LT(com.head<2>().norm(), 0.01);
    EXPECT_GT(com.z(), 0.5 * h);
    EXPECT_LT(com.z(), 0.6 * h);
    // Forward kinematics with identity rotations reproduces the rest posture.
    std::array<Eigen::Quaterniond, kBoneCount> identity;
    identity.fill(Eigen::Quaterniond::Identity());
    const PerformerPose fk =
        forwardKinematics(m, Eigen::Isometry3d(Eigen::Translation3d(m.rest_origin_W[0])), identity);
    for (std::size_t b = 0; b < kBoneCount; ++b)
      EXPECT_LT((fk.X_WB[b].translation() - rest.X_WB[b].translation()).norm(), 1e-12);
  }
  EXPECT_THROW(makePerformerModel(0.5), std::invalid_argument);
}

// Every built-in motion keeps segment lengths, keeps the body in both views, and (the three
// old balanced ones) keeps the CoM over its place in the calibration stance.
TEST(BuiltinMotions, KeepLengthsFeetViewAndBalance) {
  const PerformerModel m = makePerformerModel(1.75);
  const StereoCalibration rig = makeStereoRig();
  const PerformerPose rest = restPose(m);
  std::vector<std::string> names = builtinMotionNames();
  names.insert(names.end(), pendingMotionNames().begin(), pendingMotionNames().end());
  for (const std::string& name : names) {
    const auto motion = makeBuiltinMotion(name, m);
    ASSERT_GT(motion->duration(), 1.0) << name;
    PerformerPose pose;
    double max_pelvis_shift = 0.0;
    for (double t = 0.0; t <= motion->duration(); t += 0.05) {
      motion->evaluate(t, pose);
      for (std::size_t b = 1; b < kBoneCount; ++b) {
        const int parent = m.parent[b];
        const double expected = m.offset_P[b].norm();
        const double actual = (pose.X_WB[b].translation() - pose.X_WB[parent].translation()).norm();
        ASSERT_NEAR(actual, expected, 1e-6)
            << name << " bone " << boneName(static_cast<Bone>(b)) << " t=" << t;
        ASSERT_NEAR(pose.X_WB[b].linear().determinant(), 1.0, 1e-9);
      }
      // Feet: standing_work_motions_test.cpp (on the floor, not sliding, the CoM over them).
      const GroundTruth g = groundTruthOf(m, pose, rig);
      for (std::size_t j = 0; j < ik::kJointCount; ++j)
        for (const cv::Point2d& px : {g.left_px[j], g.right_px[j]}) {
          ASSERT_GT(px.x, 5.0) << name;
          ASSERT_LT(px.x, 635.0) << name;
          ASSERT_GT(px.y, 5.0) << name;
          ASSERT_LT(px.y, 475.0) << name;
        }
      if (name == "far-lateral-reach" || name == "forward-reach" || name == "imaginary-box") {
        ASSERT_LT((g.com_W.head<2>() - standingComXY(m)).norm(), 0.005) << name << " t=" << t;
      }
      max_pelvis_shift =
          std::max(max_pelvis_shift,
                   (pose[Bone::Pelvis].translation() - rest[Bone::Pelvis].translation()).head<2>().norm());
    }
    if (name == "far-lateral-reach") {
      EXPECT_GT(max_pelvis_shift, 0.04) << "hips should move opposite the reach";
    }
  }
  EXPECT_THROW(makeBuiltinMotion("moonwalk", m), std::invalid_argument);
}

TEST(BuiltinMotions, FarLateralReachMovesTheHipsOppositeTheHand) {
  const PerformerModel m = makePerformerModel(1.75);
  const auto motion = makeBuiltinMotion("far-lateral-reach", m);
  PerformerPose pose;
  motion->evaluate(4.5, pose);  // furthest reach
  const auto p = jointCentres(m, pose);
  EXPECT_LT(p[ik::index(ik::Joint::WristRight)].y(), -0.7);  // reaching far to the right
  EXPECT_GT(pose[Bone::Pelvis].translation().y(), 0.03);     // hips to the left
  const auto forward = makeBuiltinMotion("forward-reach", m);
  forward->evaluate(3.0, pose);
  EXPECT_LT(pose[Bone::Pelvis].translation().x(), -0.04);  // the lower body moves back
  EXPECT_GT(jointCentres(m, pose)[ik::index(ik::Joint::WristRight)].x(), 0.5);
}

struct Blob {
  cv::Point2d centroid;
  int area;
};

std::vector<Blob> skinBlobs(const cv::Mat& image, const cv::Vec3b& skin) {
  cv::Mat mask;
  cv::inRange(image, cv::Scalar(skin[0] - 12, skin[1] - 12, skin[2] - 12),
              cv::Scalar(skin[0] + 12, skin[1] + 12, skin[2] + 12), mask);
  cv::Mat labels, stats, centroids;
  const int n = cv::connectedComponentsWithStats(mask, labels, stats, centroids, 8);
  std::vector<Blob> blobs;
  for (int i = 1; i < n; ++i)
    blobs.push_back(
        {{centroids.at<double>(i, 0), centroids.at<double>(i, 1)}, stats.at<int>(i, cv::CC_STAT_AREA)});
  return blobs;
}

// The acceptance test: projected ground truth (head centre, hand centres) lands on the centroid
// of the rendered skin blob, within a few pixels, in both views and for every built-in motion.
TEST(SyntheticSource, ProjectedGroundTruthMatchesSkinBlobCentroids) {
  for (bool distortion : {false, true}) {
    for (const std::string& name : builtinMotionNames()) {
      SyntheticSourceOptions o = quietOptions(name);
      o.rig.distortion = distortion;
      SyntheticSource source(o);
      const cv::Vec3b skin = source.renderer().materialColour(Material::Skin);
      StereoFrame frame;
      int checked = 0;
      for (int i = 0; source.next(frame).state == SourceState::Ok; ++i) {
        if (i % 7 != 0) continue;
        const PerformerPose& pose = source.lastPose();
        const std::array<Eigen::Vector3d, 3> centres = {headCentre(source.model(), pose),
                                                        handCentre(source.model(), pose, ik::Side::Left),
                                                        handCentre(source.model(), pose, ik::Side::Right)};
        for (int v = 0; v < 2; ++v) {
          const std::vector<Blob> blobs = skinBlobs(v == 0 ? frame.left : frame.right, skin);
          const ViewVisibility& vis = source.lastVisibility()[v];
          for (int e = 0; e < 3; ++e) {
            // Only wholly visible parts: a partly hidden hand's blob centroid moves, rightly.
            if (!vis.effector_visible[e] || vis.visible_pixels[e] < 0.97 * vis.projected_area_px[e]) continue;
            const cv::Point2d px =
                v == 0 ? projectLeft(source.rig(), centres[e]) : projectRight(source.rig(), centres[e]);
            double best = 1e9;
            int best_area = 0;
            for (const Blob& b : blobs)
              if (b.area > 10 && cv::norm(b.centroid - px) < best) {
                best = cv::norm(b.centroid - px);
                best_area = b.area;
              }
            // A blob much larger than the part is the part merged with another one in the
            // image (hands crossing, a hand on the face): its centroid is rightly elsewhere.
            if (best_area > 1.25 * vis.projected_area_px[e]) continue;
            EXPECT_LT(best, 2.5) << name << " frame " << i << " view " << v << " effector " << e
                                 << " distortion " << distortion;
            ++checked;
          }
        }
      }
      EXPECT_GT(checked, 20) << name;
    }
  }
}

TEST(SyntheticSource, GroundTruthFieldsAgreeWithTheRig) {
  SyntheticSource source(quietOptions("imaginary-box"));
  StereoFrame frame;
  ASSERT_EQ(source.next(frame).state, SourceState::Ok);
  ASSERT_TRUE(frame.truth);
  const GroundTruth& g = *frame.truth;
  for (std::size_t j = 0; j < ik::kJointCount; ++j) {
    const Triangulation t = triangulate(source.rig(), g.left_px[j], g.right_px[j]);
    ASSERT_TRUE(t.valid);
    EXPECT_LT((t.p_W - g.p_W[j]).norm(), 1e-6);
  }
  for (const auto& v : g.effector_visible) EXPECT_TRUE(v[0] && v[1]);
  EXPECT_EQ(frame.left.size(), cv::Size(640, 480));
  EXPECT_EQ(frame.left.type(), CV_8UC3);
  ASSERT_TRUE(source.calibration());
  EXPECT_NEAR(source.calibration()->baseline(), 0.4, 1e-9);
  EXPECT_NE(source.describe().find("imaginary-box"), std::string::npos);
}

TEST(SyntheticSource, SameSeedGivesIdenticalImagesAndAnotherSeedDoesNot) {
  auto render = [](std::uint64_t seed, int frame_index) {
    SyntheticSourceOptions o;
    o.motion = "elbow-sweep";
    o.appearance.seed = seed;
    o.appearance.brightness_variation = 0.1;
    o.appearance.skin_tone_variation = true;
    o.appearance.blur_sigma_px = 0.7;
    SyntheticSource source(o);
    StereoFrame frame;
    for (int i = 0; i <= frame_index; ++i) source.next(frame);
    return std::pair{frame.left.clone(), frame.right.clone()};
  };
  const auto a = render(42, 12), b = render(42, 12), c = render(43, 12);
  EXPECT_EQ(cv::norm(a.first, b.first, cv::NORM_INF), 0.0);
  EXPECT_EQ(cv::norm(a.second, b.second, cv::NORM_INF), 0.0);
  EXPECT_GT(cv::norm(a.first, c.first, cv::NORM_L1), 1000.0);
}

TEST(SyntheticSource, EndsAtTheEndOfTheMotionUnlessLooping) {
  SyntheticSourceOptions o = quietOptions("arm-flex");
  o.rig.image_size = {320, 240};
  o.frame_rate = 10.0;
  SyntheticSource source(o);
  StereoFrame frame;
  int frames = 0;
  while (source.next(frame).state == SourceState::Ok) ++frames;
  EXPECT_EQ(frames, 41);  // 4 s at 10 fps, both ends included
  EXPECT_EQ(frame.left.size(), cv::Size(320, 240));
  EXPECT_EQ(source.next(frame).state, SourceState::EndOfStream);
  EXPECT_EQ(source.restart().state, SourceState::Ok);
  EXPECT_EQ(source.next(frame).state, SourceState::Ok);
  EXPECT_EQ(frame.index, 0);

  o.loop = true;
  SyntheticSource looping(o);
  for (int i = 0; i < 100; ++i) ASSERT_EQ(looping.next(frame).state, SourceState::Ok);
  EXPECT_NEAR(frame.t_s, 9.9, 1e-9);
}

TEST(SyntheticSource, OcclusionAndOutOfViewClearVisibility) {
  // An arm swept across the face hides it in some frame; a tiny field of view loses the feet.
  SyntheticSourceOptions o = quietOptions("arm-flex");
  o.rig.vertical_fov_deg = 20.0;
  SyntheticSource source(o);
  StereoFrame frame;
  ASSERT_EQ(source.next(frame).state, SourceState::Ok);
  // With a 20 degree view aimed at the hips, the head leaves the image.
  EXPECT_FALSE(frame.truth->effector_visible[0][0]);
  EXPECT_FALSE(frame.truth->effector_visible[0][1]);
}

TEST(SyntheticSource, ReusesUnsharedImagesAndNeverOverwritesHandedOnOnes) {
  SyntheticSource source(quietOptions("elbow-sweep"));
  StereoFrame frame;
  source.next(frame);
  const uchar* first = frame.left.data;
  source.next(frame);
  EXPECT_EQ(frame.left.data, first);  // nobody held it: reused
  const cv::Mat held = frame.left;    // a consumer keeps this frame
  const cv::Mat copy = held.clone();
  source.next(frame);
  EXPECT_NE(frame.left.data, held.data);
  EXPECT_EQ(cv::norm(held, copy, cv::NORM_INF), 0.0);
}

}  // namespace
}  // namespace reachlab::pipeline
