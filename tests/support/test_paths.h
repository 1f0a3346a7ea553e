// Paths tests need: the source tree, the shared data folder (CMU BVH clips), OpenCV's samples.
#pragma once

#include <string>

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

}  // namespace reachlab::test
