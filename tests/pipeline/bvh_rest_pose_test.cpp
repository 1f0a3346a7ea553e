// BVH files whose rest pose does not stand upright (joint orients baked into the channels, as
// Maya and MotionBuilder export them) play with the subject's real height, `units auto` never
// scales them from the lying rest pose, a map may give the height, and a skeleton with other
// joint names, other axes and a T-pose rest plays the same motion as the CMU original.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "reachlab/pipeline/performer/bvh.h"
#include "support/bvh_fixtures.h"
#include "support/test_paths.h"

namespace reachlab::pipeline {
namespace {

const std::filesystem::path kDir = test::processTempDir("bvh_rest_pose_test");

std::string written(const BvhClip& clip, const std::string& name) {
  std::filesystem::create_directories(kDir);
  const std::string path = (kDir / name).string();
  writeBvh(clip, path);
  return path;
}

// RMS distance between the bones of two motions over the clip (same performer height).
double rmsApart(const PerformerMotion& a, const PerformerMotion& b) {
  PerformerPose pa, pb;
  double sum = 0.0;
  int n = 0;
  for (double t = 0.0; t <= a.duration(); t += 0.1) {
    a.evaluate(t, pa);
    b.evaluate(t, pb);
    for (std::size_t k = 0; k < kBoneCount; ++k, ++n)
      sum += (pa.X_WB[k].translation() - pb.X_WB[k].translation()).squaredNorm();
  }
  return std::sqrt(sum / n);
}

TEST(BvhRestPose, BakedJointOrientsKeepTheWorldMotionButTheRestPoseLiesDown) {
  const BvhClip clip = readBvh(test::cmuClipPath("cmu_115_02.bvh"));
  const BvhClip baked = test::bakeJointOrients(clip, 3);
  std::vector<Eigen::Vector3d> p, q;
  for (int f : {0, 50, 200, 400}) {
    clip.positions(f, p);
    baked.positions(f, q);
    for (std::size_t j = 0; j < p.size(); ++j) ASSERT_LT((p[j] - q[j]).norm(), 1e-6) << clip.joints[j].name;
  }
  // The rest height along the up axis is no longer the subject's (26.39 units, README).
  EXPECT_GT(std::abs(restHeight(baked, cmuSkeletonMap()) - 26.39), 3.0);
}

TEST(BvhRestPose, ANotUprightRestPoseLoadsWithTheStandingHeightAndSaysSo) {
  const std::string original = test::cmuClipPath("cmu_115_02.bvh");
  const std::string baked = written(test::bakeJointOrients(readBvh(original), 3), "baked.bvh");
  const auto reference = loadBvhMotion(original, "", 1.75);
  EXPECT_TRUE(reference->restPoseUpright());
  EXPECT_EQ(reference->note().find("not upright"), std::string::npos) << reference->note();
  // Standing straight on the ankles' height: a little more than the rest pose's extent from the
  // toes of its splayed legs to the head top (26.39 units, README).
  EXPECT_GT(reference->standingHeightUnits(), 26.39);
  EXPECT_LT(reference->standingHeightUnits(), 1.1 * 26.39);

  // units auto: scaled from the clip's standing height, not the lying rest pose.
  const auto motion = loadBvhMotion(baked, "", 1.75);
  EXPECT_FALSE(motion->restPoseUpright());
  EXPECT_NE(motion->note().find("rest pose is not upright"), std::string::npos) << motion->note();
  EXPECT_NEAR(motion->metresPerUnit(), reference->metresPerUnit(), 0.03 * reference->metresPerUnit());
  EXPECT_LT(rmsApart(*motion, *reference), 0.01);

  // Given units: the height is the standing height times the units (the file of a
  // ~1.7 m person failed with "performer height must be between 1.0 m and 2.5 m, got 0.99").
  SkeletonMap map = cmuSkeletonMap();
  map.metres_per_unit = 1.75 / reference->standingHeightUnits();
  const std::string units_map = (kDir / "units.map").string();
  test::writeSkeletonMap(map, units_map);
  const auto in_units = loadBvhMotion(baked, units_map, 1.75);
  EXPECT_NEAR(in_units->subjectHeight(), 1.75, 0.03 * 1.75);

  // A height in the map is the height.
  map.metres_per_unit = 0.0;
  map.height = 1.68;
  const std::string height_map = (kDir / "height.map").string();
  test::writeSkeletonMap(map, height_map);
  const auto with_height = loadBvhMotion(baked, height_map, 1.75);
  EXPECT_DOUBLE_EQ(with_height->subjectHeight(), 1.68);
  EXPECT_NEAR(with_height->metresPerUnit(), 1.68 / 1.75 * reference->metresPerUnit(),
              0.03 * reference->metresPerUnit());
}

// Not CMU's names, Z up and facing -Y, a T-pose rest: the map carries it all.
TEST(BvhRestPose, ASkeletonWithOtherNamesAxesAndATPoseRestPlaysTheSameMotion) {
  const std::string original = test::cmuClipPath("cmu_115_02.bvh");
  const std::map<std::string, std::string> names = {{"Hips", "pelvis"},
                                                    {"LeftUpLeg", "thigh_l"},
                                                    {"RightUpLeg", "thigh_r"},
                                                    {"LeftLeg", "calf_l"},
                                                    {"RightLeg", "calf_r"},
                                                    {"LeftFoot", "foot_l"},
                                                    {"RightFoot", "foot_r"},
                                                    {"LeftToeBase", "ball_l"},
                                                    {"RightToeBase", "ball_r"},
                                                    {"Neck1", "neck_02"},
                                                    {"Head", "head"},
                                                    {"LeftArm", "upperarm_l"},
                                                    {"RightArm", "upperarm_r"},
                                                    {"LeftForeArm", "lowerarm_l"},
                                                    {"RightForeArm", "lowerarm_r"},
                                                    {"LeftHand", "hand_l"},
                                                    {"RightHand", "hand_r"},
                                                    {"LeftHandIndex1", "index_01_l"},
                                                    {"RightHandIndex1", "index_01_r"}};
  Eigen::Matrix3d z_up;  // old +y (up) -> +z, old +z (forward) -> -y
  z_up << 1, 0, 0, 0, 0, -1, 0, 1, 0;
  const BvhClip clip = test::changeAxes(test::renameJoints(readBvh(original), names), z_up);
  const std::string path = written(clip, "other_names.bvh");
  SkeletonMap map = cmuSkeletonMap();
  for (std::string& joint : map.joint) {
    const std::string first = joint.substr(0, joint.find('|'));
    const std::string end = first.size() > 4 && first.substr(first.size() - 4) == "_End" ? "_End" : "";
    const auto it = names.find(end.empty() ? first : first.substr(0, first.size() - 4));
    joint = it == names.end() ? first : it->second + end;
  }
  map.up = Eigen::Vector3d::UnitZ();
  map.forward = -Eigen::Vector3d::UnitY();
  const std::string map_path = (kDir / "other_names.map").string();
  test::writeSkeletonMap(map, map_path);

  // The rest pose is a T-pose: the wrists out at the shoulders' height.
  std::vector<Eigen::Vector3d> rest;
  clip.positions(-1, rest);
  const auto z = [&](const char* joint) { return rest[clip.find(joint)].z(); };
  EXPECT_NEAR(z("hand_l"), z("upperarm_l"), 1.0);  // file units (~6.6 cm)
  EXPECT_NEAR(z("hand_r"), z("upperarm_r"), 1.0);

  const auto motion = loadBvhMotion(path, map_path, 1.75);
  const auto reference = loadBvhMotion(original, "", 1.75);
  EXPECT_TRUE(motion->restPoseUpright());
  EXPECT_NEAR(motion->metresPerUnit(), reference->metresPerUnit(), 1e-9);
  EXPECT_LT(rmsApart(*motion, *reference), 1e-3);
  // Without the map the file names no CMU joint; the message says what to give.
  try {
    loadBvhMotion(path, "", 1.75);
    ADD_FAILURE() << "expected an error";
  } catch (const BvhError& e) {
    EXPECT_NE(std::string(e.what()).find("skeleton map"), std::string::npos) << e.what();
  }
}

TEST(BvhRestPose, AMapHeightOutsideAPersonsIsRefusedWithItsLine) {
  std::filesystem::create_directories(kDir);
  {
    std::ofstream bad(kDir / "bad_height.map");
    bad << "up +y\nheight 0.5\n";
  }
  try {
    readSkeletonMap((kDir / "bad_height.map").string());
    ADD_FAILURE() << "expected an error";
  } catch (const BvhError& e) {
    EXPECT_NE(std::string(e.what()).find("bad_height.map:2: 'height' must be"), std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace reachlab::pipeline
