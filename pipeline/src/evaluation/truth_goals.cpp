#include "truth_goals.h"

#include <cmath>

namespace reachlab::pipeline {
namespace {

constexpr std::array<ik::Joint, 2> kAnkle = {ik::Joint::AnkleLeft, ik::Joint::AnkleRight};
// A true ankle this far above its first-frame height is a lifted foot (metres).
constexpr double kPlantedHeight = 0.01;

}  // namespace

ik::EffectorGoals goalsFromTruth(const ik::ReferenceJoints& truth,
                                 const std::array<double, 2>& first_ankle_z) {
  ik::EffectorGoals goals;
  goals.head_W = truth.p_W[ik::index(ik::Joint::Head)];
  goals.wrist_left_W = truth.p_W[ik::index(ik::Joint::WristLeft)];
  goals.wrist_right_W = truth.p_W[ik::index(ik::Joint::WristRight)];
  goals.cog_W = truth.com_W;
  for (int side = 0; side < 2; ++side) {
    ik::FootGoal foot;
    foot.ankle_W = truth.p_W[ik::index(kAnkle[side])];
    foot.planted = std::abs(foot.ankle_W.z() - first_ankle_z[side]) < kPlantedHeight;
    (side == 0 ? goals.foot_left : goals.foot_right) = foot;
  }
  return goals;
}

std::array<double, 2> ankleHeights(const ik::ReferenceJoints& truth) {
  return {truth.p_W[ik::index(kAnkle[0])].z(), truth.p_W[ik::index(kAnkle[1])].z()};
}

}  // namespace reachlab::pipeline
