// BVH reader/writer on the real CMU clips and on hand-made good and bad files; BVH clips
// retargeted onto the performer with plausible heights in metres.
#include "reachlab/pipeline/performer/bvh.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "reachlab/pipeline/performer/synthetic_source.h"
#include "support/bvh_fixtures.h"
#include "support/test_paths.h"

namespace reachlab::pipeline {
namespace {

std::string cmuClip(const std::string& name) {
  return test::cmuClipPath(name);
}

BvhClip parse(const std::string& text) {
  std::istringstream in(text);
  return parseBvh(in, "test.bvh");
}

std::string errorOf(const std::string& text) {
  try {
    parse(text);
  } catch (const BvhError& e) {
    return e.what();
  }
  return "no error";
}

const char* kTiny = R"(HIERARCHY
ROOT Hips
{
  OFFSET 0 0 0
  CHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation
  JOINT Chest
  {
    OFFSET 0 10 0
    CHANNELS 3 Xrotation Zrotation Yrotation
    End Site
    {
      OFFSET 0 5 0
    }
  }
}
MOTION
Frames: 2
Frame Time: 0.04
1 2 3 0 0 0 0 0 0
0 0 0 90 0 0 0 0 90
)";

TEST(Bvh, ReadsTheThreeCmuClips) {
  struct Expect {
    const char* file;
    int frames;
  };
  for (const Expect& e : {Expect{"cmu_12_01_walk.bvh", 524}, Expect{"cmu_131_03_start_hop_stop.bvh", 1102},
                          Expect{"cmu_115_02.bvh", 401}}) {
    const BvhClip clip = readBvh(cmuClip(e.file));
    EXPECT_EQ(clip.frame_count, e.frames) << e.file;
    EXPECT_NEAR(clip.frame_time, 1.0 / 120.0, 1e-6) << e.file;
    EXPECT_EQ(clip.joints.front().name, "Hips");
    EXPECT_EQ(clip.joints.front().channels.size(), 6u);
    EXPECT_EQ(static_cast<int>(clip.values.size()), clip.frame_count * clip.channel_count);
    // Two CMU conversions: cgspeed's names, and the older ones of subject 131's clip.
    const bool older = std::string(e.file).find("131") != std::string::npos;
    const std::vector<const char*> names =
        older ? std::vector<const char*>{"LeftHip",      "RightAnkle", "Neck",     "Head",
                                         "LeftShoulder", "RightElbow", "LeftWrist"}
              : std::vector<const char*>{"LeftUpLeg", "RightFoot",    "Neck1",   "Head",
                                         "LeftArm",   "RightForeArm", "LeftHand"};
    for (const char* name : names) EXPECT_GE(clip.find(name), 0) << e.file << " " << name;
    EXPECT_GE(clip.find("Head_End"), 0);
  }
  // The README's measured rest height of clip 115_02.
  EXPECT_NEAR(restHeight(readBvh(cmuClip("cmu_115_02.bvh")), cmuSkeletonMap()), 26.39, 0.05);
}

TEST(Bvh, CmuClipsPlayWithPlausibleJointHeightsInMetres) {
  for (const char* file : {"cmu_12_01_walk.bvh", "cmu_131_03_start_hop_stop.bvh", "cmu_115_02.bvh"}) {
    const auto motion = loadBvhMotion(cmuClip(file), "", 1.75);
    EXPECT_NEAR(motion->subjectHeight(), 1.75, 1e-12);
    EXPECT_GT(motion->metresPerUnit(), 0.060) << file;  // README: roughly 0.07 m per unit
    EXPECT_LT(motion->metresPerUnit(), 0.075) << file;
    EXPECT_NEAR(motion->nativeFrameRate(), 120.0, 0.01);
    const PerformerModel model = makePerformerModel(1.75);
    PerformerPose pose;
    double head_min = 1e9, head_max = -1e9, travel = 0.0;
    motion->evaluate(0.0, pose);
    const Eigen::Vector3d start = jointCentres(model, pose)[ik::index(ik::Joint::Back)];
    Eigen::Vector2d lo(1e9, 1e9), hi(-1e9, -1e9);
    double mean_hip_dy = 0.0;
    int samples = 0;
    for (double t = 0.0; t <= motion->duration(); t += 1.0 / 30.0) {
      motion->evaluate(t, pose);
      const auto p = jointCentres(model, pose);
      const double head = p[ik::index(ik::Joint::Head)].z();
      head_min = std::min(head_min, head);
      head_max = std::max(head_max, head);
      travel = std::max(travel, (p[ik::index(ik::Joint::Back)] - start).head<2>().norm());
      lo = lo.cwiseMin(p[ik::index(ik::Joint::Back)].head<2>());
      hi = hi.cwiseMax(p[ik::index(ik::Joint::Back)].head<2>());
      mean_hip_dy += (pose[Bone::ThighLeft].translation() - pose[Bone::ThighRight].translation()).y();
      ++samples;
      for (ik::Joint j : {ik::Joint::Back, ik::Joint::Neck, ik::Joint::WristLeft, ik::Joint::WristRight}) {
        ASSERT_GT(p[ik::index(j)].z(), 0.2) << file << " t=" << t;
        ASSERT_LT(p[ik::index(j)].z(), 2.3) << file << " t=" << t;
      }
      ASSERT_GT(pose[Bone::FootLeft].translation().z(), 0.02)
          << file << " t=" << t;  // the feet stay above the floor
      ASSERT_GT(pose[Bone::FootRight].translation().z(), 0.02) << file << " t=" << t;
    }
    // The hips' path is centred on the origin (the back joint, 13 cm above the hips, swings
    // further when bending) and the subject faces +x on average (left hip at +y).
    EXPECT_LT((0.5 * (lo + hi)).norm(), 0.15) << file;
    EXPECT_GT(mean_hip_dy / samples, 0.1) << file;
    EXPECT_GT(head_max, 1.45) << file;  // standing upright at some point
    EXPECT_LT(head_max, 2.05) << file;  // a hop, not a flight
    if (std::string(file) == "cmu_115_02.bvh") {
      EXPECT_LT(head_min, 1.3) << "bends over to pick up the box";
    }
    if (std::string(file) == "cmu_12_01_walk.bvh") {
      EXPECT_GT(travel, 1.5) << "walks";
    }
  }
}

TEST(Bvh, WriteThenReadRoundTripsTheCmuWalk) {
  const BvhClip clip = readBvh(cmuClip("cmu_12_01_walk.bvh"));
  std::stringstream buffer;
  writeBvh(clip, buffer);
  const BvhClip back = parseBvh(buffer, "round-trip");
  ASSERT_EQ(back.joints.size(), clip.joints.size());
  for (std::size_t j = 0; j < clip.joints.size(); ++j) {
    EXPECT_EQ(back.joints[j].name, clip.joints[j].name);
    EXPECT_EQ(back.joints[j].parent, clip.joints[j].parent);
    EXPECT_EQ(back.joints[j].channels, clip.joints[j].channels);
    EXPECT_LT((back.joints[j].offset - clip.joints[j].offset).norm(), 1e-9);
  }
  ASSERT_EQ(back.values.size(), clip.values.size());
  for (std::size_t i = 0; i < clip.values.size(); ++i) ASSERT_NEAR(back.values[i], clip.values[i], 1e-6);
  EXPECT_NEAR(back.frame_time, clip.frame_time, 1e-12);
}

TEST(Bvh, ChannelsInAnyOrderApplyInTheListedOrder) {
  const BvhClip clip = parse(kTiny);
  ASSERT_EQ(clip.joints.size(), 3u);
  EXPECT_EQ(clip.channel_count, 9);
  EXPECT_EQ(clip.joints[2].name, "Chest_End");
  std::vector<Eigen::Vector3d> p;
  clip.positions(0, p);
  EXPECT_LT((p[0] - Eigen::Vector3d(1, 2, 3)).norm(), 1e-12);  // root position channels
  EXPECT_LT((p[2] - Eigen::Vector3d(1, 17, 3)).norm(), 1e-12);
  clip.positions(1, p);
  // Root Zrotation 90: the chest (+y offset) turns to -x. Chest's Yrotation 90 does not move +y.
  EXPECT_LT((p[1] - Eigen::Vector3d(-10, 0, 0)).norm(), 1e-9);
  EXPECT_LT((p[2] - Eigen::Vector3d(-15, 0, 0)).norm(), 1e-9);
  // Rotation order matters: R = Rx * Rz for "Xrotation Zrotation" (listed order).
  const BvhClip ordered = parse(R"(HIERARCHY
ROOT A
{
  OFFSET 0 0 0
  CHANNELS 2 Xrotation Zrotation
  End Site
  {
    OFFSET 1 0 0
  }
}
MOTION
Frames: 1
Frame Time: 0.1
90 90
)");
  ordered.positions(0, p);
  // Rz(90) takes +x to +y, then Rx(90) takes +y to +z.
  EXPECT_LT((p[1] - Eigen::Vector3d(0, 0, 1)).norm(), 1e-9);
}

TEST(Bvh, MalformedFilesGiveLineNumberedErrors) {
  struct Bad {
    std::string text;
    std::string expected;  // a substring of the message, with the line number
  };
  std::string tiny = kTiny;
  auto replace = [&](const std::string& from, const std::string& to) {
    std::string t = tiny;
    t.replace(t.find(from), from.size(), to);
    return t;
  };
  const std::vector<Bad> cases = {
      {"", "test.bvh:1: empty file"},
      {replace("HIERARCHY", "HIERARCHIE"), "test.bvh:1: expected 'HIERARCHY'"},
      {replace("CHANNELS 3 Xrotation", "CHANNELS 3 Xrotatoin"), "test.bvh:9: unknown channel 'Xrotatoin'"},
      {replace("OFFSET 0 10 0", "OFFSET 0 ten 0"), "test.bvh:8: expected a number for OFFSET of Chest"},
      {replace("  JOINT Chest\n  {", "  JOINT Chest\n"), "test.bvh:8: expected '{'"},
      {replace("    End Site", "    Foo Site"), "test.bvh:10: expected JOINT, End Site or '}' in Chest"},
      {replace("1 2 3 0 0 0 0 0 0", "1 2 3 0 0 0 0 0"), "test.bvh:19: frame 0 has 8 values, expected 9"},
      {replace("0 0 0 90 0 0 0 0 90", "0 0 0 90 0 x 0 0 90"),
       "test.bvh:20: frame 1: expected a number within ±1e6, got 'x'"},
      {replace("Frames: 2", "Frames: 3"), "the file ends after 2 frames but Frames: (line 17) says 3"},
      {replace("Frame Time: 0.04", "Frame Time: 0"), "test.bvh:18: Frame Time: must be from 0.0001 to 1 s"},
      {replace("Frames: 2", "Frames: 1"), "test.bvh:20: data after the last of the 1 frames"},
      {replace("CHANNELS 6", "CHANNELS 7"), "test.bvh:5: CHANNELS count of Hips must be 0 to 6"},
      {tiny.substr(0, tiny.find("MOTION")), "expected 'MOTION'"},
  };
  for (const Bad& c : cases)
    EXPECT_NE(errorOf(c.text).find(c.expected), std::string::npos) << errorOf(c.text);
  // CRLF and lone CR line endings count lines the same way.
  std::string crlf;
  for (char ch : replace("1 2 3 0 0 0 0 0 0", "1 2 3 0 0 0 0 0"))
    crlf += ch == '\n' ? std::string("\r\n") : std::string(1, ch);
  EXPECT_NE(errorOf(crlf).find("test.bvh:19:"), std::string::npos) << errorOf(crlf);
  EXPECT_THROW(readBvh("/nonexistent/clip.bvh"), BvhError);
}

TEST(Bvh, ASkeletonMapPlaysARenamedClipInGivenUnits) {
  const std::filesystem::path dir = test::processTempDir("bvh_map_test");
  // A CMU clip rewritten with other joint names and played with explicit units: the mapping
  // file must recover the same motion, and the height must follow from the units.
  BvhClip clip = readBvh(cmuClip("cmu_115_02.bvh"));
  const SkeletonMap cmu = cmuSkeletonMap();
  for (BvhJoint& j : clip.joints) {
    if (j.name == "Hips") j.name = "pelvis_jnt";
    if (j.name == "LeftHand") j.name = "l_wrist";
  }
  const std::string bvh_path = (dir / "renamed.bvh").string();
  writeBvh(clip, bvh_path);
  const std::string map_path = (dir / "renamed.map").string();
  {
    std::ofstream map(map_path);
    map << "# renamed CMU skeleton\nup +y\nforward +z\nunits 0.0663\n";
    for (std::size_t i = 0; i < kRetargetPointCount; ++i) {
      std::string joint = cmu.joint[i].substr(0, cmu.joint[i].find('|'));
      if (joint == "Hips") joint = "pelvis_jnt";
      if (joint == "LeftHand") joint = "l_wrist";
      map << retargetPointName(static_cast<RetargetPoint>(i)) << ' ' << joint << "   # comment\n";
    }
  }
  const auto mapped = loadBvhMotion(bvh_path, map_path, 1.75);
  EXPECT_NEAR(mapped->subjectHeight(), mapped->standingHeightUnits() * 0.0663,
              1e-9);  // height from the units
  EXPECT_NEAR(mapped->subjectHeight(), 1.75, 0.15);
  const auto reference = loadBvhMotion(cmuClip("cmu_115_02.bvh"), "", mapped->subjectHeight());
  PerformerPose a, b;
  mapped->evaluate(1.5, a);
  reference->evaluate(1.5, b);
  for (std::size_t k = 0; k < kBoneCount; ++k)
    EXPECT_LT((a.X_WB[k].translation() - b.X_WB[k].translation()).norm(), 1e-3);
  // Without the map, the renamed file is rejected naming the missing joint.
  try {
    loadBvhMotion(bvh_path, "", 1.75);
    ADD_FAILURE() << "expected an error";
  } catch (const BvhError& e) {
    EXPECT_NE(std::string(e.what()).find("'Hips'"), std::string::npos) << e.what();
  }
  // A bad map line is reported with its number.
  {
    std::ofstream bad(dir / "bad.map");
    bad << "up +y\nforward +q\n";
  }
  try {
    readSkeletonMap((dir / "bad.map").string());
    ADD_FAILURE() << "expected an error";
  } catch (const BvhError& e) {
    EXPECT_NE(std::string(e.what()).find("bad.map:2: 'forward' must be one of"), std::string::npos)
        << e.what();
  }
  {
    std::ofstream bad(dir / "bad2.map");
    bad << "# ok\nwristt_left LeftHand\n";
  }
  EXPECT_THROW(readSkeletonMap((dir / "bad2.map").string()), BvhError);
  std::filesystem::remove_all(dir);
}

TEST(Bvh, SyntheticSourcePlaysABvhPathWithGroundTruth) {
  SyntheticSourceOptions o;
  o.motion = cmuClip("cmu_115_02.bvh");
  o.rig.image_size = {320, 240};
  o.seconds = 1.0;
  SyntheticSource source(o);
  StereoFrame frame;
  int frames = 0;
  while (source.next(frame).state == SourceState::Ok) {
    ++frames;
    ASSERT_TRUE(frame.truth);
    EXPECT_GT(frame.truth->p_W[ik::index(ik::Joint::Head)].z(), 1.0);
  }
  EXPECT_EQ(frames, 31);
  EXPECT_NE(source.describe().find("cmu_115_02"), std::string::npos);
}

}  // namespace
}  // namespace reachlab::pipeline
