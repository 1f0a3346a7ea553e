// Paths tests need: the source tree, the shared data folder (CMU BVH clips), OpenCV's samples.
#pragma once

#include <filesystem>
#include <string>
#include <system_error>
#include <vector>

#include <unistd.h>

namespace reachlab::test {

inline std::string sourceDir() {
  return REACHLAB_SOURCE_DIR;
}
inline std::string sharedDir() {
  return REACHLAB_SHARED_DIR;
}
inline std::string bvhDir() {
  return sharedDir() + "/data/bvh";
}
inline std::string opencvSamplesDir() {
  return "/usr/share/doc/opencv-doc/examples/data";
}

// A folder of the system's temp folder that only this test process writes, removed when the
// process ends: ctest runs every test as its own process, two at a time, and two tests that wrote
// the same file into one shared folder read each other's half-written files (BvhRestPose's CLI
// and window tests, in CI).
inline std::filesystem::path processTempDir(const std::string& tag) {
  // Only by the process that made them: a test's fork()ed child that calls exit() runs this too
  // (SessionReaderBadInput's children did, and removed their parent's files).
  struct RemovedAtExit {
    pid_t owner = ::getpid();
    std::vector<std::filesystem::path> dirs;
    ~RemovedAtExit() {
      if (::getpid() != owner) return;
      std::error_code ignored;  // a test's leftovers must not fail the process at exit
      for (const auto& dir : dirs) std::filesystem::remove_all(dir, ignored);
    }
  };
  static RemovedAtExit made;
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / ("reachlab_" + tag + "_" + std::to_string(::getpid()));
  if (std::filesystem::create_directories(dir)) made.dirs.push_back(dir);
  return dir;
}

}  // namespace reachlab::test
