// The joints every ReachLab posture names, shared by both IK solvers, collision, sessions
// and the GUI, so that "the left elbow" means one index everywhere.
#pragma once

#include <array>
#include <cstddef>
#include <string_view>

namespace reachlab::ik {

// World frame W: right-handed, z up, x forward (subject toward the cameras), y to the
// subject's left, origin on the floor under the virtual foot joint. Metres, radians.
enum class Joint : int {
  Foot = 0,  // virtual foot joint, on the floor (paper Fig. 9)
  Back,      // start of the spine (lumbar), the "back" joint
  Thorax,    // thorax joint, between back and mid-shoulders
  Neck,      // base of the neck, the mid-point between the shoulders
  Head,      // head centre (what vision tracks)
  ShoulderLeft,
  ShoulderRight,
  ElbowLeft,
  ElbowRight,
  WristLeft,
  WristRight,
};
inline constexpr std::size_t kJointCount = 11;

enum class Side : int { Left = 0, Right = 1 };

constexpr std::size_t index(Joint joint) {
  return static_cast<std::size_t>(joint);
}
constexpr Joint shoulderOf(Side side) {
  return side == Side::Left ? Joint::ShoulderLeft : Joint::ShoulderRight;
}
constexpr Joint elbowOf(Side side) {
  return side == Side::Left ? Joint::ElbowLeft : Joint::ElbowRight;
}
constexpr Joint wristOf(Side side) {
  return side == Side::Left ? Joint::WristLeft : Joint::WristRight;
}

// Stable snake_case names used in files (sessions, JSON, CSV) and the UI.
constexpr std::string_view jointName(Joint joint) {
  constexpr std::array<std::string_view, kJointCount> names = {
      "foot",           "back",       "thorax",      "neck",       "head",       "shoulder_left",
      "shoulder_right", "elbow_left", "elbow_right", "wrist_left", "wrist_right"};
  return names[index(joint)];
}

}  // namespace reachlab::ik
