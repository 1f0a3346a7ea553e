#include "reachlab/pipeline/performer/performer_model.h"

#include "reachlab/pipeline/performer/performer_motion.h"

#include <cmath>
#include <stdexcept>
#include <string>

namespace reachlab::pipeline {
namespace {

// Proportions of ik::defaultSkeleton (fractions of the height), extended to the lower body and
// hands with Drillis & Contini's table.
constexpr double kBackHeight = 0.575;
constexpr double kMidShoulderHeight = 0.818;
constexpr double kHeadCentreHeight = 0.936;
constexpr double kHeadJointHeight = 0.868;
constexpr double kUpperArm = 0.186;
constexpr double kForearm = 0.146;
constexpr double kHand = 0.108;
constexpr double kHipHeight = 0.500;
constexpr double kHipHalfWidth = 0.0514;
constexpr double kKneeHeight = 0.285;
constexpr double kAnkleHeight = 0.039;
constexpr double kArmAbduction = 0.08;  // radians, as ik::defaultSkeleton: hands clear the thighs

double shoulderHalfWidth(double h) {
  return 0.259 * h / 2.0 - 0.03;  // biacromial breadth minus joint inset (ik::defaultSkeleton)
}

BodyShape shape(Bone bone, Material material, const Eigen::Vector3d& a, const Eigen::Vector3d& semi_a,
                const Eigen::Vector3d& b, const Eigen::Vector3d& semi_b) {
  BodyShape s;
  s.bone = bone;
  s.material = material;
  s.centre_a_B = a;
  s.semi_a = semi_a;
  s.centre_b_B = b;
  s.semi_b = semi_b;
  return s;
}

BodyShape capsule(Bone bone, Material material, const Eigen::Vector3d& a, double ra, const Eigen::Vector3d& b,
                  double rb) {
  return shape(bone, material, a, Eigen::Vector3d::Constant(ra), b, Eigen::Vector3d::Constant(rb));
}

using V = Eigen::Vector3d;

// The joints' rest positions in the world: standing upright at the origin, arms hanging.
void placeRestJoints(PerformerModel& m, double h) {
  auto& o = m.rest_origin_W;
  const double sw = shoulderHalfWidth(h);
  o[index(Bone::Pelvis)] = V(0, 0, kBackHeight * h);
  o[index(Bone::Abdomen)] = o[index(Bone::Pelvis)];
  o[index(Bone::Chest)] = V(0, 0, (kBackHeight + 0.5 * (kMidShoulderHeight - kBackHeight)) * h);
  o[index(Bone::Neck)] = V(0, 0, kMidShoulderHeight * h);
  o[index(Bone::Head)] = V(0, 0, kHeadJointHeight * h);
  for (int s = 0; s < 2; ++s) {
    const double sign = s == 0 ? 1.0 : -1.0;
    const V arm_dir(0.0, sign * std::sin(kArmAbduction), -std::cos(kArmAbduction));
    const V shoulder(0, sign * sw, kMidShoulderHeight * h);
    o[index(Bone::ClavicleLeft) + s] = o[index(Bone::Neck)];
    o[index(Bone::UpperArmLeft) + s] = shoulder;
    o[index(Bone::ForearmLeft) + s] = shoulder + kUpperArm * h * arm_dir;
    o[index(Bone::HandLeft) + s] = shoulder + (kUpperArm + kForearm) * h * arm_dir;
    o[index(Bone::ThighLeft) + s] = V(0, sign * kHipHalfWidth * h, kHipHeight * h);
    o[index(Bone::ShankLeft) + s] = V(0, sign * kHipHalfWidth * h, kKneeHeight * h);
    o[index(Bone::FootLeft) + s] = V(0, sign * kHipHalfWidth * h, kAnkleHeight * h);
  }
}

// Each bone's parent and its joint's offset in the parent's frame.
void linkParents(PerformerModel& m) {
  const auto& o = m.rest_origin_W;
  const std::array<Bone, kBoneCount> parents = {
      Bone::Pelvis,        Bone::Pelvis,      Bone::Abdomen,      Bone::Chest,         Bone::Neck,
      Bone::Chest,         Bone::Chest,       Bone::ClavicleLeft, Bone::ClavicleRight, Bone::UpperArmLeft,
      Bone::UpperArmRight, Bone::ForearmLeft, Bone::ForearmRight, Bone::Pelvis,        Bone::Pelvis,
      Bone::ThighLeft,     Bone::ThighRight,  Bone::ShankLeft,    Bone::ShankRight};
  for (std::size_t b = 0; b < kBoneCount; ++b) {
    m.parent[b] = b == 0 ? -1 : static_cast<int>(index(parents[b]));
    m.offset_P[b] = b == 0 ? o[b] : V(o[b] - o[m.parent[b]]);
  }
}

// Bone tips: the child joint, or the distal end for hands, head and feet.
void placeBoneTips(PerformerModel& m, double h) {
  const auto& o = m.rest_origin_W;
  auto tip = [&](Bone bone, Bone child) { m.tip_B[index(bone)] = o[index(child)] - o[index(bone)]; };
  m.tip_B[index(Bone::Pelvis)] = V(0, 0, (kHipHeight - kBackHeight) * h);
  tip(Bone::Abdomen, Bone::Chest);
  tip(Bone::Chest, Bone::Neck);
  tip(Bone::Neck, Bone::Head);
  m.tip_B[index(Bone::Head)] = V(0, 0, (1.0 - kHeadJointHeight) * h);
  for (int s = 0; s < 2; ++s) {
    const double sign = s == 0 ? 1.0 : -1.0;
    const V arm_dir(0.0, sign * std::sin(kArmAbduction), -std::cos(kArmAbduction));
    tip(static_cast<Bone>(index(Bone::ClavicleLeft) + s), static_cast<Bone>(index(Bone::UpperArmLeft) + s));
    tip(static_cast<Bone>(index(Bone::UpperArmLeft) + s), static_cast<Bone>(index(Bone::ForearmLeft) + s));
    tip(static_cast<Bone>(index(Bone::ForearmLeft) + s), static_cast<Bone>(index(Bone::HandLeft) + s));
    m.tip_B[index(Bone::HandLeft) + s] = kHand * h * arm_dir;
    tip(static_cast<Bone>(index(Bone::ThighLeft) + s), static_cast<Bone>(index(Bone::ShankLeft) + s));
    tip(static_cast<Bone>(index(Bone::ShankLeft) + s), static_cast<Bone>(index(Bone::FootLeft) + s));
    m.tip_B[index(Bone::FootLeft) + s] = V(0.105 * h, 0, -0.018 * h);
  }
  m.head_centre_B = V(0, 0, (kHeadCentreHeight - kHeadJointHeight) * h);
  m.hand_centre_B = 0.475 * m.tip_B[index(Bone::HandLeft)];
}

// Winter's segment mass fractions; head and neck together on the head.
void assignMasses(PerformerModel& m, double h) {
  auto mass = [&](Bone bone, double fraction, const V& com) {
    m.mass_fraction[index(bone)] = fraction;
    m.com_B[index(bone)] = com;
  };
  mass(Bone::Pelvis, 0.142, V(0, 0, -0.05 * h));
  mass(Bone::Abdomen, 0.139, 0.5 * m.tip_B[index(Bone::Abdomen)]);
  mass(Bone::Chest, 0.216, V(0, 0, 0.06 * h));
  mass(Bone::Neck, 0.0, V::Zero());
  mass(Bone::Head, 0.081, m.head_centre_B);
  for (int s = 0; s < 2; ++s) {
    auto bone = [s](Bone left) { return static_cast<Bone>(index(left) + s); };
    mass(bone(Bone::ClavicleLeft), 0.0, V::Zero());
    mass(bone(Bone::UpperArmLeft), 0.028, 0.436 * m.tip_B[index(bone(Bone::UpperArmLeft))]);
    mass(bone(Bone::ForearmLeft), 0.016, 0.430 * m.tip_B[index(bone(Bone::ForearmLeft))]);
    mass(bone(Bone::HandLeft), 0.006, 0.475 * m.tip_B[index(bone(Bone::HandLeft))]);
    mass(bone(Bone::ThighLeft), 0.100, 0.433 * m.tip_B[index(bone(Bone::ThighLeft))]);
    mass(bone(Bone::ShankLeft), 0.0465, 0.433 * m.tip_B[index(bone(Bone::ShankLeft))]);
    mass(bone(Bone::FootLeft), 0.0145, V(0.04 * h, 0, -0.018 * h));
  }
}

// Appearance: skin-coloured face and hands only; a turtleneck shirt with long sleeves covers
// the neck and arms down to the wrists, so the face blob is not joined to the hands or body.
// Returns the number of shapes added.
std::size_t addAppearance(PerformerModel& m, double h) {
  const double k = h / 1.75;  // girths scale with the height too
  std::size_t n = 0;
  auto add = [&](const BodyShape& s) { m.shapes[n++] = s; };
  add(shape(Bone::Pelvis, Material::Trousers, V(0, 0, -0.01 * h), V(0.095 * k, 0.15 * k, 0.05 * k),
            V(0, 0, -0.075 * h), V(0.095 * k, 0.16 * k, 0.06 * k)));
  add(shape(Bone::Abdomen, Material::Shirt, V(0, 0, 0), V(0.09 * k, 0.14 * k, 0.05 * k),
            m.tip_B[index(Bone::Abdomen)], V(0.10 * k, 0.15 * k, 0.05 * k)));
  add(shape(Bone::Chest, Material::Shirt, V(0, 0, 0), V(0.10 * k, 0.15 * k, 0.05 * k), V(0, 0, 0.09 * h),
            V(0.105 * k, 0.165 * k, 0.06 * k)));
  add(capsule(Bone::Neck, Material::Shirt, V(0, 0, 0), 0.05 * k, V(0, 0, 0.04 * h), 0.045 * k));
  add(shape(Bone::Head, Material::Hair, m.head_centre_B + V(-0.012 * k, 0, 0.008 * k),
            V(0.097 * k, 0.084 * k, 0.113 * k), m.head_centre_B + V(-0.012 * k, 0, 0.008 * k),
            V(0.097 * k, 0.084 * k, 0.113 * k)));
  add(shape(Bone::Head, Material::Skin, m.head_centre_B, V(0.095 * k, 0.08 * k, 0.115 * k), m.head_centre_B,
            V(0.095 * k, 0.08 * k, 0.115 * k)));
  for (int s = 0; s < 2; ++s) {
    auto bone = [s](Bone left) { return static_cast<Bone>(index(left) + s); };
    auto tipOf = [&](Bone left) { return m.tip_B[index(bone(left))]; };
    add(capsule(bone(Bone::ClavicleLeft), Material::Shirt, V(0, 0, 0), 0.045 * k, tipOf(Bone::ClavicleLeft),
                0.05 * k));
    add(capsule(bone(Bone::UpperArmLeft), Material::Shirt, V(0, 0, 0), 0.05 * k, tipOf(Bone::UpperArmLeft),
                0.04 * k));
    add(capsule(bone(Bone::ForearmLeft), Material::Shirt, V(0, 0, 0), 0.04 * k,
                0.97 * tipOf(Bone::ForearmLeft), 0.032 * k));
    const V hand_semi(0.04 * k, 0.024 * k, 0.03 * k);
    add(shape(bone(Bone::HandLeft), Material::Skin, 0.3 * tipOf(Bone::HandLeft), hand_semi,
              0.65 * tipOf(Bone::HandLeft), hand_semi));
    add(capsule(bone(Bone::ThighLeft), Material::Trousers, V(0, 0, 0), 0.075 * k, tipOf(Bone::ThighLeft),
                0.055 * k));
    add(capsule(bone(Bone::ShankLeft), Material::Trousers, V(0, 0, 0), 0.052 * k,
                0.95 * tipOf(Bone::ShankLeft), 0.04 * k));
    add(capsule(bone(Bone::FootLeft), Material::Shoes, V(-0.015 * h, 0, -0.018 * h), 0.021 * h,
                V(0.095 * h, 0, -0.018 * h), 0.021 * h));
  }
  return n;
}

}  // namespace

std::string_view boneName(Bone bone) {
  constexpr std::array<std::string_view, kBoneCount> names = {
      "pelvis",         "abdomen",        "chest",           "neck",         "head",          "clavicle_left",
      "clavicle_right", "upper_arm_left", "upper_arm_right", "forearm_left", "forearm_right", "hand_left",
      "hand_right",     "thigh_left",     "thigh_right",     "shank_left",   "shank_right",   "foot_left",
      "foot_right"};
  return names[index(bone)];
}

PerformerModel makePerformerModel(double h) {
  if (!(std::isfinite(h) && h >= 1.0 && h <= 2.5))
    throw std::invalid_argument("performer height must be between 1.0 m and 2.5 m, got " + std::to_string(h));
  PerformerModel m;
  m.height = h;
  placeRestJoints(m, h);
  linkParents(m);
  placeBoneTips(m, h);
  assignMasses(m, h);
  const std::size_t n = addAppearance(m, h);
  if (n != kShapeCount) throw std::logic_error("performer shape table size mismatch");
  return m;
}

PerformerPose restPose(const PerformerModel& model) {
  PerformerPose pose;
  for (std::size_t b = 0; b < kBoneCount; ++b) pose.X_WB[b] = Eigen::Translation3d(model.rest_origin_W[b]);
  return pose;
}

PerformerPose forwardKinematics(const PerformerModel& model, const Eigen::Isometry3d& X_W_pelvis,
                                const std::array<Eigen::Quaterniond, kBoneCount>& R_PB) {
  PerformerPose pose;
  pose.X_WB[0] = X_W_pelvis;
  pose.X_WB[0].linear() = X_W_pelvis.linear() * R_PB[0].toRotationMatrix();
  // Parents always come before children in the Bone order.
  for (std::size_t b = 1; b < kBoneCount; ++b) {
    const Eigen::Isometry3d& X_WP = pose.X_WB[model.parent[b]];
    Eigen::Isometry3d X_WB = Eigen::Isometry3d::Identity();
    X_WB.translation() = X_WP * model.offset_P[b];
    X_WB.linear() = X_WP.linear() * R_PB[b].toRotationMatrix();
    pose.X_WB[b] = X_WB;
  }
  return pose;
}

std::array<Eigen::Vector3d, ik::kJointCount> jointCentres(const PerformerModel& model,
                                                          const PerformerPose& pose) {
  using ik::Joint;
  std::array<Eigen::Vector3d, ik::kJointCount> p;
  const Eigen::Vector3d sl = pose[Bone::UpperArmLeft].translation();
  const Eigen::Vector3d sr = pose[Bone::UpperArmRight].translation();
  Eigen::Vector3d foot = 0.5 * (pose[Bone::FootLeft].translation() + pose[Bone::FootRight].translation());
  foot.z() = 0.0;
  p[ik::index(Joint::Foot)] = foot;
  p[ik::index(Joint::Back)] = pose[Bone::Pelvis].translation();
  p[ik::index(Joint::Thorax)] = pose[Bone::Chest].translation();
  p[ik::index(Joint::Neck)] = 0.5 * (sl + sr);
  p[ik::index(Joint::Head)] = headCentre(model, pose);
  p[ik::index(Joint::ShoulderLeft)] = sl;
  p[ik::index(Joint::ShoulderRight)] = sr;
  p[ik::index(Joint::ElbowLeft)] = pose[Bone::ForearmLeft].translation();
  p[ik::index(Joint::ElbowRight)] = pose[Bone::ForearmRight].translation();
  p[ik::index(Joint::WristLeft)] = pose[Bone::HandLeft].translation();
  p[ik::index(Joint::WristRight)] = pose[Bone::HandRight].translation();
  for (ik::Side side : {ik::Side::Left, ik::Side::Right}) {
    const std::size_t s = static_cast<std::size_t>(side);
    p[ik::index(ik::hipOf(side))] = pose.X_WB[index(Bone::ThighLeft) + s].translation();
    p[ik::index(ik::kneeOf(side))] = pose.X_WB[index(Bone::ShankLeft) + s].translation();
    p[ik::index(ik::ankleOf(side))] = pose.X_WB[index(Bone::FootLeft) + s].translation();
  }
  return p;
}

Eigen::Vector3d centreOfMass(const PerformerModel& model, const PerformerPose& pose) {
  Eigen::Vector3d com = Eigen::Vector3d::Zero();
  for (std::size_t b = 0; b < kBoneCount; ++b)
    com += model.mass_fraction[b] * (pose.X_WB[b] * model.com_B[b]);
  return com;
}

Eigen::Vector3d handCentre(const PerformerModel& model, const PerformerPose& pose, ik::Side side) {
  const std::size_t s = static_cast<std::size_t>(side);
  const Eigen::Vector3d local = 0.475 * model.tip_B[index(Bone::HandLeft) + s];
  return pose.X_WB[index(Bone::HandLeft) + s] * local;
}

Eigen::Vector3d headCentre(const PerformerModel& model, const PerformerPose& pose) {
  return pose[Bone::Head] * model.head_centre_B;
}

ik::CalibrationJoints trueCalibrationJoints(const PerformerModel& model) {
  const Eigen::Vector3d down(0.0, 0.0, -kStandingKneeBendDrop * model.height);
  auto at = [&](Bone bone) -> Eigen::Vector3d { return model.rest_origin_W[index(bone)] + down; };
  ik::CalibrationJoints j;
  j.shoulder_left_W = at(Bone::UpperArmLeft);
  j.shoulder_right_W = at(Bone::UpperArmRight);
  j.elbow_left_W = at(Bone::ForearmLeft);
  j.elbow_right_W = at(Bone::ForearmRight);
  j.wrist_left_W = at(Bone::HandLeft);
  j.wrist_right_W = at(Bone::HandRight);
  j.back_W = at(Bone::Pelvis);
  j.head_W = at(Bone::Head) + model.head_centre_B;
  j.subject_height = model.height;
  // The knees and ankles of the calibration stance (soft knees: the legs are not lowered).
  const PerformerPose stance = calibrationPose(model);
  for (std::size_t s = 0; s < 2; ++s) {
    j.knee_W[s] = stance.X_WB[index(Bone::ShankLeft) + s].translation();
    j.ankle_W[s] = stance.X_WB[index(Bone::FootLeft) + s].translation();
  }
  return j;
}

ik::Skeleton trueSkeleton(const PerformerModel& model) {
  ik::SkeletonResult result = ik::buildSkeleton(trueCalibrationJoints(model));
  if (!result.skeleton)
    throw std::logic_error("performer rest posture rejected by buildSkeleton: " + result.error);
  return *result.skeleton;
}

}  // namespace reachlab::pipeline
