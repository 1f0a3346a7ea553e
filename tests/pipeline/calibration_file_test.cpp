// Calibration files: our one-file YAML round-trips exactly over random rigs, and the pair of
// files OpenCV's stereo_calib sample writes (intrinsics.yml + extrinsics.yml) loads.
#include <gtest/gtest.h>

#include <filesystem>
#include <opencv2/calib3d.hpp>
#include <random>

#include "reachlab/pipeline/calibration/stereo_calibration.h"
#include "support/test_paths.h"

namespace reachlab::pipeline {
namespace {

std::string tempPath(const std::string& name) {
  return (test::processTempDir("calibration_file") / name).string();
}

cv::Mat randomDistortion(std::mt19937& rng, int count) {
  std::uniform_real_distribution<double> small(-0.05, 0.05);
  cv::Mat D(1, count, CV_64F);
  for (int i = 0; i < count; ++i) D.at<double>(i) = small(rng);
  return D;
}

Eigen::Isometry3d randomPose(std::mt19937& rng) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() =
      Eigen::Quaterniond(Eigen::Vector4d(u(rng), u(rng), u(rng), u(rng)).normalized()).toRotationMatrix();
  X.translation() = Eigen::Vector3d(u(rng), u(rng), 1.0 + u(rng));
  return X;
}

StereoCalibration randomRig(std::mt19937& rng, int distortion_count) {
  std::uniform_real_distribution<double> f(400, 900), c(-30, 30), t(-0.05, 0.05);
  StereoCalibration calib;
  calib.image_size = {640, 480};
  calib.M1 = cv::Matx33d(f(rng), 0, 320 + c(rng), 0, f(rng), 240 + c(rng), 0, 0, 1);
  calib.M2 = cv::Matx33d(f(rng), 0, 320 + c(rng), 0, f(rng), 240 + c(rng), 0, 0, 1);
  calib.D1 = randomDistortion(rng, distortion_count);
  calib.D2 = randomDistortion(rng, distortion_count);
  const Eigen::Matrix3d R = (Eigen::AngleAxisd(t(rng), Eigen::Vector3d::UnitX()) *
                             Eigen::AngleAxisd(t(rng), Eigen::Vector3d::UnitY()) *
                             Eigen::AngleAxisd(t(rng), Eigen::Vector3d::UnitZ()))
                                .toRotationMatrix();
  for (int r = 0; r < 3; ++r)
    for (int k = 0; k < 3; ++k) calib.R(r, k) = R(r, k);
  calib.T = cv::Vec3d(-0.3 + t(rng), t(rng), t(rng));
  calib.updateEssentialAndFundamental();
  calib.X_WCl = randomPose(rng);
  calib.rms_px = 0.1 + std::abs(t(rng));
  return calib;
}

void expectSameRig(const StereoCalibration& a, const StereoCalibration& b, double tol) {
  EXPECT_EQ(a.image_size, b.image_size);
  EXPECT_LE(cv::norm(a.M1, b.M1, cv::NORM_INF), tol);
  EXPECT_LE(cv::norm(a.M2, b.M2, cv::NORM_INF), tol);
  ASSERT_EQ(a.D1.total(), b.D1.total());
  ASSERT_EQ(a.D2.total(), b.D2.total());
  EXPECT_LE(cv::norm(a.D1.reshape(1, 1), b.D1.reshape(1, 1), cv::NORM_INF), tol);
  EXPECT_LE(cv::norm(a.D2.reshape(1, 1), b.D2.reshape(1, 1), cv::NORM_INF), tol);
  EXPECT_LE(cv::norm(a.R, b.R, cv::NORM_INF), tol);
  EXPECT_LE(cv::norm(a.T, b.T, cv::NORM_INF), tol);
  EXPECT_LE(cv::norm(a.E, b.E, cv::NORM_INF), tol * std::max(1.0, cv::norm(a.E, cv::NORM_INF)));
  EXPECT_LE(cv::norm(a.F, b.F, cv::NORM_INF), tol * std::max(1.0, cv::norm(a.F, cv::NORM_INF)));
  EXPECT_LE((a.X_WCl.matrix() - b.X_WCl.matrix()).cwiseAbs().maxCoeff(), tol);
  EXPECT_NEAR(a.rms_px, b.rms_px, tol);
}

TEST(CalibrationFile, OneFileRoundTripsExactlyOverRandomRigs) {
  std::mt19937 rng(2024);
  for (int i = 0; i < 40; ++i) {
    const int counts[] = {4, 5, 8, 12};
    const StereoCalibration calib = randomRig(rng, counts[i % 4]);
    const std::string path = tempPath("round_trip_" + std::to_string(i) + (i % 5 == 4 ? ".xml" : ".yml"));
    saveStereoCalibration(calib, path);
    const StereoCalibration loaded = loadStereoCalibration(path);
    expectSameRig(calib, loaded, 0.0);  // %.16e text is an exact double round trip
  }
}

TEST(CalibrationFile, FileUsesOpenCvSampleKeyNames) {
  std::mt19937 rng(5);
  const StereoCalibration calib = randomRig(rng, 5);
  const std::string path = tempPath("keys.yml");
  saveStereoCalibration(calib, path);
  cv::FileStorage fs(path, cv::FileStorage::READ);
  ASSERT_TRUE(fs.isOpened());
  for (const char* key : {"M1", "D1", "M2", "D2", "R", "T", "E", "F", "R1", "R2", "P1", "P2", "Q", "X_WCl"}) {
    cv::Mat m;
    fs[key] >> m;
    EXPECT_FALSE(m.empty()) << key;
  }
  EXPECT_EQ(static_cast<int>(fs["image_width"]), 640);
  EXPECT_EQ(static_cast<int>(fs["image_height"]), 480);
  EXPECT_DOUBLE_EQ(static_cast<double>(fs["rms"]), calib.rms_px);
  cv::Mat X;
  fs["X_WCl"] >> X;
  EXPECT_EQ(X.rows, 4);
  EXPECT_EQ(X.cols, 4);
}

// Writes the two files exactly the way samples/cpp/stereo_calib.cpp does (cv::Mat values,
// its rational 8-coefficient model, no image size, no E/F).
void writeLikeOpenCvSample(const StereoCalibration& calib, const std::string& intrinsics,
                           const std::string& extrinsics) {
  cv::FileStorage fs(intrinsics, cv::FileStorage::WRITE);
  fs << "M1" << cv::Mat(calib.M1) << "D1" << calib.D1 << "M2" << cv::Mat(calib.M2) << "D2" << calib.D2;
  fs.release();
  cv::Mat R1, R2, P1, P2, Q;
  cv::stereoRectify(calib.M1, calib.D1, calib.M2, calib.D2, calib.image_size, calib.R, calib.T, R1, R2, P1,
                    P2, Q, cv::CALIB_ZERO_DISPARITY, 1, calib.image_size);
  fs.open(extrinsics, cv::FileStorage::WRITE);
  fs << "R" << cv::Mat(calib.R) << "T" << cv::Mat(calib.T) << "R1" << R1 << "R2" << R2 << "P1" << P1 << "P2"
     << P2 << "Q" << Q;
  fs.release();
}

TEST(CalibrationFile, OpenCvSamplePairLoadsWithDerivedEssentialAndFundamental) {
  std::mt19937 rng(77);
  StereoCalibration calib = randomRig(rng, 8);
  const std::string intrinsics = tempPath("intrinsics.yml"), extrinsics = tempPath("extrinsics.yml");
  writeLikeOpenCvSample(calib, intrinsics, extrinsics);
  const StereoCalibration loaded = loadStereoCalibration(intrinsics, extrinsics);
  EXPECT_EQ(loaded.image_size, cv::Size(0, 0));  // the sample does not store it
  EXPECT_TRUE(loaded.X_WCl.isApprox(Eigen::Isometry3d::Identity()));
  EXPECT_EQ(loaded.rms_px, 0.0);
  calib.image_size = {0, 0};
  calib.X_WCl = Eigen::Isometry3d::Identity();
  calib.rms_px = 0.0;
  expectSameRig(calib, loaded, 1e-12);

  // The one-file loader recognises half a pair and says what to do.
  try {
    loadStereoCalibration(intrinsics);
    FAIL() << "intrinsics alone must not load";
  } catch (const CalibrationError& e) {
    EXPECT_NE(std::string(e.what()).find("intrinsics.yml"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("'R'"), std::string::npos) << e.what();
  }
}

// Our projection must agree with cv::projectPoints for every distortion model we load,
// including the sample's rational model.
TEST(CalibrationFile, ProjectionMatchesOpenCvForEveryLoadableDistortionModel) {
  std::mt19937 rng(9);
  std::uniform_real_distribution<double> xy(-0.5, 0.5), z(0.8, 3.0);
  for (int count : {4, 5, 8, 12}) {
    const StereoCalibration calib = randomRig(rng, count);
    for (int i = 0; i < 200; ++i) {
      const Eigen::Vector3d p_W = calib.X_WCl * Eigen::Vector3d(xy(rng), xy(rng), z(rng));
      const Eigen::Vector3d p_C = calib.X_WCl.inverse() * p_W;
      std::vector<cv::Point3d> object{{p_C.x(), p_C.y(), p_C.z()}};
      std::vector<cv::Point2d> image;
      cv::projectPoints(object, cv::Vec3d(0, 0, 0), cv::Vec3d(0, 0, 0), calib.M1, calib.D1, image);
      const cv::Point2d ours = projectLeft(calib, p_W);
      EXPECT_NEAR(ours.x, image[0].x, 1e-7) << "coefficients " << count;
      EXPECT_NEAR(ours.y, image[0].y, 1e-7) << "coefficients " << count;
    }
  }
}

}  // namespace
}  // namespace reachlab::pipeline
