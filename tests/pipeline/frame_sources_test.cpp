// Frame sources on data written by the test: PNG folders, MJPG videos, and camera indices
// that do not exist on this machine (a reported state, never a crash or a hang).
#include <gtest/gtest.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

#include "reachlab/pipeline/sources/frame_source_spec.h"
#include "reachlab/pipeline/sources/image_decode.h"
#include "sources/camera_pair_source.h"
#include "sources/image_folder_source.h"
#include "sources/video_pair_source.h"
#include "support/mat_allocation_counter.h"
#include "support/test_paths.h"

namespace reachlab::pipeline {
namespace {

namespace fs = std::filesystem;

fs::path freshDir(const std::string& name) {
  const fs::path dir = test::processTempDir("sources") / name;
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

// Frame k of side s: a grey level that encodes both, so pairing and order can be checked.
cv::Mat codedImage(int k, int side, cv::Size size = {64, 48}) {
  cv::Mat image(size, CV_8UC3, cv::Scalar::all(20 + 10 * k + (side == 1 ? 5 : 0)));
  cv::putText(image, std::to_string(k), {4, 30}, cv::FONT_HERSHEY_SIMPLEX, 0.8, cv::Scalar(255, 255, 255));
  return image;
}

int codeOf(const cv::Mat& image) {  // the corner pixel's grey level
  return image.at<cv::Vec3b>(image.rows - 1, image.cols - 1)[0];
}

void writeFolder(const fs::path& dir, const std::string& prefix, int count, int side) {
  fs::create_directories(dir);
  // Written out of order: the source must sort by name.
  for (int k = count - 1; k >= 0; --k) {
    char name[64];
    std::snprintf(name, sizeof(name), "%s%03d.png", prefix.c_str(), k);
    ASSERT_TRUE(cv::imwrite((dir / name).string(), codedImage(k, side)));
  }
}

TEST(ImageFolderSource, PairsBySortedNameAndEndsThenRestarts) {
  const fs::path dir = freshDir("folders");
  writeFolder(dir / "L", "cam0_", 6, 0);
  writeFolder(dir / "R", "cam1_", 6, 1);
  std::unique_ptr<FrameSource> source =
      openFrameSource("images:" + (dir / "L").string() + "," + (dir / "R").string());
  EXPECT_NEAR(source->frameRate(), 30.0, 1e-12);
  for (int pass = 0; pass < 2; ++pass) {
    StereoFrame frame;
    for (int k = 0; k < 6; ++k) {
      const SourceStatus status = source->next(frame);
      ASSERT_EQ(status.state, SourceState::Ok) << status.message;
      EXPECT_EQ(frame.index, k);
      EXPECT_NEAR(frame.t_s, k / 30.0, 1e-12);
      EXPECT_EQ(frame.left.type(), CV_8UC3);
      EXPECT_EQ(codeOf(frame.left), 20 + 10 * k);
      EXPECT_EQ(codeOf(frame.right), 25 + 10 * k);
    }
    const cv::Mat kept = frame.left;
    const SourceStatus end = source->next(frame);
    EXPECT_EQ(end.state, SourceState::EndOfStream);
    EXPECT_FALSE(end.message.empty());
    EXPECT_EQ(codeOf(kept), 20 + 10 * 5);  // the last handed-on image is untouched
    ASSERT_EQ(source->restart().state, SourceState::Ok);
  }
}

TEST(ImageFolderSource, GlobsWorkAndBadImagesAreReportedWithTheirNames) {
  const fs::path dir = freshDir("globs");
  writeFolder(dir, "left_", 4, 0);
  writeFolder(dir, "right_", 4, 1);
  // Pair 1: unreadable right; pair 2: right of another size.
  std::ofstream((dir / "right_001.png").string()) << "not a png";
  ASSERT_TRUE(cv::imwrite((dir / "right_002.png").string(), codedImage(2, 1, {32, 24})));
  ImageFolderSource source((dir / "left_*.png").string(), (dir / "right_*.png").string(), 25.0);
  EXPECT_EQ(source.leftFiles().size(), 4u);
  StereoFrame frame;
  EXPECT_EQ(source.next(frame).state, SourceState::Ok);
  SourceStatus status = source.next(frame);
  EXPECT_EQ(status.state, SourceState::Error);
  EXPECT_NE(status.message.find("right_001.png"), std::string::npos) << status.message;
  status = source.next(frame);
  EXPECT_EQ(status.state, SourceState::Error);
  EXPECT_NE(status.message.find("right_002.png"), std::string::npos) << status.message;
  EXPECT_NE(status.message.find("32x24"), std::string::npos) << status.message;
  status = source.next(frame);  // the pair after a bad one is delivered
  ASSERT_EQ(status.state, SourceState::Ok) << status.message;
  EXPECT_EQ(frame.index, 3);
  EXPECT_NEAR(frame.t_s, 3 / 25.0, 1e-12);
}

// Plays `source` from its start with one reused frame, as the runner does: `warm_up` calls,
// then counts the cv::Mat buffers the next `counted` calls allocate, checking each frame's code.
long matsAfterWarmUp(FrameSource& source, int warm_up, int counted, int tolerance) {
  test::ScopedMatAllocationCounter mats;
  StereoFrame frame;
  long before = 0;
  for (int k = 0; k < warm_up + counted; ++k) {
    if (k == warm_up) before = mats.count();
    const SourceStatus status = source.next(frame);
    EXPECT_EQ(status.state, SourceState::Ok) << status.message;
    EXPECT_NEAR(codeOf(frame.left), 20 + 10 * k, tolerance) << "frame " << k;
    EXPECT_NEAR(codeOf(frame.right), 25 + 10 * k, tolerance) << "frame " << k;
  }
  return mats.count() - before;
}

// A consumer keeps frame k's images: frame k + 1 goes to new buffers, frame k's stay as they were.
void expectHeldImagesUntouched(FrameSource& source, int tolerance) {
  StereoFrame frame;
  ASSERT_EQ(source.next(frame).state, SourceState::Ok);
  const cv::Mat held_left = frame.left, held_right = frame.right;
  const cv::Mat copy = held_left.clone();
  ASSERT_EQ(source.next(frame).state, SourceState::Ok);
  EXPECT_NE(frame.left.data, held_left.data);
  EXPECT_NE(frame.right.data, held_right.data);
  EXPECT_EQ(cv::norm(held_left, copy, cv::NORM_INF), 0.0);
  EXPECT_NEAR(codeOf(held_left), 20, tolerance);
  EXPECT_NEAR(codeOf(frame.left), 30, tolerance);
}

TEST(DecodeImageInto, DecodesInPlaceAndTellsFailureFromAnUnchangedBuffer) {
  const cv::Mat original = codedImage(3, 1);
  std::vector<uchar> png;
  ASSERT_TRUE(cv::imencode(".png", original, png));
  cv::Mat image(original.size(), CV_8UC3, cv::Scalar::all(0));
  const uchar* buffer = image.data;
  {
    test::ScopedMatAllocationCounter mats;
    const long before = mats.count();
    ASSERT_TRUE(decodeImageInto(png, image));
    EXPECT_EQ(mats.count() - before, 0);
  }
  EXPECT_EQ(image.data, buffer);
  EXPECT_EQ(cv::norm(image, original, cv::NORM_INF), 0.0);
  // Not an image, and a PNG cut inside its header: OpenCV leaves the buffer as it was; false.
  const std::string text = "not an image";
  EXPECT_FALSE(decodeImageInto(std::vector<uchar>(text.begin(), text.end()), image));
  EXPECT_FALSE(decodeImageInto(std::vector<uchar>(png.begin(), png.begin() + 20), image));
  EXPECT_FALSE(decodeImageInto({}, image));
  // An image whose first and last bytes are the marks themselves still decodes.
  cv::Mat marked = original.clone();
  marked.at<cv::Vec3b>(0, 0)[0] = 0xA5;
  marked.at<cv::Vec3b>(marked.rows - 1, marked.cols - 1)[2] = 0x3C;
  ASSERT_TRUE(cv::imencode(".png", marked, png));
  ASSERT_TRUE(decodeImageInto(png, image));
  EXPECT_EQ(cv::norm(image, marked, cv::NORM_INF), 0.0);
  // A held buffer is never written: the decode goes elsewhere.
  const cv::Mat held = image;
  ASSERT_TRUE(cv::imencode(".png", original, png));
  ASSERT_TRUE(decodeImageInto(png, image));
  EXPECT_NE(image.data, held.data);
  EXPECT_EQ(cv::norm(held, marked, cv::NORM_INF), 0.0);
}

TEST(ImageFolderSource, DecodesIntoTheFramesBuffersWithoutAllocatingImages) {
  const fs::path dir = freshDir("folders_reuse");
  writeFolder(dir / "L", "l", 8, 0);
  writeFolder(dir / "R", "r", 8, 1);
  ImageFolderSource source((dir / "L").string(), (dir / "R").string());
  EXPECT_EQ(matsAfterWarmUp(source, 2, 6, 0), 0) << "image buffers allocated per frame";
  ASSERT_EQ(source.restart().state, SourceState::Ok);
  expectHeldImagesUntouched(source, 0);
}

void writeVideo(const fs::path& path, int frames, int side) {
  cv::VideoWriter writer(path.string(), cv::VideoWriter::fourcc('M', 'J', 'P', 'G'), 20.0, {64, 48});
  ASSERT_TRUE(writer.isOpened()) << path;
  for (int k = 0; k < frames; ++k) writer.write(codedImage(k, side));
}

TEST(VideoPairSource, DeliversBothFilesInStepUntilTheEndAndRestarts) {
  const fs::path dir = freshDir("video");
  writeVideo(dir / "left.avi", 8, 0);
  writeVideo(dir / "right.avi", 8, 1);
  std::unique_ptr<FrameSource> source =
      openFrameSource("video:" + (dir / "left.avi").string() + "," + (dir / "right.avi").string());
  EXPECT_NEAR(source->frameRate(), 20.0, 1e-6);
  for (int pass = 0; pass < 2; ++pass) {
    StereoFrame frame;
    for (int k = 0; k < 8; ++k) {
      const SourceStatus status = source->next(frame);
      ASSERT_EQ(status.state, SourceState::Ok) << status.message;
      EXPECT_EQ(frame.index, k);
      EXPECT_NEAR(frame.t_s, k / 20.0, 1e-9);
      EXPECT_EQ(frame.left.size(), cv::Size(64, 48));
      EXPECT_NEAR(codeOf(frame.left), 20 + 10 * k, 4);  // JPEG is lossy
      EXPECT_NEAR(codeOf(frame.right), 25 + 10 * k, 4);
    }
    EXPECT_EQ(source->next(frame).state, SourceState::EndOfStream);
    ASSERT_EQ(source->restart().state, SourceState::Ok);
  }
}

TEST(VideoPairSource, DecodesIntoTheFramesBuffersWithoutAllocatingImages) {
  const fs::path dir = freshDir("video_reuse");
  writeVideo(dir / "left.avi", 8, 0);
  writeVideo(dir / "right.avi", 8, 1);
  VideoPairSource source((dir / "left.avi").string(), (dir / "right.avi").string());
  EXPECT_EQ(matsAfterWarmUp(source, 2, 6, 4), 0) << "image buffers allocated per frame";
  ASSERT_EQ(source.restart().state, SourceState::Ok);
  expectHeldImagesUntouched(source, 4);
}

TEST(VideoPairSource, DifferentLengthsAreReported) {
  const fs::path dir = freshDir("video_lengths");
  writeVideo(dir / "left.avi", 5, 0);
  writeVideo(dir / "right.avi", 7, 1);
  VideoPairSource source((dir / "left.avi").string(), (dir / "right.avi").string());
  EXPECT_EQ(source.leftFrameCount(), 5);
  EXPECT_EQ(source.rightFrameCount(), 7);
  EXPECT_NE(source.lengthWarning().find("differ"), std::string::npos) << source.lengthWarning();
  StereoFrame frame;
  for (int k = 0; k < 5; ++k) ASSERT_EQ(source.next(frame).state, SourceState::Ok);
  const SourceStatus end = source.next(frame);
  EXPECT_EQ(end.state, SourceState::EndOfStream);
  EXPECT_NE(end.message.find("left.avi ended after 5 frames"), std::string::npos) << end.message;
  EXPECT_NE(end.message.find("7 frames"), std::string::npos) << end.message;
}

TEST(CameraPairSource, MissingDevicesAreDisconnectedWithTheDeviceNamedQuickly) {
  const auto start = std::chrono::steady_clock::now();
  std::unique_ptr<FrameSource> source = openFrameSource("camera:57,58");
  StereoFrame frame;
  SourceStatus status = source->next(frame);
  EXPECT_EQ(status.state, SourceState::Disconnected);
  EXPECT_NE(status.message.find("camera 57"), std::string::npos) << status.message;
  status = source->restart();
  EXPECT_EQ(status.state, SourceState::Disconnected);
  EXPECT_EQ(source->next(frame).state, SourceState::Disconnected);
  EXPECT_TRUE(frame.left.empty());
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(), 5.0);
}

TEST(CameraPairSource, PairingGrabsTheLaggingCameraAgain) {
  const double tol = 0.5 / 30.0;
  EXPECT_EQ(nearestTimestampStep(1.000, 1.010, tol), PairingStep::Pair);
  EXPECT_EQ(nearestTimestampStep(1.000, 1.040, tol), PairingStep::GrabLeftAgain);
  EXPECT_EQ(nearestTimestampStep(1.040, 1.000, tol), PairingStep::GrabRightAgain);
  // Simulated cameras at 30 fps, the right one 50 ms behind: after re-grabbing the right
  // one, the pair's skew is below half a period.
  double t_left = 0.100, t_right = 0.050;
  while (nearestTimestampStep(t_left, t_right, tol) == PairingStep::GrabRightAgain) t_right += 1.0 / 30.0;
  EXPECT_LE(std::abs(t_left - t_right), tol);
}

TEST(FrameSourceSpec, RegisteredKindsAreOpenedByName) {
  struct CountingSource : FrameSource {
    explicit CountingSource(std::string n) : name(std::move(n)) {}
    SourceStatus next(StereoFrame&) override { return {SourceState::EndOfStream, "empty"}; }
    SourceStatus restart() override { return {}; }
    std::string describe() const override { return "test: " + name; }
    std::string name;
  };
  registerFrameSourceKind(
      "testkind", [](const std::string& argument) { return std::make_unique<CountingSource>(argument); },
      "NAME  a test source");
  EXPECT_EQ(openFrameSource("testkind:abc")->describe(), "test: abc");
  bool listed = false;
  for (const std::string& usage : frameSourceUsages()) listed = listed || usage.rfind("testkind:", 0) == 0;
  EXPECT_TRUE(listed);
}

}  // namespace
}  // namespace reachlab::pipeline
