#include "reachlab/sessions/session_exports.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <functional>
#include <map>
#include <sstream>
#include <stdexcept>

#include "point_files.h"
#include "reachlab/pipeline/performer/bvh.h"
#include "reachlab/sessions/errors.h"

namespace reachlab::sessions {
namespace {

using ik::Joint;

// The BVH tree over ik::Joint: parent of each joint (-1 for the root). The shoulders hang from
// the thorax, not from the neck: the head may lean apart from the shoulder line (the balanced
// analytic trunk leans the neck less than the thorax), and a neck rotation fitted to head and
// shoulders at once missed by millimetres. The shoulders are not rigid on the thorax either:
// the analytic solver elevates the clavicle with the arm and lets the girdle carry the
// shoulder up to 3 cm toward an out-of-reach goal, which changes the neck-to-shoulder length,
// so a shoulder carries position channels (its offset from rest, in the thorax frame) besides
// its rotation. BVH allows position channels on any joint; CMU files use them on the root only.
constexpr std::array<int, ik::kJointCount> kParent = {-1,  // foot
                                                      static_cast<int>(Joint::Foot),
                                                      static_cast<int>(Joint::Back),
                                                      static_cast<int>(Joint::Thorax),
                                                      static_cast<int>(Joint::Neck),  // head
                                                      static_cast<int>(Joint::Thorax),
                                                      static_cast<int>(Joint::Thorax),  // shoulders
                                                      static_cast<int>(Joint::ShoulderLeft),
                                                      static_cast<int>(Joint::ShoulderRight),
                                                      static_cast<int>(Joint::ElbowLeft),
                                                      static_cast<int>(Joint::ElbowRight),
                                                      static_cast<int>(Joint::Back),  // hips
                                                      static_cast<int>(Joint::Back),
                                                      static_cast<int>(Joint::HipLeft),  // knees
                                                      static_cast<int>(Joint::HipRight),
                                                      static_cast<int>(Joint::KneeLeft),  // ankles
                                                      static_cast<int>(Joint::KneeRight)};

bool isHip(std::size_t j) {
  return j == ik::index(Joint::HipLeft) || j == ik::index(Joint::HipRight);
}

// The hips hang from the back joint but the pelvis turns apart from the lumbar spine (a bow from
// the hips, a weight shift): like the shoulders they carry position channels, and the back's
// rotation follows the thorax alone. The back joint itself gets them when the postures move it
// off its distance from the foot joint (`back_moves`): the PIK's legged body carries the pelvis on
// knees that bend, while its foot joint stays on the floor.
bool isBack(std::size_t j) {
  return j == ik::index(Joint::Back);
}

bool hasPositionChannels(std::size_t j, bool back_moves) {
  return kParent[j] < 0 || j == ik::index(Joint::ShoulderLeft) || j == ik::index(Joint::ShoulderRight) ||
         isHip(j) || (back_moves && isBack(j));
}

std::vector<std::size_t> childrenOf(std::size_t j) {
  std::vector<std::size_t> out;
  for (std::size_t k = 0; k < ik::kJointCount; ++k)
    if (kParent[k] == static_cast<int>(j)) out.push_back(k);
  return out;
}

// The children a joint's rotation is fitted to: all but the hips (position channels), and the
// back when it has them.
std::vector<std::size_t> rotationChildrenOf(std::size_t j, bool back_moves) {
  std::vector<std::size_t> out = childrenOf(j);
  out.erase(std::remove_if(out.begin(), out.end(),
                           [&](std::size_t c) { return isHip(c) || (back_moves && isBack(c)); }),
            out.end());
  return out;
}

// Whether a valid posture moves the back joint off its rest distance from the foot joint.
bool backMoves(const ik::Skeleton& skeleton, const std::vector<ik::Posture>& postures) {
  const double rest = (skeleton.rest(Joint::Back) - skeleton.rest(Joint::Foot)).norm();
  return std::any_of(postures.begin(), postures.end(), [&](const ik::Posture& posture) {
    return posture.valid &&
           std::abs((posture.position(Joint::Back) - posture.position(Joint::Foot)).norm() - rest) > 1e-5;
  });
}

// Rotation R (world) with R * a_k ≈ b_k for the offset pairs: the smallest rotation for one
// pair, the least-squares rotation (Kabsch) for several.
Eigen::Matrix3d fitRotation(const std::vector<Eigen::Vector3d>& a, const std::vector<Eigen::Vector3d>& b) {
  if (a.size() == 1) {
    const Eigen::Vector3d u = a[0].normalized(), v = b[0].normalized();
    if (!u.allFinite() || !v.allFinite()) return Eigen::Matrix3d::Identity();
    return Eigen::Quaterniond::FromTwoVectors(u, v).toRotationMatrix();
  }
  Eigen::Matrix3d H = Eigen::Matrix3d::Zero();
  for (std::size_t k = 0; k < a.size(); ++k) H += a[k] * b[k].transpose();
  Eigen::JacobiSVD<Eigen::Matrix3d> svd(H, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Matrix3d D = Eigen::Matrix3d::Identity();
  D(2, 2) = (svd.matrixV() * svd.matrixU().transpose()).determinant() < 0 ? -1.0 : 1.0;
  return svd.matrixV() * D * svd.matrixU().transpose();
}

// The thorax's world rotation: exact on the thorax-to-neck segment (the neck has rotation
// channels only), its twist about that segment taken from the shoulder line. Falls back to the
// least-squares fit when the shoulder line is (nearly) parallel to the segment.
Eigen::Matrix3d thoraxRotation(const std::array<Eigen::Vector3d, ik::kJointCount>& rest,
                               const std::array<Eigen::Vector3d, ik::kJointCount>& p) {
  const auto frame = [](const std::array<Eigen::Vector3d, ik::kJointCount>& q, bool& ok) {
    const Eigen::Vector3d up = (q[ik::index(Joint::Neck)] - q[ik::index(Joint::Thorax)]).normalized();
    const Eigen::Vector3d line = q[ik::index(Joint::ShoulderLeft)] - q[ik::index(Joint::ShoulderRight)];
    const Eigen::Vector3d side = line - line.dot(up) * up;
    ok = up.allFinite() && side.norm() > 1e-3 * line.norm() && side.allFinite();
    Eigen::Matrix3d F;
    F.col(0) = up;
    F.col(1) = side.normalized();
    F.col(2) = F.col(0).cross(F.col(1));
    return F;
  };
  bool rest_ok = false, posed_ok = false;
  const Eigen::Matrix3d F_rest = frame(rest, rest_ok), F_posed = frame(p, posed_ok);
  if (rest_ok && posed_ok) return F_posed * F_rest.transpose();
  std::vector<Eigen::Vector3d> a, b;
  for (Joint c : {Joint::Neck, Joint::ShoulderLeft, Joint::ShoulderRight}) {
    a.push_back(rest[ik::index(c)] - rest[ik::index(Joint::Thorax)]);
    b.push_back(p[ik::index(c)] - p[ik::index(Joint::Thorax)]);
  }
  return fitRotation(a, b);
}

constexpr double kRadToDeg = 180.0 / 3.14159265358979323846;
constexpr double kMetresToBvh = 100.0;  // centimetres

// Each joint's world rotation in posture `p`, fitted to its rotation children (in `order`,
// parents first): a leaf takes its parent's, the thorax its own frame (thoraxRotation).
std::array<Eigen::Matrix3d, ik::kJointCount> worldRotations(
    const std::array<Eigen::Vector3d, ik::kJointCount>& rest,
    const std::array<Eigen::Vector3d, ik::kJointCount>& p, const std::vector<std::size_t>& order,
    bool back_moves) {
  std::array<Eigen::Matrix3d, ik::kJointCount> R_world;
  for (std::size_t j : order) {
    const auto children = rotationChildrenOf(j, back_moves);
    if (children.empty()) {  // a leaf takes its parent's; a root without one stays unturned
      R_world[j] =
          kParent[j] < 0 ? Eigen::Matrix3d::Identity() : R_world[static_cast<std::size_t>(kParent[j])];
      continue;
    }
    if (j == ik::index(Joint::Thorax)) {
      R_world[j] = thoraxRotation(rest, p);
      continue;
    }
    std::vector<Eigen::Vector3d> a, b;
    for (std::size_t c : children) {
      a.push_back(rest[c] - rest[j]);
      b.push_back(p[c] - p[j]);
    }
    R_world[j] = fitRotation(a, b);
  }
  return R_world;
}

}  // namespace

void writePostureBvh(const std::string& path, const ik::Skeleton& skeleton,
                     const std::vector<ik::Posture>& postures, double frame_time_s) {
  if (postures.empty()) throw std::invalid_argument("BVH export needs at least one posture");
  if (!(frame_time_s > 0)) throw std::invalid_argument("BVH export needs a frame time > 0");
  using pipeline::BvhChannel;
  const auto& rest = skeleton.rest_W;
  // The hierarchy as a clip (parents before children, depth first), written by the one BVH
  // writer (pipeline::writeBvh) that the reader's tests pin.
  pipeline::BvhClip clip;
  clip.frame_time = frame_time_s;
  clip.frame_count = static_cast<int>(postures.size());
  const bool back_moves = backMoves(skeleton, postures);
  std::vector<std::size_t> order;  // joints in channel order
  std::function<void(std::size_t, int)> add = [&](std::size_t j, int parent) {
    pipeline::BvhJoint joint;
    joint.name = std::string(ik::jointName(static_cast<Joint>(j)));
    joint.parent = parent;
    joint.offset =
        kMetresToBvh *
        (kParent[j] < 0 ? rest[j] : Eigen::Vector3d(rest[j] - rest[static_cast<std::size_t>(kParent[j])]));
    if (hasPositionChannels(j, back_moves))
      joint.channels = {BvhChannel::Xposition, BvhChannel::Yposition, BvhChannel::Zposition};
    joint.channels.insert(joint.channels.end(),
                          {BvhChannel::Zrotation, BvhChannel::Xrotation, BvhChannel::Yrotation});
    joint.first_channel = clip.channel_count;
    clip.channel_count += static_cast<int>(joint.channels.size());
    const int index = static_cast<int>(clip.joints.size());
    clip.joints.push_back(joint);
    order.push_back(j);
    const auto children = childrenOf(j);
    if (children.empty()) {
      // End Site a short way along the segment, so viewers draw the last bone.
      pipeline::BvhJoint end;
      end.name = joint.name + "_End";
      end.parent = index;
      end.end_site = true;
      end.offset = (rest[j] - rest[static_cast<std::size_t>(kParent[j])]).normalized() * 0.08 * kMetresToBvh;
      clip.joints.push_back(end);
    }
    for (std::size_t c : children) add(c, index);
  };
  add(0, -1);
  clip.values.reserve(postures.size() * static_cast<std::size_t>(clip.channel_count));

  std::array<Eigen::Vector3d, ik::kJointCount> p = rest;  // last valid posture (rest before any)
  for (const ik::Posture& posture : postures) {
    if (posture.valid && std::all_of(posture.p_W.begin(), posture.p_W.end(),
                                     [](const Eigen::Vector3d& v) { return v.allFinite(); }))
      p = posture.p_W;
    const std::array<Eigen::Matrix3d, ik::kJointCount> R_world = worldRotations(rest, p, order, back_moves);
    for (std::size_t j : order) {
      const Eigen::Matrix3d local =
          kParent[j] < 0
              ? R_world[j]
              : Eigen::Matrix3d(R_world[static_cast<std::size_t>(kParent[j])].transpose() * R_world[j]);
      const Eigen::Vector3d zxy = local.eulerAngles(2, 0, 1);  // local = Rz * Rx * Ry
      if (hasPositionChannels(j, back_moves)) {
        // The root's channels hold its world position; a shoulder's (a hip's, the back's) its
        // displacement from the rest offset, in the thorax (back, foot) frame (the reader adds channel values
        // to the OFFSET).
        const std::size_t parent = static_cast<std::size_t>(std::max(kParent[j], 0));
        const Eigen::Vector3d value = kParent[j] < 0
                                          ? p[j]
                                          : Eigen::Vector3d(R_world[parent].transpose() * (p[j] - p[parent]) -
                                                            (rest[j] - rest[parent]));
        for (int k = 0; k < 3; ++k) clip.values.push_back(value[k] * kMetresToBvh);
      }
      for (int k = 0; k < 3; ++k) clip.values.push_back(zxy[k] * kRadToDeg);
    }
  }
  std::ofstream out(path);
  if (!out) throw IoError("cannot write " + path);
  pipeline::writeBvh(clip, out);
  if (!out) throw IoError("writing " + path + " failed (disk full?)");
}

void writeReachCloud(const std::string& path, const std::vector<ik::ReachSample>& all) {
  std::vector<ik::ReachSample> samples;
  for (const ik::ReachSample& s : all)
    if (s.valid && s.position_W.allFinite()) samples.push_back(s);
  const auto dot = path.rfind('.');
  const std::string ext = dot == std::string::npos ? "" : path.substr(dot);
  if (ext != ".vtp" && ext != ".ply" && ext != ".csv")
    throw std::invalid_argument("reach cloud file " + path + ": extension must be .vtp, .ply or .csv");
  std::ofstream out(path);
  if (!out) throw IoError("cannot write " + path);
  char buffer[256];
  if (ext == ".csv") {
    out << "frame,solver,hand,tag,x,y,z,achieved_x,achieved_y,achieved_z,residual_m,collision_free\n";
    for (const ik::ReachSample& s : samples) {
      std::snprintf(buffer, sizeof buffer, "%lld,%s,%s,%s,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f,%d\n",
                    static_cast<long long>(s.frame),
                    s.solver == ik::SolverKind::Analytic ? "analytic" : "numeric",
                    s.hand == ik::Side::Left ? "left" : "right", std::string(ik::reachTagName(s.tag)).c_str(),
                    s.position_W.x(), s.position_W.y(), s.position_W.z(), s.achieved_W.x(), s.achieved_W.y(),
                    s.achieved_W.z(), s.residual, s.collision_free ? 1 : 0);
      out << buffer;
    }
  } else if (ext == ".ply") {
    out << "ply\nformat ascii 1.0\ncomment ReachLab reach cloud: wrist goal positions, metres, z up\n"
        << "element vertex " << samples.size() << "\n"
        << "property float x\nproperty float y\nproperty float z\n"
        << "property uchar red\nproperty uchar green\nproperty uchar blue\n"
        << "property int tag\nproperty float residual\nend_header\n";
    const int colours[3][3] = {{40, 170, 60}, {240, 150, 30}, {220, 30, 30}};
    for (const ik::ReachSample& s : samples) {
      const int* c = colours[static_cast<int>(s.tag)];
      std::snprintf(buffer, sizeof buffer, "%.6f %.6f %.6f %d %d %d %d %.6f\n", s.position_W.x(),
                    s.position_W.y(), s.position_W.z(), c[0], c[1], c[2], static_cast<int>(s.tag),
                    s.residual);
      out << buffer;
    }
  } else {
    std::vector<Eigen::Vector3d> points;
    std::vector<detail::VtpArray> arrays = {{"Int32", "tag", {}},
                                            {"Float64", "residual", {}},
                                            {"Int32", "hand", {}},
                                            {"Int32", "solver", {}},
                                            {"Int64", "frame", {}}};
    for (const ik::ReachSample& s : samples) {
      points.push_back(s.position_W);
      arrays[0].values.push_back(static_cast<int>(s.tag));
      arrays[1].values.push_back(s.residual);
      arrays[2].values.push_back(static_cast<int>(s.hand));
      arrays[3].values.push_back(static_cast<int>(s.solver));
      arrays[4].values.push_back(static_cast<double>(s.frame));
    }
    detail::writeVtpVertices(out, points, arrays);
  }
  if (!out) throw IoError("writing " + path + " failed (disk full?)");
}

}  // namespace reachlab::sessions
