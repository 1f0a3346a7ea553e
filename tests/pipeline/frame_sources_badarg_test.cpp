// Bad source specs and file sets: FrameSourceError with a message naming the problem.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <opencv2/imgcodecs.hpp>

#include "reachlab/pipeline/sources/frame_source_spec.h"
#include "sources/image_folder_source.h"
#include "sources/video_pair_source.h"
#include "support/test_paths.h"

namespace reachlab::pipeline {
namespace {

void expectSpecError(const std::string& spec, const std::string& fragment) {
  try {
    openFrameSource(spec);
    FAIL() << "opened '" << spec << "'";
  } catch (const FrameSourceError& e) {
    EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos) << spec << " -> " << e.what();
  }
}

TEST(FrameSourceSpecBadArg, MalformedSpecsNameTheProblem) {
  expectSpecError("", "KIND:ARGUMENTS");
  expectSpecError("video", "KIND:ARGUMENTS");
  expectSpecError(":a,b", "KIND:ARGUMENTS");
  expectSpecError("tape:a,b", "unknown source kind 'tape'");
  expectSpecError("video:only_one.avi", "two parts");
  expectSpecError("video:a,b,c", "two parts");
  expectSpecError("images:,R", "left part");
  expectSpecError("images:L,", "right part");
  expectSpecError("camera:0", "two parts");
  expectSpecError("camera:x,1", "'x'");
  expectSpecError("camera:0,-1", "'-1'");
  expectSpecError("camera:2,2", "same device");
  expectSpecError("video:/nonexistent/l.avi,/nonexistent/r.avi", "/nonexistent/l.avi");
  expectSpecError("images:/nonexistent/L,/nonexistent/R", "/nonexistent/L");
}

TEST(FrameSourceSpecBadArg, UnknownKindListsTheKnownOnes) {
  expectSpecError("synthx:box", "camera, images");
}

TEST(ImageFolderSourceBadArg, DifferentCountsNameTheFirstUnpairedFile) {
  const std::filesystem::path dir = test::processTempDir("sources_badarg");
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir / "L");
  std::filesystem::create_directories(dir / "R");
  const cv::Mat image(8, 8, CV_8UC3, cv::Scalar::all(0));
  for (const char* name : {"a.png", "b.png", "c.png"}) cv::imwrite((dir / "L" / name).string(), image);
  for (const char* name : {"a.png", "b.png"}) cv::imwrite((dir / "R" / name).string(), image);
  try {
    ImageFolderSource source((dir / "L").string(), (dir / "R").string());
    FAIL();
  } catch (const FrameSourceError& e) {
    const std::string message = e.what();
    EXPECT_NE(message.find("3 left images"), std::string::npos) << message;
    EXPECT_NE(message.find("2 right images"), std::string::npos) << message;
    EXPECT_NE(message.find("c.png"), std::string::npos) << message;
  }
}

TEST(VideoPairSourceBadArg, AFileThatIsNotVideoIsNamed) {
  const std::filesystem::path dir = test::processTempDir("sources_badarg_video");
  std::filesystem::create_directories(dir);
  std::ofstream((dir / "left.avi").string()) << "not a video";
  std::ofstream((dir / "right.avi").string()) << "not a video either";
  try {
    VideoPairSource source((dir / "left.avi").string(), (dir / "right.avi").string());
    FAIL();
  } catch (const FrameSourceError& e) {
    EXPECT_NE(std::string(e.what()).find("left.avi"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace reachlab::pipeline
