// Bad calibration files: each missing or malformed key gives a CalibrationError naming the
// file and the key.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "reachlab/pipeline/calibration/stereo_calibration.h"
#include "support/test_paths.h"

namespace reachlab::pipeline {
namespace {

std::string tempPath(const std::string& name) {
  return (test::processTempDir("calibration_badarg") / name).string();
}

StereoCalibration validRig() {
  StereoCalibration calib;
  calib.image_size = {640, 480};
  calib.M1 = calib.M2 = cv::Matx33d(600, 0, 320, 0, 600, 240, 0, 0, 1);
  calib.T = cv::Vec3d(-0.3, 0, 0);
  calib.updateEssentialAndFundamental();
  return calib;
}

// Saves a valid rig, then rewrites one key of the YAML text.
std::string fileWith(const std::string& name, const std::string& key, const std::string& replacement) {
  const std::string path = tempPath(name);
  saveStereoCalibration(validRig(), path);
  std::ifstream in(path);
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const std::size_t at = text.find("\n" + key + ":");
  EXPECT_NE(at, std::string::npos) << key;
  std::size_t end = text.find('\n', at + 1);
  // A matrix key spans the lines up to the next top-level key.
  while (end != std::string::npos && end + 1 < text.size() && text[end + 1] == ' ')
    end = text.find('\n', end + 1);
  text.replace(at + 1, (end == std::string::npos ? text.size() : end) - at - 1, replacement);
  std::ofstream(path) << text;
  return path;
}

void expectError(const std::string& path, const std::string& key, const std::string& what) {
  try {
    loadStereoCalibration(path);
    FAIL() << "loaded " << path << " although " << key << " is bad";
  } catch (const CalibrationError& e) {
    const std::string message = e.what();
    EXPECT_NE(message.find(path), std::string::npos) << message;
    EXPECT_NE(message.find("'" + key + "'"), std::string::npos) << message;
    EXPECT_NE(message.find(what), std::string::npos) << message;
  }
}

TEST(CalibrationFileBadArg, MissingFileNamesTheFile) {
  const std::string path = tempPath("does_not_exist.yml");
  try {
    loadStereoCalibration(path);
    FAIL();
  } catch (const CalibrationError& e) {
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos);
  }
}

TEST(CalibrationFileBadArg, NotYamlIsACalibrationError) {
  const std::string path = tempPath("garbage.yml");
  std::ofstream(path) << "%YAML:1.0\n---\nM1: [1, 2\n  :::\n";
  EXPECT_THROW(loadStereoCalibration(path), CalibrationError);
}

TEST(CalibrationFileBadArg, EachMissingKeyIsNamed) {
  for (const char* key : {"M1", "D1", "M2", "D2", "T", "image_width", "image_height"})
    expectError(fileWith(std::string("missing_") + key + ".yml", key, "unrelated_key: 1"), key, "missing");
}

TEST(CalibrationFileBadArg, MalformedValuesAreNamedWithWhatWasExpected) {
  expectError(fileWith("m1_shape.yml", "M1",
                       "M1: !!opencv-matrix\n   rows: 2\n   cols: 2\n   dt: d\n   data: [ 1., 0., 0., 1. ]"),
              "M1", "3x3");
  expectError(
      fileWith("m1_negative_f.yml", "M1",
               "M1: !!opencv-matrix\n   rows: 3\n   cols: 3\n   dt: d\n   data: [ -600., 0., 320., 0., "
               "600., 240., 0., 0., 1. ]"),
      "M1", "camera matrix");
  expectError(fileWith("d1_count.yml", "D1",
                       "D1: !!opencv-matrix\n   rows: 1\n   cols: 3\n   dt: d\n   data: [ 0., 0., 0. ]"),
              "D1", "4, 5, 8 or 12");
  expectError(fileWith("d2_not_matrix.yml", "D2", "D2: hello"), "D2", "matrix");
  expectError(fileWith("r_not_rotation.yml", "R",
                       "R: !!opencv-matrix\n   rows: 3\n   cols: 3\n   dt: d\n   data: [ 2., 0., 0., 0., 1., "
                       "0., 0., 0., 1. ]"),
              "R", "rotation");
  expectError(fileWith("t_zero.yml", "T",
                       "T: !!opencv-matrix\n   rows: 3\n   cols: 1\n   dt: d\n   data: [ 0., 0., 0. ]"),
              "T", "baseline");
  expectError(fileWith("t_shape.yml", "T",
                       "T: !!opencv-matrix\n   rows: 2\n   cols: 1\n   dt: d\n   data: [ 0.3, 0. ]"),
              "T", "3-vector");
  expectError(fileWith("width_text.yml", "image_width", "image_width: wide"), "image_width",
              "positive integer");
  expectError(fileWith("height_zero.yml", "image_height", "image_height: 0"), "image_height",
              "positive integer");
  expectError(fileWith("x_shape.yml", "X_WCl",
                       "X_WCl: !!opencv-matrix\n   rows: 3\n   cols: 3\n   dt: d\n   data: [ 1., 0., 0., 0., "
                       "1., 0., 0., 0., 1. ]"),
              "X_WCl", "4x4");
  expectError(fileWith("x_last_row.yml", "X_WCl",
                       "X_WCl: !!opencv-matrix\n   rows: 4\n   cols: 4\n   dt: d\n   data: [ 1., 0., 0., 0., "
                       "0., 1., 0., 0., "
                       "0., 0., 1., 0., 0., 0., 1., 1. ]"),
              "X_WCl", "[0 0 0 1]");
  expectError(fileWith("rms_negative.yml", "rms", "rms: -1."), "rms", "non-negative");
  expectError(
      fileWith(
          "m2_nan.yml", "M2",
          "M2: !!opencv-matrix\n   rows: 3\n   cols: 3\n   dt: d\n   data: [ .nan, 0., 320., 0., 600., 240., "
          "0., 0., 1. ]"),
      "M2", "non-finite");
}

TEST(CalibrationFileBadArg, SavingAnIncompleteRigIsRefused) {
  StereoCalibration no_size = validRig();
  no_size.image_size = {0, 0};
  EXPECT_THROW(saveStereoCalibration(no_size, tempPath("no_size.yml")), CalibrationError);
  StereoCalibration no_baseline = validRig();
  no_baseline.T = cv::Vec3d(0, 0, 0);
  EXPECT_THROW(saveStereoCalibration(no_baseline, tempPath("no_baseline.yml")), CalibrationError);
  StereoCalibration tilted = validRig();
  tilted.D1 = cv::Mat::zeros(1, 14, CV_64F);
  EXPECT_THROW(saveStereoCalibration(tilted, tempPath("tilted.yml")), CalibrationError);
  EXPECT_THROW(saveStereoCalibration(validRig(), "/nonexistent_dir_reachlab/calib.yml"), CalibrationError);
}

}  // namespace
}  // namespace reachlab::pipeline
