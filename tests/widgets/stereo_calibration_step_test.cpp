// The stereo calibration step on OpenCV's real chessboard pairs: captures count good pairs and
// refuse boardless ones with the reason, calibration runs off the GUI thread and reports RMS and
// the epipolar error; a bad file is named. The epipolar error function is checked on a known rig.
#include <gtest/gtest.h>

#include <QApplication>
#include <QDir>
#include <QTest>
#include <filesystem>
#include <opencv2/imgcodecs.hpp>
#include <random>

#include "reachlab/widgets/palette.h"
#include "stereo_calibration_step.h"
#include "support/test_paths.h"
#include "support/test_rig.h"

namespace reachlab::widgets {
namespace {

TEST(EpipolarError, IsZeroForExactCorrespondencesAndGrowsWithAVerticalOffset) {
  const auto calib = test::testRig(-0.1);
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> y(-0.5, 0.5), z(0.5, 1.8), x(-0.3, 0.3);
  std::vector<cv::Point2f> left, right, shifted;
  for (int i = 0; i < 50; ++i) {
    const Eigen::Vector3d p(x(rng), y(rng), z(rng));
    const cv::Point2d l = pipeline::projectLeft(calib, p), r = pipeline::projectRight(calib, p);
    left.emplace_back(l);
    right.emplace_back(r);
    shifted.emplace_back(cv::Point2f(r) + cv::Point2f(0.0f, 2.0f));
  }
  const EpipolarError exact = epipolarError(calib, left, right, 2.5);
  EXPECT_EQ(exact.points, 50);
  EXPECT_LT(exact.mean_px, 1e-3);
  EXPECT_LT(exact.mean_ray_gap_mm, 1e-3);
  const EpipolarError off = epipolarError(calib, left, shifted, 2.5);
  // Epipolar lines are horizontal for this rig: a 2 px vertical shift is ~2 px (distortion
  // stretches it a little), i.e. 2 * 2.5 / 520 m at 2.5 m.
  EXPECT_NEAR(off.mean_px, 2.0, 0.3);
  EXPECT_NEAR(off.mean_mm_at_distance, off.mean_px * 2.5 / 520.0 * 1e3, 1e-9);
  EXPECT_GT(off.mean_ray_gap_mm, 5.0);
  EXPECT_EQ(epipolarError(calib, left, {}, 2.5).points, 0);
}

TEST(CornerCoverage, CountsTheGridCellsHoldingACorner) {
  EXPECT_EQ(cornerCoverage({}, {640, 480}), 0.0);
  EXPECT_DOUBLE_EQ(cornerCoverage({{{1, 1}}}, {640, 480}), 1.0 / 48.0);
  EXPECT_DOUBLE_EQ(cornerCoverage({{{1, 1}, {2, 2}}, {{639, 479}}}, {640, 480}), 2.0 / 48.0);
}

std::vector<std::pair<std::string, std::string>> samplePairs() {
  std::vector<std::pair<std::string, std::string>> out;
  for (int i = 1; i <= 14; ++i) {
    const std::string n = (i < 10 ? "0" : "") + std::to_string(i);
    const std::string l = test::opencvSamplesDir() + "/left" + n + ".jpg";
    const std::string r = test::opencvSamplesDir() + "/right" + n + ".jpg";
    if (std::filesystem::exists(l) && std::filesystem::exists(r)) out.emplace_back(l, r);
  }
  return out;
}

TEST(StereoCalibrationStep, CapturesTheSamplePairsCalibratesOffTheGuiThreadAndShowsTheErrors) {
  const auto files = samplePairs();
  ASSERT_EQ(files.size(), 13u) << "opencv-doc sample images missing under " << test::opencvSamplesDir();
  applyDarkTheme(*qApp);
  StereoCalibrationStep step;
  step.resize(1400, 700);
  step.show();
  ASSERT_TRUE(QTest::qWaitForWindowExposed(&step));
  step.setBoard({{9, 6}, 0.025});
  step.setLiveDetection(false);  // every grab below is an explicit capture
  std::size_t next = 0;
  bool blank = true;  // the first grab is a pair without a board
  step.setFrameGrabber([&](cv::Mat& left, cv::Mat& right, QString& caption) {
    if (blank) {
      left = cv::Mat(480, 640, CV_8UC3, cv::Scalar(40, 40, 40));
      right = left.clone();
      caption = "empty room";
      return true;
    }
    if (next >= files.size()) {
      caption = "end of the sample pairs";
      return false;
    }
    left = cv::imread(files[next].first, cv::IMREAD_COLOR);
    right = cv::imread(files[next].second, cv::IMREAD_COLOR);
    caption = QString("sample pair %1").arg(next + 1);
    ++next;
    return true;
  });
  EXPECT_FALSE(step.capturePair());
  EXPECT_TRUE(step.statusText().contains("not found completely in the two images"))
      << step.statusText().toStdString();
  EXPECT_FALSE(step.startCalibration());
  EXPECT_TRUE(step.resultText().contains("at least 3 good pairs")) << step.resultText().toStdString();
  blank = false;
  int kept = 0;
  for (std::size_t i = 0; i < files.size(); ++i) kept += step.capturePair() ? 1 : 0;
  EXPECT_EQ(kept, step.goodPairs());
  EXPECT_GE(kept, 12) << "the board is visible in (nearly) every sample pair";
  EXPECT_GT(step.coverage(StereoSide::Left), 0.4);
  EXPECT_GT(step.coverage(StereoSide::Right), 0.4);
  EXPECT_TRUE(step.statusText().contains(QString("%1 good pairs").arg(kept)))
      << step.statusText().toStdString();
  EXPECT_FALSE(step.capturePair()) << "no frame left";
  EXPECT_TRUE(step.statusText().contains("end of the sample pairs"));

  ASSERT_TRUE(step.startCalibration());
  EXPECT_TRUE(step.calibrating());
  QApplication::processEvents();  // the window keeps handling events meanwhile
  step.waitForCalibration();
  ASSERT_TRUE(step.calibration()) << step.resultText().toStdString();
  const auto& c = *step.calibration();
  EXPECT_GT(c.rms_px, 0.0);
  EXPECT_LT(c.rms_px, 1.0);
  EXPECT_TRUE(step.resultText().contains("RMS reprojection error")) << step.resultText().toStdString();
  EXPECT_TRUE(step.resultText().contains("mm at 2.50 m")) << step.resultText().toStdString();
  const QByteArray dir = qgetenv("REACHLAB_SCREENSHOT_DIR");
  if (!dir.isEmpty()) step.grab().save(QDir(QString::fromUtf8(dir)).filePath("stereo_calibration_step.png"));

  // Save, load it back; a missing file is named.
  const QString path = QDir::temp().filePath("reachlab_stereo_step_test.yml");
  ASSERT_TRUE(step.saveFile(path)) << step.resultText().toStdString();
  StereoCalibrationStep other;
  ASSERT_TRUE(other.loadFile(path)) << other.resultText().toStdString();
  ASSERT_TRUE(other.calibration());
  EXPECT_NEAR(other.calibration()->baseline(), c.baseline(), 1e-9);
  EXPECT_FALSE(other.loadFile(path + ".missing"));
  EXPECT_TRUE(other.resultText().contains(".missing")) << other.resultText().toStdString();
}

}  // namespace
}  // namespace reachlab::widgets
