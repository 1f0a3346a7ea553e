// A BVH clip played on the performer: the mapped points of every frame, retargeted onto the
// performer's own segment lengths.
#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "reachlab/pipeline/performer/bvh.h"

namespace reachlab::pipeline {
namespace {

using V = Eigen::Vector3d;

// A walk of a few metres is normal; beyond this the map's units or the file are wrong.
constexpr double kMaxPelvisTravelM = 100.0;

constexpr std::array<RetargetPoint, 15> kRequired = {
    RetargetPoint::Pelvis,       RetargetPoint::HipLeft,       RetargetPoint::HipRight,
    RetargetPoint::KneeLeft,     RetargetPoint::KneeRight,     RetargetPoint::AnkleLeft,
    RetargetPoint::AnkleRight,   RetargetPoint::Neck,          RetargetPoint::Head,
    RetargetPoint::ShoulderLeft, RetargetPoint::ShoulderRight, RetargetPoint::ElbowLeft,
    RetargetPoint::ElbowRight,   RetargetPoint::WristLeft,     RetargetPoint::WristRight};

std::size_t pi(RetargetPoint p) {
  return static_cast<std::size_t>(p);
}

Eigen::Matrix3d alignBone(const Eigen::Matrix3d& R_ref, const V& rest_dir_B, const V& dir_W) {
  if (dir_W.norm() < 1e-9) return R_ref;
  return Eigen::Quaterniond::FromTwoVectors(R_ref * rest_dir_B, dir_W).toRotationMatrix() * R_ref;
}

// Rotation with columns forward, left, up from a left direction and a rough up direction.
Eigen::Matrix3d frameFromLeftUp(const V& left, const V& up_hint) {
  const V l = left.normalized();
  V u = up_hint - up_hint.dot(l) * l;
  u = u.norm() > 1e-9 ? V(u.normalized()) : l.unitOrthogonal();
  Eigen::Matrix3d R;
  R.col(0) = l.cross(u);
  R.col(1) = l;
  R.col(2) = u;
  return R;
}

// The segments the standing height is measured along, each side's leg averaged: ankle -> knee
// -> hip, hip mid-point -> neck, neck -> head (-> head top). File units, positions of one frame.
double chainLength(const std::vector<V>& p, const std::array<int, kRetargetPointCount>& j) {
  using P = RetargetPoint;
  auto at = [&](P point) -> const V& { return p[j[pi(point)]]; };
  double legs = 0.0;
  for (int s = 0; s < 2; ++s) {
    const auto side = [s](P left) { return static_cast<P>(pi(left) + s); };
    legs += 0.5 * ((at(side(P::KneeLeft)) - at(side(P::AnkleLeft))).norm() +
                   (at(side(P::HipLeft)) - at(side(P::KneeLeft))).norm());
  }
  const V hip_mid = 0.5 * (at(P::HipLeft) + at(P::HipRight));
  double chain = legs + (at(P::Neck) - hip_mid).norm() + (at(P::Head) - at(P::Neck)).norm();
  if (j[pi(P::HeadTop)] >= 0) chain += (at(P::HeadTop) - at(P::Head)).norm();
  return chain;
}

// The share of the standing height those segments cover on the performer (the ankle's height
// above the floor, and the head above the head joint when there is no head top, are the rest).
double chainShareOfHeight(bool with_head_top) {
  const PerformerModel m = makePerformerModel(1.0);
  const auto z = [&](Bone b) { return m.rest_origin_W[index(b)].z(); };
  const double share = (z(Bone::ThighLeft) - z(Bone::FootLeft)) + (z(Bone::Neck) - z(Bone::ThighLeft)) +
                       (z(Bone::Head) - z(Bone::Neck));
  return with_head_top ? share + (1.0 - z(Bone::Head)) : share;
}

// From the lengths of the mapped segments at their longest over the rest pose and the clip (a
// bent spine or neck shortens them), whatever direction they point in: joint orients baked
// into the channels (Maya, MotionBuilder exports) leave the rest pose (all channels zero) lying
// in any direction, and even an upright rest pose stands on splayed legs and toes. The rest
// pose is called upright when the head stands over the ankles by most of that length.
BvhMotion::StandingHeightInfo standingHeight(const BvhClip& clip, const SkeletonMap& map,
                                             const std::array<int, kRetargetPointCount>& j) {
  using P = RetargetPoint;
  std::vector<V> p;
  clip.positions(-1, p);
  const auto up = [&](P point) { return p[j[pi(point)]].dot(map.up); };
  const bool with_top = j[pi(P::HeadTop)] >= 0;
  const double rest_chain = chainLength(p, j);
  const double extent = up(with_top ? P::HeadTop : P::Head) - std::min(up(P::AnkleLeft), up(P::AnkleRight));
  const double hips = 0.5 * (up(P::HipLeft) + up(P::HipRight));
  BvhMotion::StandingHeightInfo h;
  h.rest_upright = extent >= 0.8 * rest_chain && up(P::Neck) > hips && up(P::Head) > up(P::Neck);
  double longest = rest_chain;
  for (int f = 0; f < clip.frame_count; ++f) {
    clip.positions(f, p);
    longest = std::max(longest, chainLength(p, j));
  }
  h.units = longest / chainShareOfHeight(with_top);
  if (h.rest_upright) return h;
  std::ostringstream note;
  note.precision(3);
  note << "the rest pose is not upright along the map's up axis (head " << extent
       << " units above the ankles, " << rest_chain << " along the body): the standing height, " << h.units
       << " units, comes from the mapped segments' lengths";
  h.note = note.str();
  return h;
}

}  // namespace

PerformerPose retargetPose(const PerformerModel& m, const std::array<V, kRetargetPointCount>& p,
                           const std::array<bool, kRetargetPointCount>& has) {
  using P = RetargetPoint;
  std::array<Eigen::Matrix3d, kBoneCount> R;
  const V hip_mid = 0.5 * (p[pi(P::HipLeft)] + p[pi(P::HipRight)]);
  R[index(Bone::Pelvis)] = frameFromLeftUp(p[pi(P::HipLeft)] - p[pi(P::HipRight)], p[pi(P::Neck)] - hip_mid);
  const Eigen::Matrix3d trunk =
      frameFromLeftUp(p[pi(P::ShoulderLeft)] - p[pi(P::ShoulderRight)], p[pi(P::Neck)] - hip_mid);
  // The trunk's bend and twist, shared equally by the two spine segments.
  const Eigen::Quaterniond delta(R[index(Bone::Pelvis)].transpose() * trunk);
  const Eigen::Matrix3d half = Eigen::Quaterniond::Identity().slerp(0.5, delta).toRotationMatrix();
  R[index(Bone::Abdomen)] = R[index(Bone::Pelvis)] * half;
  R[index(Bone::Chest)] = R[index(Bone::Abdomen)] * half;
  R[index(Bone::Neck)] = alignBone(R[index(Bone::Chest)], V::UnitZ(), p[pi(P::Head)] - p[pi(P::Neck)]);
  R[index(Bone::Head)] = has[pi(P::HeadTop)]
                             ? alignBone(R[index(Bone::Neck)], V::UnitZ(), p[pi(P::HeadTop)] - p[pi(P::Head)])
                             : R[index(Bone::Neck)];
  for (int s = 0; s < 2; ++s) {
    auto bone = [s](Bone left) { return index(left) + s; };
    auto point = [s](P left) { return pi(left) + s; };
    auto rest = [&](Bone left) { return m.tip_B[bone(left)].normalized(); };
    R[bone(Bone::ClavicleLeft)] = R[index(Bone::Chest)];
    R[bone(Bone::UpperArmLeft)] = alignBone(R[bone(Bone::ClavicleLeft)], rest(Bone::UpperArmLeft),
                                            p[point(P::ElbowLeft)] - p[point(P::ShoulderLeft)]);
    R[bone(Bone::ForearmLeft)] = alignBone(R[bone(Bone::UpperArmLeft)], rest(Bone::ForearmLeft),
                                           p[point(P::WristLeft)] - p[point(P::ElbowLeft)]);
    R[bone(Bone::HandLeft)] = has[point(P::HandLeft)]
                                  ? alignBone(R[bone(Bone::ForearmLeft)], rest(Bone::HandLeft),
                                              p[point(P::HandLeft)] - p[point(P::WristLeft)])
                                  : R[bone(Bone::ForearmLeft)];
    R[bone(Bone::ThighLeft)] = alignBone(R[index(Bone::Pelvis)], rest(Bone::ThighLeft),
                                         p[point(P::KneeLeft)] - p[point(P::HipLeft)]);
    R[bone(Bone::ShankLeft)] = alignBone(R[bone(Bone::ThighLeft)], rest(Bone::ShankLeft),
                                         p[point(P::AnkleLeft)] - p[point(P::KneeLeft)]);
    R[bone(Bone::FootLeft)] = has[point(P::ToeLeft)]
                                  ? alignBone(R[bone(Bone::ShankLeft)], rest(Bone::FootLeft),
                                              p[point(P::ToeLeft)] - p[point(P::AnkleLeft)])
                                  : R[index(Bone::Pelvis)];
  }
  std::array<Eigen::Quaterniond, kBoneCount> local;
  local[0] = Eigen::Quaterniond::Identity();
  for (std::size_t b = 1; b < kBoneCount; ++b)
    local[b] = Eigen::Quaterniond(R[m.parent[b]].transpose() * R[b]);
  Eigen::Isometry3d X_W_pelvis = Eigen::Isometry3d::Identity();
  X_W_pelvis.linear() = R[0];
  // The hip mid-point of the model sits where the file's hips are.
  const V hips_B = 0.5 * (m.offset_P[index(Bone::ThighLeft)] + m.offset_P[index(Bone::ThighRight)]);
  X_W_pelvis.translation() = hip_mid - R[0] * hips_B;
  return forwardKinematics(m, X_W_pelvis, local);
}

BvhMotion::BvhMotion(const BvhClip& clip, const SkeletonMap& map, double subject_height, std::string name)
    : m_name(std::move(name)), m_frame_time(clip.frame_time) {
  std::array<int, kRetargetPointCount> joint;
  for (std::size_t i = 0; i < kRetargetPointCount; ++i) {
    joint[i] = -1;
    std::istringstream names(map.joint[i]);
    for (std::string name; joint[i] < 0 && std::getline(names, name, '|');) joint[i] = clip.find(name);
    m_has[i] = joint[i] >= 0;
  }
  for (RetargetPoint r : kRequired) {
    if (map.joint[pi(r)].empty())
      throw BvhError(m_name + ": the skeleton map gives no BVH joint for '" + retargetPointName(r) + "'");
    if (joint[pi(r)] < 0)
      throw BvhError(m_name + ": the skeleton map names joint '" + map.joint[pi(r)] + "' for '" +
                     retargetPointName(r) +
                     "', but the file has no such joint (a file with other joint names needs a skeleton map: "
                     "--skeleton-map, or the map beside the BVH file in the window)");
    for (RetargetPoint other : kRequired)
      if (other != r && joint[pi(other)] == joint[pi(r)])
        throw BvhError(m_name + ": the skeleton map sends both '" + retargetPointName(r) + "' and '" +
                       retargetPointName(other) + "' to joint '" + clip.joints[joint[pi(r)]].name +
                       "': every performer point needs a joint of its own");
  }
  scaleTo(standingHeight(clip, map, joint), map, subject_height);
  loadFrames(clip, map, joint);
}

void BvhMotion::scaleTo(const StandingHeightInfo& standing, const SkeletonMap& map, double subject_height) {
  if (!(standing.units > 0.0))
    throw BvhError(m_name + ": the mapped points give the subject no height (head not above the ankles)");
  m_rest_upright = standing.rest_upright;
  m_standing_units = standing.units;
  m_note = standing.note;
  double height = map.height > 0.0 ? map.height : subject_height;
  if (map.metres_per_unit > 0.0) {
    m_scale = map.metres_per_unit;
    if (!(map.height > 0.0)) height = standing.units * m_scale;
  } else {
    m_scale = height / standing.units;
  }
  m_model = makePerformerModel(height);  // throws std::invalid_argument for implausible heights
}

void BvhMotion::loadFrames(const BvhClip& clip, const SkeletonMap& map,
                           const std::array<int, kRetargetPointCount>& joint) {
  // File axes -> performer world: x forward, y left, z up.
  Eigen::Matrix3d A;
  A.row(0) = map.forward.transpose();
  A.row(1) = map.up.cross(map.forward).transpose();
  A.row(2) = map.up.transpose();
  std::vector<V> p;
  m_frames.resize(static_cast<std::size_t>(clip.frame_count));
  for (int f = 0; f < clip.frame_count; ++f) {
    clip.positions(f, p);
    Points& points = m_frames[f];
    for (std::size_t i = 0; i < kRetargetPointCount; ++i)
      points[i] = joint[i] >= 0 ? V(m_scale * (A * p[joint[i]])) : V::Zero();
  }
  dropLeadingJumps();
  // Face +x on average over the clip (circular mean of the hips' heading) and centre the
  // horizontal extent of the pelvis path on the origin, so walks stay in the cameras' view.
  double sx = 0.0, sy = 0.0;
  for (const Points& points : m_frames) {
    const V left = points[pi(RetargetPoint::HipLeft)] - points[pi(RetargetPoint::HipRight)];
    const double heading = std::atan2(-left.x(), left.y());  // facing = left turned -90 degrees
    sx += std::cos(heading), sy += std::sin(heading);
  }
  const Eigen::Matrix3d turn = Eigen::AngleAxisd(-std::atan2(sy, sx), V::UnitZ()).toRotationMatrix();
  Eigen::Vector2d lo(1e300, 1e300), hi(-1e300, -1e300);
  for (const Points& points : m_frames) {
    const V p_pelvis = turn * points[pi(RetargetPoint::Pelvis)];
    lo = lo.cwiseMin(p_pelvis.head<2>());
    hi = hi.cwiseMax(p_pelvis.head<2>());
  }
  if ((hi - lo).maxCoeff() > kMaxPelvisTravelM)
    throw std::invalid_argument("the pelvis travels " + std::to_string((hi - lo).maxCoeff()) +
                                " m over the clip (more than 100 m): wrong units in the skeleton map or a "
                                "damaged file");
  const V origin(0.5 * (lo.x() + hi.x()), 0.5 * (lo.y() + hi.y()), 0.0);
  for (Points& points : m_frames)
    for (std::size_t i = 0; i < kRetargetPointCount; ++i)
      if (m_has[i]) points[i] = turn * points[i] - origin;
  liftOntoTheFloor();
}

void BvhMotion::dropLeadingJumps() {
  // Captures often start in a calibration pose the subject leaves within one frame time (CMU
  // files: a T-pose in the first frame, facing elsewhere): leading frames from which a point
  // moves faster than a body does are no motion to play.
  constexpr double kMaxSpeed = 15.0;  // metres per second
  const auto step = [this](const Points& a, const Points& b) {
    double longest = 0.0;
    for (std::size_t i = 0; i < kRetargetPointCount; ++i)
      if (m_has[i]) longest = std::max(longest, (a[i] - b[i]).norm());
    return longest;
  };
  std::size_t drop = 0;
  while (drop + 2 < m_frames.size() && step(m_frames[drop], m_frames[drop + 1]) > kMaxSpeed * m_frame_time)
    ++drop;
  if (drop == 0) return;
  m_frames.erase(m_frames.begin(), m_frames.begin() + static_cast<std::ptrdiff_t>(drop));
  const std::string dropped = "the first " + std::to_string(drop) + (drop == 1 ? " frame" : " frames") +
                              " (a pose left faster than a body moves, e.g. a T-pose) are left out";
  m_note = m_note.empty() ? dropped : m_note + "; " + dropped;
}

void BvhMotion::liftOntoTheFloor() {
  // The lowest sole over the clip touches the floor.
  double lowest = 1e300;
  const double sole = m_model.shapes[kShapeCount - 1].semi_a.z();
  for (const Points& points : m_frames) {
    const PerformerPose pose = retargetPose(m_model, points, m_has);
    for (std::size_t s = 0; s < kShapeCount; ++s) {
      const BodyShape& shape = m_model.shapes[s];
      if (shape.material != Material::Shoes) continue;
      const Eigen::Isometry3d& X = pose.X_WB[index(shape.bone)];
      lowest = std::min({lowest, (X * shape.centre_a_B).z() - sole, (X * shape.centre_b_B).z() - sole});
    }
  }
  for (Points& points : m_frames)
    for (std::size_t i = 0; i < kRetargetPointCount; ++i)
      if (m_has[i]) points[i].z() -= lowest;
}

void BvhMotion::evaluate(double t_s, PerformerPose& pose) const {
  const double x = std::clamp(t_s / m_frame_time, 0.0, static_cast<double>(m_frames.size() - 1));
  const std::size_t i = std::min(static_cast<std::size_t>(x), m_frames.size() - 1);
  const std::size_t j = std::min(i + 1, m_frames.size() - 1);
  const double w = x - static_cast<double>(i);
  Points p;
  for (std::size_t k = 0; k < kRetargetPointCount; ++k)
    p[k] = (1.0 - w) * m_frames[i][k] + w * m_frames[j][k];
  pose = retargetPose(m_model, p, m_has);
}

std::unique_ptr<BvhMotion> loadBvhMotion(const std::string& path, const std::string& map_path,
                                         double subject_height) {
  const BvhClip clip = readBvh(path);
  const SkeletonMap map = map_path.empty() ? cmuSkeletonMap() : readSkeletonMap(map_path);
  std::string name = path;
  if (const auto slash = name.find_last_of('/'); slash != std::string::npos) name = name.substr(slash + 1);
  try {
    return std::make_unique<BvhMotion>(clip, map, subject_height, path);
  } catch (const std::invalid_argument& e) {
    throw BvhError(path + ": " + e.what());
  }
}

}  // namespace reachlab::pipeline
