// Stereo calibration on OpenCV's real chessboard pairs (Debian opencv-doc, 9x6 inner
// corners): our result equals a direct cv::stereoCalibrate on the same corners, and the
// file round-trips. Rig placement from a floor board on a synthetic rig.
#include "reachlab/pipeline/calibration/chessboard_calibration.h"

#include <gtest/gtest.h>

#include <cstdlib>
#include <ctime>
#include <filesystem>
#include <functional>
#include <opencv2/calib3d.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <random>

#include "reachlab/pipeline/performer/synthetic_source.h"
#include "support/test_paths.h"

namespace reachlab::pipeline {
namespace {

namespace fs = std::filesystem;

// leftNN.jpg / rightNN.jpg as installed; Debian may ship docs gzip-compressed, in which case
// they are decompressed into the test's temp folder.
std::string samplePath(const std::string& name) {
  const fs::path plain = fs::path(test::opencvSamplesDir()) / name;
  if (fs::exists(plain)) return plain.string();
  const fs::path gz = plain.string() + ".gz";
  if (!fs::exists(gz)) return {};
  const fs::path dir = test::processTempDir("opencv_samples");
  const fs::path out = dir / name;
  if (!fs::exists(out)) {
    const std::string command = "gzip -dc '" + gz.string() + "' > '" + out.string() + "'";
    if (std::system(command.c_str()) != 0) return {};
  }
  return out.string();
}

std::vector<StereoImagePair> openCvSamplePairs() {
  std::vector<StereoImagePair> pairs;
  for (int i = 1; i <= 14; ++i) {
    const std::string n = (i < 10 ? "0" : "") + std::to_string(i);
    const std::string l = samplePath("left" + n + ".jpg"), r = samplePath("right" + n + ".jpg");
    if (l.empty() || r.empty()) continue;  // the data set has no pair 10
    pairs.push_back({l, r, cv::imread(l, cv::IMREAD_COLOR), cv::imread(r, cv::IMREAD_COLOR)});
  }
  return pairs;
}

class OpenCvChessboards : public testing::Test {
 protected:
  void SetUp() override {
    pairs = openCvSamplePairs();
    ASSERT_EQ(pairs.size(), 13u) << "opencv-doc sample images missing under " << test::opencvSamplesDir();
    options.board = {{9, 6}, 0.025};
  }
  std::vector<StereoImagePair> pairs;
  StereoCalibrationOptions options;
};

TEST_F(OpenCvChessboards, RmsEqualsDirectStereoCalibrateOnTheSameCorners) {
  for (bool joint : {false, true}) {
    options.refine_intrinsics_jointly = joint;
    int progress_calls = 0;
    const StereoCalibrationReport report =
        calibrateStereoFromChessboards(pairs, options, [&](int done, int total) {
          ++progress_calls;
          EXPECT_EQ(done, progress_calls);
          EXPECT_EQ(total, 13);
        });
    EXPECT_EQ(progress_calls, 13);
    EXPECT_EQ(report.pairs_total, 13);
    EXPECT_EQ(report.pairs_used + static_cast<int>(report.skipped.size()), 13);
    ASSERT_GE(report.pairs_used, 10);

    // Independent detection with plain OpenCV calls, the sample's parameters.
    std::vector<std::vector<cv::Point2f>> left, right;
    std::vector<std::vector<cv::Point3f>> object;
    for (const StereoImagePair& pair : pairs) {
      std::vector<cv::Point2f> c[2];
      bool found = true;
      for (int k = 0; k < 2 && found; ++k) {
        cv::Mat gray;
        cv::cvtColor(k == 0 ? pair.left : pair.right, gray, cv::COLOR_BGR2GRAY);
        found = cv::findChessboardCorners(gray, {9, 6}, c[k],
                                          cv::CALIB_CB_ADAPTIVE_THRESH | cv::CALIB_CB_NORMALIZE_IMAGE);
        if (found)
          cv::cornerSubPix(gray, c[k], {11, 11}, {-1, -1},
                           {cv::TermCriteria::COUNT + cv::TermCriteria::EPS, 30, 0.01});
      }
      if (!found) continue;
      left.push_back(c[0]);
      right.push_back(c[1]);
      std::vector<cv::Point3f> board;
      for (int j = 0; j < 6; ++j)
        for (int i = 0; i < 9; ++i) board.emplace_back(i * 0.025f, j * 0.025f, 0.0f);
      object.push_back(board);
    }
    ASSERT_EQ(static_cast<int>(left.size()), report.pairs_used);
    for (std::size_t v = 0; v < left.size(); ++v)
      for (std::size_t p = 0; p < left[v].size(); ++p) {
        ASSERT_EQ(left[v][p], report.left_corners[v][p]);
        ASSERT_EQ(right[v][p], report.right_corners[v][p]);
      }

    cv::Mat M1, D1, M2, D2, R, T, E, F;
    std::vector<cv::Mat> rv, tv;
    const double rms1 = cv::calibrateCamera(object, left, {640, 480}, M1, D1, rv, tv, 0);
    const double rms2 = cv::calibrateCamera(object, right, {640, 480}, M2, D2, rv, tv, 0);
    const int flags = joint ? cv::CALIB_USE_INTRINSIC_GUESS : cv::CALIB_FIX_INTRINSIC;
    const double rms = cv::stereoCalibrate(object, left, right, M1, D1, M2, D2, {640, 480}, R, T, E, F, flags,
                                           {cv::TermCriteria::COUNT + cv::TermCriteria::EPS, 100, 1e-5});
    EXPECT_NEAR(report.left_rms_px, rms1, 1e-12);
    EXPECT_NEAR(report.right_rms_px, rms2, 1e-12);
    EXPECT_NEAR(report.calib.rms_px, rms, 1e-12);
    EXPECT_LT(report.calib.rms_px, 1.0);  // sub-pixel on real images
    EXPECT_NEAR(report.calib.baseline(), cv::norm(T), 1e-12);
    EXPECT_EQ(report.calib.image_size, cv::Size(640, 480));
    std::printf(
        "[ measured ] %s: pairs used %d/13, rms %.6f px (direct cv::stereoCalibrate %.6f px), "
        "per-camera rms %.6f / %.6f px, baseline %.6f m (square 0.025 m)\n",
        joint ? "joint refine" : "fixed intrinsics", report.pairs_used, report.calib.rms_px, rms,
        report.left_rms_px, report.right_rms_px, report.calib.baseline());
    for (const SkippedPair& s : report.skipped)
      std::printf("[ measured ] skipped %s: %s\n", s.left_name.c_str(), s.reason.c_str());
  }
}

TEST_F(OpenCvChessboards, CalibratedFileRoundTripsAndTriangulatesTheBoard) {
  const StereoCalibrationReport report = calibrateStereoFromChessboards(pairs, options);
  const std::string path = (test::processTempDir("opencv_calib") / "calib.yml").string();
  saveStereoCalibration(report.calib, path);
  const StereoCalibration loaded = loadStereoCalibration(path);
  EXPECT_EQ(loaded.image_size, report.calib.image_size);
  EXPECT_EQ(cv::norm(loaded.M1, report.calib.M1, cv::NORM_INF), 0.0);
  EXPECT_EQ(cv::norm(loaded.M2, report.calib.M2, cv::NORM_INF), 0.0);
  EXPECT_EQ(cv::norm(loaded.D1, report.calib.D1, cv::NORM_INF), 0.0);
  EXPECT_EQ(cv::norm(loaded.D2, report.calib.D2, cv::NORM_INF), 0.0);
  EXPECT_EQ(cv::norm(loaded.R, report.calib.R, cv::NORM_INF), 0.0);
  EXPECT_EQ(cv::norm(loaded.T, report.calib.T, cv::NORM_INF), 0.0);
  EXPECT_EQ(cv::norm(loaded.E, report.calib.E, cv::NORM_INF), 0.0);
  EXPECT_EQ(cv::norm(loaded.F, report.calib.F, cv::NORM_INF), 0.0);
  EXPECT_EQ(loaded.rms_px, report.calib.rms_px);

  // The loaded rig triangulates the detected corners of one pair into a flat board with the
  // right square size: adjacent corners 25 mm apart, within a millimetre on average.
  const auto& l = report.left_corners[0];
  const auto& r = report.right_corners[0];
  double worst = 0.0, sum = 0.0;
  int count = 0;
  for (int j = 0; j < 6; ++j)
    for (int i = 0; i + 1 < 9; ++i) {
      const Triangulation a = triangulate(loaded, l[j * 9 + i], r[j * 9 + i]);
      const Triangulation b = triangulate(loaded, l[j * 9 + i + 1], r[j * 9 + i + 1]);
      ASSERT_TRUE(a.valid && b.valid);
      const double error = std::abs((a.p_W - b.p_W).norm() - 0.025);
      worst = std::max(worst, error);
      sum += error;
      ++count;
    }
  // An 8 cm baseline: 0.3 px of disparity noise is ~1 mm of depth at this range.
  std::printf("[ measured ] adjacent-corner distance error: mean %.3f mm, worst %.3f mm\n", 1e3 * sum / count,
              1e3 * worst);
  EXPECT_LT(sum / count, 0.001);
  EXPECT_LT(worst, 0.005);
}

TEST_F(OpenCvChessboards, UnusablePairsAreSkippedWithTheirReason) {
  std::vector<StereoImagePair> input(pairs.begin(), pairs.begin() + 4);
  input.push_back({"blank_left.png", "right01.jpg", cv::Mat(480, 640, CV_8UC3, cv::Scalar(128, 128, 128)),
                   pairs[0].right});
  input.push_back(
      {"left01.jpg", "blank_right.png", pairs[0].left, cv::Mat(480, 640, CV_8UC3, cv::Scalar(0, 0, 0))});
  cv::Mat small;
  cv::resize(pairs[1].right, small, {320, 240});
  input.push_back({"left02.jpg", "small_right.jpg", pairs[1].left, small});
  const StereoCalibrationReport report = calibrateStereoFromChessboards(input, options);
  EXPECT_EQ(report.pairs_total, 7);
  EXPECT_EQ(report.pairs_used, 4);
  ASSERT_EQ(report.skipped.size(), 3u);
  EXPECT_EQ(report.skipped[0].left_name, "blank_left.png");
  EXPECT_EQ(report.skipped[0].reason, "board not found in the left image");
  EXPECT_EQ(report.skipped[1].right_name, "blank_right.png");
  EXPECT_EQ(report.skipped[1].reason, "board not found in the right image");
  EXPECT_NE(report.skipped[2].reason.find("320x240"), std::string::npos) << report.skipped[2].reason;
}

// The live preview finds the board the full detection finds (to within the sub-pixel refinement),
// and rejects a frame with no board at a small part of the full detection's cost: it runs on the
// GUI thread of the calibration window, where the full detection (seconds on a busy machine)
// made the window ignore clicks.
TEST_F(OpenCvChessboards, ThePreviewFindsTheBoardAndRejectsAFrameWithoutOneCheaply) {
  const auto full = detectChessboard(pairs[0].left, options.board.inner_corners);
  const auto preview = detectChessboardPreview(pairs[0].left, options.board.inner_corners);
  ASSERT_EQ(full.size(), 54u);
  ASSERT_EQ(preview.size(), full.size());
  for (std::size_t i = 0; i < full.size(); ++i) EXPECT_LT(cv::norm(full[i] - preview[i]), 1.5) << i;

  SyntheticSource source{SyntheticSourceOptions{}};
  StereoFrame frame;
  ASSERT_EQ(source.next(frame).state, SourceState::Ok);
  const auto cpu_s = [](const std::function<void()>& f) {
    const std::clock_t start = std::clock();
    f();
    return static_cast<double>(std::clock() - start) / CLOCKS_PER_SEC;
  };
  std::vector<cv::Point2f> none_full, none_preview;
  const double full_s = cpu_s([&] { none_full = detectChessboard(frame.left, options.board.inner_corners); });
  const double preview_s =
      cpu_s([&] { none_preview = detectChessboardPreview(frame.left, options.board.inner_corners); });
  EXPECT_TRUE(none_full.empty());
  EXPECT_TRUE(none_preview.empty());
  std::printf("no board: full detection %.1f ms CPU, preview %.1f ms CPU\n", full_s * 1e3, preview_s * 1e3);
  EXPECT_LT(preview_s * 10.0, full_s);
}

// A rig 2.5 m from the origin, 1.6 m high, pitched 35 degrees down at the floor; a 9x6 board
// lies on the floor with a known placement. Recovering X_WCl from its projected corners
// (exact, then with 0.2 px noise) gives the rig back.
TEST(FloorBoard, RecoversTheRigPlacementFromAFloorBoard) {
  StereoCalibration calib;
  calib.image_size = {640, 480};
  calib.M1 = calib.M2 = cv::Matx33d(600, 0, 320, 0, 600, 240, 0, 0, 1);
  calib.D1 = (cv::Mat_<double>(1, 5) << -0.12, 0.05, 0.001, -0.0005, 0.0);
  calib.T = cv::Vec3d(-0.4, 0, 0);
  Eigen::Matrix3d R_WC;  // camera x = world y, y = world -z, z = world -x (looking back along -x)
  R_WC << 0, 0, -1, 1, 0, 0, 0, -1, 0;
  ASSERT_NEAR(R_WC.determinant(), 1.0, 1e-12);
  const double pitch = 35.0 * M_PI / 180.0;
  calib.X_WCl.linear() = R_WC * Eigen::AngleAxisd(-pitch, Eigen::Vector3d::UnitX()).toRotationMatrix();
  calib.X_WCl.translation() = Eigen::Vector3d(2.5, 0.2, 1.6);
  const ChessboardSpec board{{9, 6}, 0.04};
  Eigen::Isometry3d X_WF = Eigen::Isometry3d::Identity();
  X_WF.linear() = Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  X_WF.translation() = Eigen::Vector3d(0.2, 0.05, 0.0);
  for (bool flipped_detection : {false, true}) {
    for (double noise_px : {0.0, 0.2}) {
      std::mt19937 rng(3);
      std::normal_distribution<double> noise(0.0, noise_px > 0 ? noise_px : 1e-12);
      std::vector<cv::Point2f> corners;
      for (const cv::Point3f& p : chessboardObjectPoints(board)) {
        // Board-frame points: y along the columns; flipped detection starts at the other end of
        // each row, so its frame's z points into the floor.
        const Eigen::Vector3d p_F =
            flipped_detection
                ? Eigen::Vector3d((board.inner_corners.width - 1) * board.square_m - p.x, p.y, 0)
                : Eigen::Vector3d(p.x, -p.y, 0);
        const cv::Point2d px = projectLeft(calib, X_WF * p_F);
        corners.emplace_back(static_cast<float>(px.x + noise(rng)), static_cast<float>(px.y + noise(rng)));
      }
      Eigen::Isometry3d X_WCl;
      ASSERT_TRUE(rigToWorldFromFloorCorners(calib, corners, board, X_WF, X_WCl));
      // With the flipped order the floor frame's origin is the other end of the first row;
      // compare camera centres and the world's up direction, which do not depend on it.
      const double position_error = (X_WCl.translation() - calib.X_WCl.translation()).norm();
      const Eigen::Vector3d up_true = calib.X_WCl.linear().transpose() * Eigen::Vector3d::UnitZ();
      const Eigen::Vector3d up = X_WCl.linear().transpose() * Eigen::Vector3d::UnitZ();
      EXPECT_GT(X_WCl.translation().z(), 1.5);
      if (!flipped_detection) {
        EXPECT_LT(position_error, noise_px > 0 ? 0.01 : 1e-4) << "noise " << noise_px;
        EXPECT_LT(std::acos(std::min(1.0, up.dot(up_true))), noise_px > 0 ? 0.005 : 1e-5);
      } else {
        EXPECT_NEAR(X_WCl.translation().z(), 1.6, noise_px > 0 ? 0.01 : 1e-4);
        EXPECT_LT(std::acos(std::min(1.0, up.dot(up_true))), noise_px > 0 ? 0.005 : 1e-5);
      }
    }
  }
}

}  // namespace
}  // namespace reachlab::pipeline
