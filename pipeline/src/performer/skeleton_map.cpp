// Skeleton maps: which BVH joint drives which performer point, the file's axes and units, and
// the clip's standing height.
#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "reachlab/pipeline/io/input_file.h"
#include "reachlab/pipeline/performer/bvh.h"

namespace reachlab::pipeline {
namespace {

using V = Eigen::Vector3d;

constexpr std::uint64_t kMaxMapBytes = std::uint64_t{1} << 20;  // a map is a few dozen lines

V parseAxis(const std::string& s, bool& ok) {
  ok = true;
  if (s == "+x" || s == "x") return V::UnitX();
  if (s == "-x") return -V::UnitX();
  if (s == "+y" || s == "y") return V::UnitY();
  if (s == "-y") return -V::UnitY();
  if (s == "+z" || s == "z") return V::UnitZ();
  if (s == "-z") return -V::UnitZ();
  ok = false;
  return V::Zero();
}

constexpr std::array<const char*, kRetargetPointCount> kPointNames = {
    "pelvis",     "hip_left",    "hip_right",  "knee_left",   "knee_right", "ankle_left",    "ankle_right",
    "toe_left",   "toe_right",   "neck",       "head",        "head_top",   "shoulder_left", "shoulder_right",
    "elbow_left", "elbow_right", "wrist_left", "wrist_right", "hand_left",  "hand_right"};

}  // namespace

const char* retargetPointName(RetargetPoint point) {
  return kPointNames[static_cast<std::size_t>(point)];
}

SkeletonMap cmuSkeletonMap() {
  SkeletonMap m;
  // Both CMU conversions in circulation: cgspeed's (LeftUpLeg, LeftArm, ...) and the older one
  // (LeftHip, LeftShoulder = the shoulder joint, ...). The first name found wins, so the order
  // matters where the conventions disagree (LeftShoulder is the clavicle in the first).
  const std::array<const char*, kRetargetPointCount> names = {"Hips",
                                                              "LeftUpLeg|LeftHip",
                                                              "RightUpLeg|RightHip",
                                                              "LeftLeg|LeftKnee",
                                                              "RightLeg|RightKnee",
                                                              "LeftFoot|LeftAnkle",
                                                              "RightFoot|RightAnkle",
                                                              "LeftToeBase|LeftToe",
                                                              "RightToeBase|RightToe",
                                                              "Neck1|Neck",
                                                              "Head",
                                                              "Head_End",
                                                              "LeftArm|LeftShoulder",
                                                              "RightArm|RightShoulder",
                                                              "LeftForeArm|LeftElbow",
                                                              "RightForeArm|RightElbow",
                                                              "LeftHand|LeftWrist",
                                                              "RightHand|RightWrist",
                                                              "LeftHandIndex1|LFingers",
                                                              "RightHandIndex1|RFingers"};
  for (std::size_t i = 0; i < kRetargetPointCount; ++i) m.joint[i] = names[i];
  return m;
}

SkeletonMap readSkeletonMap(const std::string& path) {
  if (const auto problem = inputFileProblem(path, kMaxMapBytes)) throw BvhError(path + ": " + *problem);
  std::ifstream in(path, std::ios::binary);
  if (!in) throw BvhError(path + ": cannot open the skeleton map");
  SkeletonMap map;
  map.joint.fill("");
  std::string line;
  int n = 0;
  auto fail = [&](const std::string& message) {
    throw BvhError(path + ":" + std::to_string(n) + ": " + message);
  };
  while (std::getline(in, line)) {
    ++n;
    if (const auto hash = line.find('#'); hash != std::string::npos) line.erase(hash);
    std::istringstream words(line);
    std::string key, value, extra;
    if (!(words >> key)) continue;
    if (!(words >> value)) fail("'" + key + "' needs a value");
    if (words >> extra) fail("unexpected '" + extra + "' after '" + key + " " + value + "'");
    if (key == "up" || key == "forward") {
      bool ok = false;
      const V axis = parseAxis(value, ok);
      if (!ok) fail("'" + key + "' must be one of +x -x +y -y +z -z, got '" + value + "'");
      (key == "up" ? map.up : map.forward) = axis;
    } else if (key == "units") {
      if (value == "auto") {
        map.metres_per_unit = 0.0;
      } else {
        char* end = nullptr;
        const double u = std::strtod(value.c_str(), &end);
        if (*end != '\0' || !(u > 0.0) || !std::isfinite(u))
          fail("'units' must be metres per file unit (a positive number) or 'auto', got '" + value + "'");
        map.metres_per_unit = u;
      }
    } else if (key == "height") {
      char* end = nullptr;
      const double h = std::strtod(value.c_str(), &end);
      if (*end != '\0' || !(h >= 1.0 && h <= 2.5))
        fail("'height' must be the subject's standing height in metres (1.0 to 2.5), got '" + value + "'");
      map.height = h;
    } else {
      const auto it = std::find(kPointNames.begin(), kPointNames.end(), key);
      if (it == kPointNames.end())
        fail("unknown key '" + key +
             "' (expected up, forward, units, height or a performer point such as wrist_left)");
      map.joint[static_cast<std::size_t>(it - kPointNames.begin())] = value;
    }
  }
  if (std::abs(map.up.dot(map.forward)) > 1e-9)
    throw BvhError(path + ": 'up' and 'forward' must be different axes");
  return map;
}

std::string skeletonMapBeside(const std::string& bvh_path) {
  namespace fs = std::filesystem;
  const fs::path bvh(bvh_path);
  std::error_code ec;
  for (const fs::path& candidate :
       {fs::path(bvh).replace_extension(".map"), bvh.parent_path() / "skeleton.map"})
    if (fs::is_regular_file(candidate, ec)) return candidate.string();
  return {};
}

double restHeight(const BvhClip& clip, const SkeletonMap& map) {
  std::vector<V> p;
  clip.positions(-1, p);
  double lo = 1e300, hi = -1e300;
  for (std::size_t j = 0; j < clip.joints.size(); ++j) {
    const double h = p[j].dot(map.up);
    lo = std::min(lo, h);
    if (clip.joints[j].end_site || static_cast<int>(j) == 0) hi = std::max(hi, h);
  }
  return hi - lo;
}

}  // namespace reachlab::pipeline
