// The readers' limits against crafted input (issue 20): deep nesting, huge counts and sizes,
// absurd values, and paths that are not regular files. Each must end quickly with the reader's
// own error naming the problem, before anything large is allocated or recursed into.
#include <gtest/gtest.h>
#include <sys/stat.h>

#include <filesystem>
#include <fstream>
#include <opencv2/imgcodecs.hpp>
#include <sstream>
#include <utility>

#include "reachlab/pipeline/calibration/stereo_calibration.h"
#include "reachlab/pipeline/io/input_file.h"
#include "reachlab/pipeline/performer/bvh.h"
#include "reachlab/pipeline/scene/scene_file.h"
#include "reachlab/pipeline/settings/solver_settings_json.h"
#include "reachlab/pipeline/sources/image_decode.h"
#include "support/test_paths.h"

namespace reachlab::pipeline {
namespace {

std::string tempPath(const std::string& name) {
  return (test::processTempDir("reader_limits") / name).string();
}

std::string write(const std::string& name, const std::string& text) {
  const std::string path = tempPath(name);
  std::ofstream(path, std::ios::binary) << text;
  return path;
}

std::string fifo(const std::string& name) {
  const std::string path = tempPath(name);
  std::filesystem::remove(path);
  EXPECT_EQ(mkfifo(path.c_str(), 0600), 0);
  return path;
}

template <typename Error, typename F>
std::string errorOf(F&& f) {
  try {
    f();
  } catch (const Error& e) {
    return e.what();
  } catch (const std::exception& e) {
    return std::string("unexpected exception: ") + e.what();
  }
  return "no error";
}

const char* kBvhHead =
    "HIERARCHY\nROOT Hips\n{\nOFFSET 0 0 0\nCHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation "
    "Yrotation\nEnd Site\n{\nOFFSET 0 10 0\n}\n}\nMOTION\n";

std::string bvhError(const std::string& text) {
  std::istringstream in(text);
  return errorOf<BvhError>([&] { parseBvh(in, "crafted.bvh"); });
}

TEST(ReaderLimits, BvhNestedTooDeepIsRefusedWithoutRecursing) {
  std::string text = "HIERARCHY\nROOT Hips\n{\nOFFSET 0 0 0\nCHANNELS 0\n";
  for (int i = 0; i < 100000; ++i) text += "JOINT j\n{\nOFFSET 0 1 0\nCHANNELS 0\n";
  text += std::string(100001, '}') + "\nMOTION\nFrames: 1\nFrame Time: 0.03\n\n";
  EXPECT_NE(bvhError(text).find("nested more than 100 deep"), std::string::npos) << bvhError(text);
}

TEST(ReaderLimits, BvhFrameCountsAndTimesAreBounded) {
  const std::string one = "0 0 0 0 0 0\n";
  EXPECT_NE(bvhError(std::string(kBvhHead) + "Frames: 1e9\nFrame Time: 0.03\n" + one)
                .find("crafted.bvh:12: Frames:"),
            std::string::npos);
  // Overstated but in range: an error naming the short file, not a huge reservation.
  EXPECT_NE(
      bvhError(std::string(kBvhHead) + "Frames: 1000000\nFrame Time: 0.03\n" + one).find("ends after 1"),
      std::string::npos);
  for (const char* time : {"1e300", "1e-300", "2"})
    EXPECT_NE(
        bvhError(std::string(kBvhHead) + "Frames: 1\nFrame Time: " + time + "\n" + one).find("Frame Time"),
        std::string::npos)
        << time;
}

TEST(ReaderLimits, BvhAbsurdValuesAreRefused) {
  const std::string message =
      bvhError(std::string(kBvhHead) + "Frames: 1\nFrame Time: 0.03\n1e300 0 0 0 0 0\n");
  EXPECT_NE(message.find("crafted.bvh:14: frame 0: expected a number within"), std::string::npos) << message;
  const std::string offset = bvhError(
      "HIERARCHY\nROOT Hips\n{\nOFFSET 1e7 0 0\nCHANNELS 0\n}\nMOTION\nFrames: 1\nFrame Time: 0.03\n\n");
  EXPECT_NE(offset.find("OFFSET of Hips is 1e7"), std::string::npos) << offset;
}

TEST(ReaderLimits, SkeletonMapSendingEveryPointToOneJointIsRefused) {
  std::istringstream in(std::string(kBvhHead) + "Frames: 1\nFrame Time: 0.03\n0 0 0 0 0 0\n");
  const BvhClip clip = parseBvh(in, "one_joint.bvh");
  SkeletonMap map = cmuSkeletonMap();
  map.joint.fill("Hips");
  const std::string message = errorOf<BvhError>([&] { BvhMotion(clip, map, 1.75, "clip"); });
  EXPECT_NE(message.find("sends both 'pelvis' and 'hip_left' to joint 'Hips'"), std::string::npos) << message;
}

TEST(ReaderLimits, PathsThatAreNotRegularFilesAreNamed) {
  const std::string dir = tempPath("a_folder.bvh");
  std::filesystem::create_directories(dir);
  EXPECT_NE(errorOf<BvhError>([&] { readBvh(dir); }).find("is a directory"), std::string::npos);
  const std::string pipe = fifo("pipe.bvh");
  EXPECT_NE(errorOf<BvhError>([&] { readBvh(pipe); }).find("is a FIFO"), std::string::npos);
  EXPECT_NE(errorOf<BvhError>([&] { readSkeletonMap(pipe); }).find("is a FIFO"), std::string::npos);
  EXPECT_NE(errorOf<SceneError>([&] { readSceneFile(pipe); }).find("is a FIFO"), std::string::npos);
  EXPECT_NE(errorOf<CalibrationError>([&] { loadStereoCalibration(pipe); }).find("is a FIFO"),
            std::string::npos);
  EXPECT_NE(errorOf<CalibrationError>([&] { loadStereoCalibration(dir); }).find("is a directory"),
            std::string::npos);
  EXPECT_NE(
      errorOf<std::runtime_error>([&] { readInputFile(tempPath("missing.txt"), 100); }).find("no such file"),
      std::string::npos);
  EXPECT_NE(errorOf<std::runtime_error>([&] {
              readInputFile(write("big.txt", std::string(200, 'x')), 100);
            }).find("more than the 100"),
            std::string::npos);
}

TEST(ReaderLimits, SceneNestingAndCountsAreBounded) {
  const std::string nested = R"({"reachlab_scene": 1, "name": "s", "obstacles": )" +
                             std::string(100000, '[') + std::string(100000, ']') + "}";
  EXPECT_NE(errorOf<SceneError>([&] { parseScene(nested, "deep.json", ""); }).find("nested deeper than 32"),
            std::string::npos);
  // A deep value where an object is expected is described by its size, never dumped.
  const std::string wrong = R"({"reachlab_scene": 1, "name": "s", "obstacles": [)" + std::string(30, '[') +
                            std::string(30, ']') + "]}";
  EXPECT_NE(
      errorOf<SceneError>([&] { parseScene(wrong, "wrong.json", ""); }).find("got an array of 1 elements"),
      std::string::npos);
  std::string targets = R"({"reachlab_scene": 1, "name": "s", "obstacles": [], "targets": [)";
  for (int i = 0; i < 1001; ++i)
    targets +=
        std::string(i ? "," : "") + R"({"name": "t)" + std::to_string(i) + R"(", "position": [0.5, 0, 1]})";
  targets += "]}";
  EXPECT_NE(errorOf<SceneError>([&] { parseScene(targets, "targets.json", ""); }).find("at most 1000"),
            std::string::npos);
}

TEST(ReaderLimits, MeshInOtherUnitsNamesTheLikelyUnit) {
  // A 200 mm box written in millimetres, loaded without a scale: 200 m across.
  const std::string box =
      write("box_mm.obj", "v 0 0 0\nv 200 0 0\nv 200 200 0\nv 0 200 200\nf 1 2 3\nf 1 3 4\n");
  const std::string message = errorOf<SceneError>([&] { readMeshFile(box); });
  EXPECT_NE(message.find("200 m across"), std::string::npos) << message;
  EXPECT_NE(message.find("probably in millimetres: set the obstacle's \"scale\": 0.001"), std::string::npos)
      << message;
  EXPECT_EQ(readMeshFile(box, 0.001).triangles.size(), 2u);
  // Metres read as millimetres: 0.2 mm across.
  const std::string small = write("box_m.obj", "v 0 0 0\nv 0.2 0 0\nv 0.2 0.2 0\nf 1 2 3\n");
  EXPECT_NE(errorOf<SceneError>([&] { readMeshFile(small, 0.001); }).find("probably in metres"),
            std::string::npos);
  const std::string pipe = fifo("pipe.obj");
  EXPECT_NE(errorOf<SceneError>([&] { readMeshFile(pipe); }).find("is a FIFO"), std::string::npos);
}

TEST(ReaderLimits, CalibrationImageSizeAndNestingAreBounded) {
  StereoCalibration rig;
  rig.image_size = {640, 480};
  rig.M1 = rig.M2 = cv::Matx33d(600, 0, 320, 0, 600, 240, 0, 0, 1);
  rig.T = cv::Vec3d(-0.3, 0, 0);
  rig.updateEssentialAndFundamental();
  const std::string path = tempPath("rig.yml");
  saveStereoCalibration(rig, path);
  std::ifstream in(path);
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  std::string wide = text;
  wide.replace(wide.find("image_width: 640"), 16, "image_width: 2000000000");
  EXPECT_NE(errorOf<CalibrationError>([&] {
              loadStereoCalibration(write("wide.yml", wide));
            }).find("at most 16384 (pixels)"),
            std::string::npos);
  // Found by fuzz_calibration: OpenCV allocated a matrix's declared size (48 GB) before reading it.
  std::string huge = text;
  const std::size_t m1 = huge.find("rows: 3", huge.find("M1:"));
  huge.replace(m1, 7, "rows: 100000");
  EXPECT_NE(errorOf<CalibrationError>([&] {
              loadStereoCalibration(write("huge.yml", huge));
            }).find("declares a matrix larger than 16x16"),
            std::string::npos);
  // Found by fuzz_calibration: OpenCV 4.6's YAML reader never returned on an indented top level
  // followed by a line at column 0 and a sequence entry (minimised to 18 and 19 bytes); refused
  // before OpenCV reads the file.
  for (const char* hang :
       {"%YAML:1.0\n a: 0\n--\n-", "%YAML:1.0\n a: 0\n---\n-", "%YAML:1.0\n---\n a: 0\n-x\n-"})
    EXPECT_NE(errorOf<CalibrationError>([&] {
                loadStereoCalibration(write("hang.yml", hang));
              }).find(": the top-level keys must start at the beginning of the line"),
              std::string::npos)
        << hang;
  // Found by fuzz_calibration: lines no calibration file has, on which OpenCV's YAML reader never
  // returned ("---\xfb:2\n:---", minimised to 21 bytes); refused by line number.
  EXPECT_NE(errorOf<CalibrationError>([&] {
              loadStereoCalibration(write("junk.yml", "%YAML:1.\n---\xfb:2\n:---\n"));
            }).find("line 2: not a line of a calibration file"),
            std::string::npos);
  EXPECT_NE(errorOf<CalibrationError>([&] {
              loadStereoCalibration(write("block.yml", "%YAML:1.0\n---\nimage_width: 640\n- 1\n"));
            }).find("line 4: not a line of a calibration file"),
            std::string::npos);
  // An XML calibration whose comment closes on a line of its own is not refused for it.
  EXPECT_EQ(errorOf<CalibrationError>([&] {
              loadStereoCalibration(write("comment.xml",
                                          "<?xml version=\"1.0\"?>\n<opencv_storage>\n<!-- a\n--> "
                                          "\n<image_width>640</image_width>\n</opencv_storage>\n"));
            }).find("top-level keys must start"),
            std::string::npos);
  // Found by fuzz_calibration again: a size that is not a whole number ("cols: cols: 4") was read
  // by OpenCV as an arbitrary int, 48 GB asked for.
  std::string garbled = text;
  const std::size_t m2 = garbled.find("cols: 3", garbled.find("M2:"));
  garbled.replace(m2, 7, "cols:    cols: 4");
  EXPECT_NE(errorOf<CalibrationError>([&] {
              loadStereoCalibration(write("garbled.yml", garbled));
            }).find("rows and cols must be whole numbers"),
            std::string::npos);
  const std::string flow = text + "deep: " + std::string(100000, '[') + std::string(100000, ']') + "\n";
  EXPECT_NE(errorOf<CalibrationError>([&] {
              loadStereoCalibration(write("flow.yml", flow));
            }).find("nested deeper than 16"),
            std::string::npos);
  std::string block = text + "deep:\n";
  for (int i = 0; i < 100; ++i) block += std::string(2 * static_cast<std::size_t>(i), ' ') + "- \n";
  EXPECT_NE(errorOf<CalibrationError>([&] {
              loadStereoCalibration(write("block.yml", block));
            }).find("nested deeper than 16"),
            std::string::npos);
}

// Found by fuzz_calibration: a document whose top level is not a map made OpenCV's key lookup
// throw cv::Exception past the reader (std::terminate in the fuzzer, exit 1 in the CLI).
TEST(ReaderLimits, CalibrationWhoseTopLevelIsNotAMapIsRefused) {
  // A list or a bare scalar is refused line by line before OpenCV reads it (no calibration file
  // has such lines); the top-level check stays for what passes that. Either way the user reads
  // the file's name and why it is not a calibration.
  const std::pair<const char*, const char*> cases[] = {
      {"%YAML:1.0\n---\n- 1\n- 2\n", "line 3: not a line of a calibration file"},
      {"%YAML:1.0\n---\njust a string\n", "line 3: not a line of a calibration file"},
      // Found by fuzz_calibration (minimised): OpenCV's YAML parser threw std::length_error; its
      // indented top level is refused before OpenCV reads it now.
      {"%YAML:1.\n o:4\n :", "the top-level keys must start at the beginning of the line"},
      // Found by fuzz_calibration in CI: a second document that is a list, its lines taken for a
      // matrix's numbers after the '[' in a string; OpenCV's lookup asserted on it.
      {"%YAML:1.0\na: \"[\"\n...\n---\n- 7\n", "line 5: not a line of a calibration file"},
      // Found by fuzz_calibration seeded with that case: OpenCV never returned on it with "--"
      // and "-  7" after the string's '[' (a comment's '[' did the same).
      {"%YAML:1.0\na: \"[\"\n...\n--\n-  7\n", "line 4: not a line of a calibration file"},
      {"%YAML:1.0\na: 1 # [\n...\n--\n-  7\n", "line 4: not a line of a calibration file"}};
  for (const auto& [text, expected] : cases) {
    const std::string path = write("not_a_map.yml", text);
    const std::string error = errorOf<CalibrationError>([&] { loadStereoCalibration(path); });
    EXPECT_NE(error.find(path), std::string::npos) << error;
    EXPECT_NE(error.find(expected), std::string::npos) << text << " -> " << error;
  }
}

TEST(ReaderLimits, PikStepBudgetsAreBounded) {
  for (const char* field : {"steps", "cold_start_steps"}) {
    const std::string json = std::string(R"({")") + field + R"(": 2147483647, "tolerance": 0})";
    EXPECT_NE(errorOf<SettingsError>([&] { pikSettingsFromJson(json); }).find(field), std::string::npos);
  }
  const std::string deep = std::string(100000, '[') + std::string(100000, ']');
  EXPECT_NE(errorOf<SettingsError>([&] { pikSettingsFromJson(deep); }).find("nested deeper"),
            std::string::npos);
}

TEST(ReaderLimits, EncodedImageSizesAreReadFromTheHeader) {
  const cv::Mat image(37, 53, CV_8UC3, cv::Scalar(10, 200, 30));
  for (const char* ext : {".png", ".jpg"}) {
    std::vector<uchar> bytes;
    ASSERT_TRUE(cv::imencode(ext, image, bytes));
    const auto size = encodedImageSize(bytes);
    ASSERT_TRUE(size.has_value()) << ext;
    EXPECT_EQ(*size, cv::Size(53, 37)) << ext;
    bytes.resize(10);
    EXPECT_FALSE(encodedImageSize(bytes).has_value()) << ext;
  }
  EXPECT_FALSE(encodedImageSize({'n', 'o', 't', ' ', 'a', 'n', ' ', 'i', 'm', 'a', 'g', 'e'}).has_value());
}

}  // namespace
}  // namespace reachlab::pipeline
