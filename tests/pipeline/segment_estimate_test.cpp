// The skeleton's lengths estimated from noisy clicks (segment_estimate.h): a click's covariance is
// what its noise does to the triangulated point (mostly along the viewing rays); over many click
// draws of a known person the estimated lengths are closer to the truth than the clicked
// distances, even for a person whose proportions are a population SD off the prior; exact clicks
// give the exact lengths back; a clearly asymmetric person keeps two lengths; an ankle on the
// floor is pulled onto it, a lifted one is not; a clicked trunk is pulled over the feet, a clear
// lean is not; a clicked shoulder line is turned to face the cameras, a clear turn is not; a
// clicked head is pulled over the shoulders, a clear forward head is not.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <random>

#include "reachlab/ik/skeleton.h"
#include "reachlab/pipeline/calibration/segment_estimate.h"
#include "reachlab/pipeline/calibration/skeleton_clicks.h"
#include "support/test_rig.h"

namespace reachlab::pipeline {
namespace {

struct Person {
  ik::CalibrationJoints joints;
  std::array<double, 2> upper_arm{}, forearm{};
  double shoulder_width = 0.0;
};

// A 1.75 m person standing 2.5 m in front of the rig, arms hanging, with the given lengths
// (the prior's means: upper arm 0.3255, forearm 0.2555, shoulder width 0.393 m).
Person personWith(std::array<double, 2> upper, std::array<double, 2> fore, double width) {
  Person p;
  p.joints = ik::calibrationJointsOf(ik::defaultSkeleton(1.75));
  p.joints.subject_height.reset();
  p.joints.back_W.reset();
  for (int s = 0; s < 2; ++s) {
    p.joints.knee_W[s].reset();
    p.joints.ankle_W[s].reset();
  }
  const Eigen::Vector3d mid = 0.5 * (p.joints.shoulder_left_W + p.joints.shoulder_right_W);
  for (int s = 0; s < 2; ++s) {
    const double sign = s == 0 ? 1.0 : -1.0;
    const Eigen::Vector3d shoulder = mid + sign * 0.5 * width * Eigen::Vector3d::UnitY();
    const Eigen::Vector3d hanging(0.0, sign * std::sin(0.08), -std::cos(0.08));
    (s == 0 ? p.joints.shoulder_left_W : p.joints.shoulder_right_W) = shoulder;
    (s == 0 ? p.joints.elbow_left_W : p.joints.elbow_right_W) = shoulder + upper[s] * hanging;
    (s == 0 ? p.joints.wrist_left_W : p.joints.wrist_right_W) = shoulder + (upper[s] + fore[s]) * hanging;
  }
  p.upper_arm = upper;
  p.forearm = fore;
  p.shoulder_width = width;
  return p;
}

// The person's arms and head clicked in both views with a Gaussian error of sigma px per axis
// (a refused second click clicked again), the estimator told that sigma.
SkeletonClicks clickPerson(const StereoCalibration& rig, const Person& person, double sigma,
                           std::mt19937& rng) {
  std::normal_distribution<double> error(0.0, sigma > 0.0 ? sigma : 1.0);
  auto noise = [&] { return sigma > 0.0 ? cv::Point2d(error(rng), error(rng)) : cv::Point2d(0.0, 0.0); };
  SkeletonClicks clicks(rig);
  clicks.estimation.click_sigma_px = sigma;
  const ik::CalibrationJoints& j = person.joints;
  const std::pair<ClickJoint, Eigen::Vector3d> targets[] = {{ClickJoint::ShoulderLeft, j.shoulder_left_W},
                                                            {ClickJoint::ShoulderRight, j.shoulder_right_W},
                                                            {ClickJoint::ElbowLeft, j.elbow_left_W},
                                                            {ClickJoint::ElbowRight, j.elbow_right_W},
                                                            {ClickJoint::WristLeft, j.wrist_left_W},
                                                            {ClickJoint::WristRight, j.wrist_right_W},
                                                            {ClickJoint::Head, *j.head_W}};
  for (const auto& [c, p] : targets) {
    clicks.select(c);
    clicks.click(StereoSide::Left, projectLeft(rig, p) + noise());
    for (int attempt = 0; attempt < 50; ++attempt)
      if (clicks.click(StereoSide::Right, projectRight(rig, p) + noise()).kind ==
          ClickOutcome::Kind::Accepted)
        break;
  }
  return clicks;
}

TEST(SegmentEstimate, AClicksCovarianceIsWhatItsNoiseDoesToTheTriangulatedPoint) {
  const StereoCalibration rig = test::testRig();
  const Eigen::Vector3d p(0.1, 0.2, 1.2);
  const auto model = clickedPoint(rig, projectLeft(rig, p), projectRight(rig, p), 1.36);
  ASSERT_TRUE(model);
  EXPECT_LT((model->p_W - p).norm(), 1e-6);
  std::mt19937 rng(3);
  std::normal_distribution<double> error(0.0, 1.36);
  Eigen::Matrix3d scatter = Eigen::Matrix3d::Zero();
  const int n = 4000;
  for (int i = 0; i < n; ++i) {
    const Triangulation t = triangulate(rig, projectLeft(rig, p) + cv::Point2d(error(rng), error(rng)),
                                        projectRight(rig, p) + cv::Point2d(error(rng), error(rng)));
    ASSERT_TRUE(t.valid);
    scatter += (t.p_W - p) * (t.p_W - p).transpose();
  }
  scatter /= n;
  // The largest axis (along the viewing rays) and its spread agree with the sampled points.
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> modelled(model->covariance), sampled(scatter);
  EXPECT_NEAR(std::sqrt(modelled.eigenvalues()(2)), std::sqrt(sampled.eigenvalues()(2)),
              0.1 * std::sqrt(sampled.eigenvalues()(2)));
  EXPECT_GT(std::abs(modelled.eigenvectors().col(2).dot(sampled.eigenvectors().col(2))), 0.99);
  EXPECT_GT(modelled.eigenvalues()(2), 9.0 * modelled.eigenvalues()(1)) << "depth is the uncertain axis";
  const auto exact = clickedPoint(rig, projectLeft(rig, p), projectRight(rig, p), 0.0);
  ASSERT_TRUE(exact);
  EXPECT_EQ(exact->covariance, Eigen::Matrix3d::Zero());
}

TEST(SegmentEstimate, ExactClicksGiveTheExactLengthsBack) {
  const StereoCalibration rig = test::testRig();
  // Far from the prior's proportions, and asymmetric: exact clicks are trusted as they are.
  const Person person = personWith({0.35, 0.31}, {0.23, 0.26}, 0.44);
  std::mt19937 rng(1);
  const SkeletonClicks clicks = clickPerson(rig, person, 0.0, rng);
  const auto lengths = clicks.segmentLengths();
  ASSERT_TRUE(lengths);
  const ik::SkeletonResult built = clicks.buildSkeleton();
  ASSERT_TRUE(built.skeleton) << built.error;
  for (int s = 0; s < 2; ++s) {
    EXPECT_NEAR(lengths->upper_arm[s], person.upper_arm[s], 1e-6);
    EXPECT_NEAR(lengths->forearm[s], person.forearm[s], 1e-6);
    EXPECT_NEAR(built.skeleton->upper_arm_length[s], person.upper_arm[s], 1e-6);
    EXPECT_NEAR(built.skeleton->forearm_length[s], person.forearm[s], 1e-6);
  }
  EXPECT_NEAR(built.skeleton->shoulder_width, person.shoulder_width, 1e-6);
  EXPECT_EQ(lengths->upper_arm_sigma[0], 0.0);
}

// Over many click draws: RMS of (estimate - truth) for the skeleton's and the clicked lengths.
struct Errors {
  double fused_rms = 0.0, clicked_rms = 0.0, fused_mean = 0.0;
};

std::array<Errors, 3> errorsOver(const Person& person, int draws, unsigned seed) {
  const StereoCalibration rig = test::testRig();
  std::mt19937 rng(seed);
  std::array<Errors, 3> e{};  // upper arm, forearm, shoulder width (left side for the arms)
  for (int i = 0; i < draws; ++i) {
    const SkeletonClicks clicks = clickPerson(rig, person, kDefaultClickNoisePx, rng);
    const auto l = clicks.segmentLengths();
    EXPECT_TRUE(l);
    if (!l) continue;
    const std::array<std::array<double, 3>, 3> v = {
        {{l->upper_arm[0], l->upper_arm_clicked[0], person.upper_arm[0]},
         {l->forearm[0], l->forearm_clicked[0], person.forearm[0]},
         {l->shoulder_width, l->shoulder_width_clicked, person.shoulder_width}}};
    for (int k = 0; k < 3; ++k) {
      e[k].fused_rms += std::pow(v[k][0] - v[k][2], 2);
      e[k].clicked_rms += std::pow(v[k][1] - v[k][2], 2);
      e[k].fused_mean += v[k][0] - v[k][2];
    }
  }
  for (Errors& x : e) {
    x.fused_rms = std::sqrt(x.fused_rms / draws);
    x.clicked_rms = std::sqrt(x.clicked_rms / draws);
    x.fused_mean /= draws;
  }
  return e;
}

TEST(SegmentEstimate, NoisyClicksOfAKnownPersonGiveLengthsCloserToTheTruthThanTheClickedOnes) {
  // The prior's own proportions, and a person one population SD off them on every segment.
  for (const Person& person : {personWith({0.3255, 0.3255}, {0.2555, 0.2555}, 0.393),
                               personWith({0.344, 0.344}, {0.239, 0.239}, 0.414)}) {
    const std::array<Errors, 3> e = errorsOver(person, 300, 5);
    const char* names[] = {"upper arm", "forearm", "shoulder width"};
    for (int k = 0; k < 3; ++k) {
      SCOPED_TRACE(names[k]);
      EXPECT_LT(e[k].fused_rms, 0.8 * e[k].clicked_rms)
          << "fused " << e[k].fused_rms << " clicked " << e[k].clicked_rms;
      EXPECT_LT(std::abs(e[k].fused_mean), 0.015) << "the estimate is not biased by more than 1.5 cm";
      EXPECT_LT(e[k].fused_rms, 0.02);
    }
  }
}

TEST(SegmentEstimate, AClearlyAsymmetricPersonKeepsTwoLengths) {
  const StereoCalibration rig = test::testRig();
  // Left forearm 2 cm (8 %) shorter (within buildSkeleton's 15 % allowance), careful clicks.
  const Person person = personWith({0.33, 0.33}, {0.25, 0.27}, 0.40);
  std::mt19937 rng(2);
  int kept = 0;
  double difference = 0.0;
  const int draws = 40;
  for (int i = 0; i < draws; ++i) {
    const SkeletonClicks clicks = clickPerson(rig, person, 0.3, rng);
    const auto l = clicks.segmentLengths();
    ASSERT_TRUE(l);
    kept += l->forearm_pooled ? 0 : 1;
    difference += l->forearm[1] - l->forearm[0];
    const ik::SkeletonResult built = clicks.buildSkeleton();
    ASSERT_TRUE(built.skeleton) << built.error;
    EXPECT_NEAR(built.skeleton->forearm_length[1] - built.skeleton->forearm_length[0],
                l->forearm[1] - l->forearm[0], 1e-9)
        << "the skeleton keeps the estimate's two lengths (not averaged)";
  }
  EXPECT_GE(kept, draws * 9 / 10);
  EXPECT_GT(difference / draws, 0.8 * 0.02);
  // A symmetric person's arms are pooled into one length in most draws.
  const Person symmetric = personWith({0.33, 0.33}, {0.25, 0.25}, 0.40);
  int pooled = 0;
  for (int i = 0; i < draws; ++i)
    pooled += clickPerson(rig, symmetric, 0.3, rng).segmentLengths()->forearm_pooled;
  EXPECT_GE(pooled, draws * 8 / 10);
}

// The hips are placed by the proportions, not clicked: a thigh from them to an exactly clicked
// knee is uncertain by the hip model's error (hip_centre_sigma_m). Mid-stride (CMU 12_01's first
// frame) the knees stand at heights the standing hips do not explain, and the thighs from exact
// clicks came out 1.154 apart, which buildSkeleton refuses (over 1.15): now they lean on each
// other and on the prior. Without the hip model's error they are the clicked distances.
TEST(SegmentEstimate, ThighsFromTheModelsHipsCarryItsErrorEvenWithExactClicks) {
  const ik::CalibrationJoints truth = ik::calibrationJointsOf(ik::defaultSkeleton(1.75));
  const auto exact = [](const Eigen::Vector3d& p) { return ClickedPoint{p, Eigen::Matrix3d::Zero()}; };
  ClickedJoints j;
  j.shoulder = {exact(truth.shoulder_left_W), exact(truth.shoulder_right_W)};
  j.elbow = {exact(truth.elbow_left_W), exact(truth.elbow_right_W)};
  j.wrist = {exact(truth.wrist_left_W), exact(truth.wrist_right_W)};
  j.head = exact(*truth.head_W);
  // One knee forward and up (the swing leg), the other back and down (the stance leg).
  j.knee[0] = exact(*truth.knee_W[0] + Eigen::Vector3d(0.18, 0.0, 0.07));
  j.knee[1] = exact(*truth.knee_W[1] + Eigen::Vector3d(-0.08, 0.0, -0.05));
  SegmentEstimationOptions options;
  options.click_sigma_px = 0.0;
  const auto ratio = [](const std::array<LengthEstimate, 2>& l) {
    return std::max(l[0].length, l[1].length) / std::min(l[0].length, l[1].length);
  };
  const SegmentEstimates e = estimateSegments(j, options);
  ASSERT_TRUE(e.thigh.present[0] && e.thigh.present[1]);
  ASSERT_GT(ratio(e.thigh.clicked), 1.15) << "the clicked thighs are further apart than a skeleton allows";
  EXPECT_GT(e.thigh.measured[0].sigma, 0.015) << "the hip model's error is in the thigh";
  EXPECT_LT(ratio(e.thigh.fused), 1.12);
  for (int s = 0; s < 2; ++s) {
    EXPECT_GT(e.thigh.fused[s].length, std::min(e.thigh.clicked[0].length, e.thigh.clicked[1].length));
    EXPECT_LT(e.thigh.fused[s].length, std::max(e.thigh.clicked[0].length, e.thigh.clicked[1].length));
  }
  options.priors.hip_centre_sigma_m = 0.0;
  const SegmentEstimates sure = estimateSegments(j, options);
  EXPECT_FALSE(sure.thigh.pooled);
  for (int s = 0; s < 2; ++s) EXPECT_NEAR(sure.thigh.fused[s].length, sure.thigh.clicked[s].length, 1e-9);
}

TEST(SegmentEstimate, AnAnkleOnTheFloorIsPulledOntoItALiftedOneKeepsItsClick) {
  const StereoCalibration rig = test::testRig();
  const double height = 1.75;
  std::mt19937 rng(4);
  std::normal_distribution<double> error(0.0, kDefaultClickNoisePx);
  double clicked_error = 0.0, estimated_error = 0.0;
  const int draws = 200;
  for (int i = 0; i < draws; ++i) {
    const Eigen::Vector3d ankle(0.05, 0.12, 0.039 * height);
    const auto click =
        clickedPoint(rig, projectLeft(rig, ankle) + cv::Point2d(error(rng), error(rng)),
                     projectRight(rig, ankle) + cv::Point2d(error(rng), error(rng)), kDefaultClickNoisePx);
    ASSERT_TRUE(click);
    ClickedJoints joints;
    const Person person = personWith({0.3255, 0.3255}, {0.2555, 0.2555}, 0.393);
    for (int s = 0; s < 2; ++s) {
      joints.shoulder[s].p_W = s == 0 ? person.joints.shoulder_left_W : person.joints.shoulder_right_W;
      joints.elbow[s].p_W = s == 0 ? person.joints.elbow_left_W : person.joints.elbow_right_W;
      joints.wrist[s].p_W = s == 0 ? person.joints.wrist_left_W : person.joints.wrist_right_W;
    }
    joints.typed_height = height;
    joints.ankle[0] = click;
    const SegmentEstimates e = estimateSegments(joints, {});
    ASSERT_TRUE(e.ankle[0]);
    clicked_error += (click->p_W - ankle).squaredNorm();
    estimated_error += (e.ankle[0]->p_W - ankle).squaredNorm();
    // The same foot lifted 25 cm off the floor is left where it was clicked (the gate is 3 SDs of
    // the click's height, ~10 cm here: a foot lifted less is not told from the click's noise).
    ClickedPoint lifted = *click;
    lifted.p_W.z() += 0.25;
    joints.ankle[0] = lifted;
    const SegmentEstimates up = estimateSegments(joints, {});
    EXPECT_FALSE(up.ankle_on_floor[0]);
    EXPECT_EQ(up.ankle[0]->p_W, lifted.p_W);
  }
  EXPECT_LT(std::sqrt(estimated_error / draws), 0.5 * std::sqrt(clicked_error / draws));
}

// A joint clicked in both views of `rig` with the default click noise (or exactly), with the
// covariance the default noise gives it.
struct StanceClicker {
  StanceClicker(const StereoCalibration& rig, unsigned seed) : rig(rig), rng(seed) {}
  ClickedPoint at(const Eigen::Vector3d& p, bool noisy) {
    const auto e = [&] { return noisy ? cv::Point2d(error(rng), error(rng)) : cv::Point2d(0, 0); };
    const auto c =
        clickedPoint(rig, projectLeft(rig, p) + e(), projectRight(rig, p) + e(), kDefaultClickNoisePx);
    EXPECT_TRUE(c);
    return c.value_or(ClickedPoint{});
  }
  // The person's shoulders, elbows and wrists.
  ClickedJoints arms(const ik::CalibrationJoints& truth, bool noisy) {
    ClickedJoints j;
    const std::array<Eigen::Vector3d, 2> shoulder = {truth.shoulder_left_W, truth.shoulder_right_W};
    const std::array<Eigen::Vector3d, 2> elbow = {truth.elbow_left_W, truth.elbow_right_W};
    const std::array<Eigen::Vector3d, 2> wrist = {truth.wrist_left_W, truth.wrist_right_W};
    for (int s = 0; s < 2; ++s) {
      j.shoulder[s] = at(shoulder[s], noisy);
      j.elbow[s] = at(elbow[s], noisy);
      j.wrist[s] = at(wrist[s], noisy);
    }
    return j;
  }
  const StereoCalibration& rig;
  std::mt19937 rng;
  std::normal_distribution<double> error{0.0, kDefaultClickNoisePx};
};

// A standing person's shoulders clicked with the default noise: along the viewing rays their
// mid-point is ~4 cm uncertain, and the skeleton's trunk leaned over the feet by as much (the
// ankles, held by the floor, are sure to a centimetre). The trunk-over-the-feet prior (the
// mid-shoulder over the mid-ankle, SD 3 cm) takes the lean's error down by more than
// half for a person standing 1 cm off the prior (200 draws: 38.9 -> 15.4 mm RMS); a person leaning 25 cm
// forward keeps the clicks (beyond 3 SDs).
TEST(SegmentEstimate, TheClickedTrunkIsPulledOverTheFeetAClearLeanKeepsItsClicks) {
  const StereoCalibration rig = test::testRig();
  const ik::CalibrationJoints truth = ik::calibrationJointsOf(ik::defaultSkeleton(1.75));
  StanceClicker clicker(rig, 7);
  auto click = [&](const Eigen::Vector3d& p, bool noisy) { return clicker.at(p, noisy); };
  const Eigen::Vector3d forward = Eigen::Vector3d::UnitX();  // the person faces the cameras (+x)
  const Eigen::Vector3d mid_ankle = 0.5 * (*truth.ankle_W[0] + *truth.ankle_W[1]);
  // The person: mid-shoulder 1 cm in front of the mid-ankle (1 cm off the prior's mean).
  const Eigen::Vector3d stance =
      (0.01 - forward.dot(0.5 * (truth.shoulder_left_W + truth.shoulder_right_W) - mid_ankle)) * forward;
  auto joints = [&](const Eigen::Vector3d& lean, bool noisy) {
    ClickedJoints j;
    const std::array<Eigen::Vector3d, 2> shoulder = {truth.shoulder_left_W, truth.shoulder_right_W};
    const std::array<Eigen::Vector3d, 2> elbow = {truth.elbow_left_W, truth.elbow_right_W};
    const std::array<Eigen::Vector3d, 2> wrist = {truth.wrist_left_W, truth.wrist_right_W};
    for (int s = 0; s < 2; ++s) {
      j.shoulder[s] = click(shoulder[s] + stance + lean, noisy);
      j.elbow[s] = click(elbow[s] + stance + lean, noisy);
      j.wrist[s] = click(wrist[s] + stance + lean, noisy);
      j.knee[s] = click(*truth.knee_W[s], noisy);
      j.ankle[s] = click(*truth.ankle_W[s], noisy);
    }
    j.head = click(*truth.head_W + stance + lean, noisy);
    return j;
  };
  auto leanOf = [&](const ClickedJoints& j, const Eigen::Vector3d& shift, const SegmentEstimates& e) {
    const Eigen::Vector3d mid = 0.5 * (j.shoulder[0].p_W + j.shoulder[1].p_W) + shift;
    const Eigen::Vector3d ankles = 0.5 * (e.ankle[0]->p_W + e.ankle[1]->p_W);
    return forward.dot(mid - ankles);
  };
  double clicked = 0.0, estimated = 0.0;
  const int draws = 200;
  for (int i = 0; i < draws; ++i) {
    const ClickedJoints j = joints(Eigen::Vector3d::Zero(), true);
    const SegmentEstimates e = estimateSegments(j, {});
    ASSERT_TRUE(e.ankle[0] && e.ankle[1]);
    EXPECT_NEAR(e.shoulder_shift[0].z(), 0.0, 1e-12);  // horizontally
    clicked += std::pow(leanOf(j, Eigen::Vector3d::Zero(), e) - 0.01, 2);
    estimated += std::pow(leanOf(j, 0.5 * (e.shoulder_shift[0] + e.shoulder_shift[1]), e) - 0.01, 2);
  }
  clicked = std::sqrt(clicked / draws);
  estimated = std::sqrt(estimated / draws);
  std::printf("trunk lean over the feet, RMS error of %d click draws: clicked %.1f mm, estimated %.1f mm\n",
              draws, 1e3 * clicked, 1e3 * estimated);
  EXPECT_GT(clicked, 0.025) << "the clicks' own lean error";
  EXPECT_LT(estimated, 0.5 * clicked) << clicked;
  // Leaning 25 cm forward, exactly clicked but with the default noise's uncertainty: kept.
  const ClickedJoints lean = joints(0.25 * forward, false);
  const SegmentEstimates kept = estimateSegments(lean, {});
  EXPECT_FALSE(kept.trunk_over_feet);
  EXPECT_LT(std::abs(forward.dot(kept.shoulder_shift[0] + kept.shoulder_shift[1])), 1e-3);
}

// The same person's shoulder line: clicked, its depth difference makes the trunk turn by up to
// 17 degrees (the viewing rays' uncertainty); the step asks for a subject facing the cameras, and
// the facing prior (the shoulder line across the viewing direction, SD 10 degrees) takes the turn's
// error down by more than half (200 draws: 12.4 -> 5.5 degrees RMS). A subject turned 70 degrees keeps the
// clicks (beyond 3 SDs).
TEST(SegmentEstimate, AClickedShoulderLineIsTurnedToFaceTheCamerasAClearTurnKeepsItsClicks) {
  const StereoCalibration rig = test::testRig();
  const ik::CalibrationJoints truth = ik::calibrationJointsOf(ik::defaultSkeleton(1.75));
  StanceClicker clicker(rig, 11);
  auto click = [&](const Eigen::Vector3d& p, bool noisy) { return clicker.at(p, noisy); };
  const Eigen::Vector3d mid = 0.5 * (truth.shoulder_left_W + truth.shoulder_right_W);
  // The shoulders of a subject turned `yaw` about the vertical through the mid-shoulder.
  auto joints = [&](double yaw, bool noisy) {
    const Eigen::Matrix3d turn = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    ClickedJoints j;
    const std::array<Eigen::Vector3d, 2> shoulder = {truth.shoulder_left_W, truth.shoulder_right_W};
    const std::array<Eigen::Vector3d, 2> elbow = {truth.elbow_left_W, truth.elbow_right_W};
    const std::array<Eigen::Vector3d, 2> wrist = {truth.wrist_left_W, truth.wrist_right_W};
    for (int s = 0; s < 2; ++s) {
      j.shoulder[s] = click(mid + turn * (shoulder[s] - mid), noisy);
      j.elbow[s] = click(mid + turn * (elbow[s] - mid), noisy);
      j.wrist[s] = click(mid + turn * (wrist[s] - mid), noisy);
    }
    j.head = click(*truth.head_W, noisy);
    return j;
  };
  auto yawOf = [](const ClickedJoints& j, const SegmentEstimates& e) {
    const Eigen::Vector3d across =
        (j.shoulder[0].p_W + e.shoulder_shift[0]) - (j.shoulder[1].p_W + e.shoulder_shift[1]);
    return std::atan2(-across.x(), across.y());
  };
  double clicked = 0.0, estimated = 0.0;
  const int draws = 200;
  const SegmentEstimates none{};
  for (int i = 0; i < draws; ++i) {
    const ClickedJoints j = joints(0.0, true);
    const SegmentEstimates e = estimateSegments(j, {});
    EXPECT_TRUE(e.shoulders_square);
    EXPECT_FALSE(e.trunk_over_feet);  // no ankles clicked
    clicked += std::pow(yawOf(j, none), 2);
    estimated += std::pow(yawOf(j, e), 2);
  }
  clicked = std::sqrt(clicked / draws);
  estimated = std::sqrt(estimated / draws);
  std::printf("shoulder line's turn, RMS error of %d click draws: clicked %.1f deg, estimated %.1f deg\n",
              draws, clicked * 180.0 / M_PI, estimated * 180.0 / M_PI);
  EXPECT_GT(clicked, 5.0 * M_PI / 180.0) << "the clicks' own turn error";
  EXPECT_LT(estimated, 0.5 * clicked) << clicked;
  const ClickedJoints turned = joints(70.0 * M_PI / 180.0, false);
  const SegmentEstimates kept = estimateSegments(turned, {});
  EXPECT_FALSE(kept.shoulders_square);
  EXPECT_NEAR(yawOf(turned, kept), 70.0 * M_PI / 180.0, 1e-6);
}

// The same person's head: its click is as uncertain along the viewing ray as a shoulder's, and
// the skeleton's neck -> head segment (the distance from the mid-shoulder point) came out long by
// the depth difference (on the suite's click seeds 5 and 9 the neck hung 26 / 38 mm under the
// head goal). The head prior (the head centre over the mid-shoulder point, SD 3 cm) takes the
// segment's error down by more than half over 200 draws (19.7 -> 7.7 mm RMS); a head 35 cm
// forward of the shoulders keeps its click (beyond 3 SDs of the prior and the clicks' own depth
// uncertainty, ~8 cm together).
TEST(SegmentEstimate, TheClickedHeadIsPulledOverTheShouldersAClearForwardHeadKeepsItsClick) {
  const StereoCalibration rig = test::testRig();
  const ik::CalibrationJoints truth = ik::calibrationJointsOf(ik::defaultSkeleton(1.75));
  StanceClicker clicker(rig, 5);
  const Eigen::Vector3d mid = 0.5 * (truth.shoulder_left_W + truth.shoulder_right_W);
  const double true_length = (*truth.head_W - mid).norm();
  auto joints = [&](const Eigen::Vector3d& head_offset, bool noisy) {
    ClickedJoints j = clicker.arms(truth, noisy);
    j.head = clicker.at(*truth.head_W + head_offset, noisy);
    return j;
  };
  // The neck -> head distance the skeleton gets: the head (with the shoulders' mean shift and its
  // own) from the mid-shoulder point (with theirs).
  auto lengthOf = [](const ClickedJoints& j, const SegmentEstimates& e, bool with_head_prior) {
    const Eigen::Vector3d both = 0.5 * (e.shoulder_shift[0] + e.shoulder_shift[1]);
    const Eigen::Vector3d shoulders = 0.5 * (j.shoulder[0].p_W + j.shoulder[1].p_W) + both;
    return (j.head->p_W + both + (with_head_prior ? e.head_shift : Eigen::Vector3d::Zero()) - shoulders)
        .norm();
  };
  double clicked = 0.0, estimated = 0.0;
  const int draws = 200;
  for (int i = 0; i < draws; ++i) {
    const ClickedJoints j = joints(Eigen::Vector3d::Zero(), true);
    const SegmentEstimates e = estimateSegments(j, {});
    EXPECT_TRUE(e.head_over_shoulders);
    EXPECT_NEAR(e.head_shift.z(), 0.0, 1e-12);  // horizontally: the head's height is the stature's
    clicked += std::pow(lengthOf(j, e, false) - true_length, 2);
    estimated += std::pow(lengthOf(j, e, true) - true_length, 2);
  }
  clicked = std::sqrt(clicked / draws);
  estimated = std::sqrt(estimated / draws);
  std::printf("neck -> head length, RMS error of %d click draws: clicked %.1f mm, estimated %.1f mm\n", draws,
              1e3 * clicked, 1e3 * estimated);
  EXPECT_GT(clicked, 0.008) << "the clicks' own error";
  EXPECT_LT(estimated, 0.5 * clicked) << clicked;
  // A head 35 cm forward of the shoulders (a bow), exactly clicked with the default noise's
  // uncertainty: kept.
  const ClickedJoints forward = joints(0.35 * Eigen::Vector3d::UnitX(), false);
  const SegmentEstimates kept = estimateSegments(forward, {});
  EXPECT_FALSE(kept.head_over_shoulders);
  EXPECT_EQ(kept.head_shift, Eigen::Vector3d::Zero());
  // Without the priors (use_prior false) the head is not moved.
  SegmentEstimationOptions no_prior;
  no_prior.use_prior = false;
  EXPECT_EQ(estimateSegments(joints(Eigen::Vector3d::Zero(), true), no_prior).head_shift,
            Eigen::Vector3d::Zero());
}

// A covariance that is not finite (a corrupt clicks file's degenerate triangulation) moves no
// shoulder: the priors are left out, the skeleton keeps the clicks.
TEST(SegmentEstimate, ANonFiniteClickCovarianceLeavesTheStanceAlone) {
  const StereoCalibration rig = test::testRig();
  const ik::CalibrationJoints truth = ik::calibrationJointsOf(ik::defaultSkeleton(1.75));
  StanceClicker clicker(rig, 3);
  ClickedJoints j = clicker.arms(truth, true);
  for (int s = 0; s < 2; ++s) j.ankle[s] = clicker.at(*truth.ankle_W[s], true);
  j.shoulder[0].covariance(0, 0) = std::numeric_limits<double>::quiet_NaN();
  const SegmentEstimates e = estimateSegments(j, {});
  EXPECT_FALSE(e.trunk_over_feet);
  EXPECT_FALSE(e.shoulders_square);
  for (const Eigen::Vector3d& shift : e.shoulder_shift) EXPECT_EQ(shift, Eigen::Vector3d::Zero());
}

}  // namespace
}  // namespace reachlab::pipeline
