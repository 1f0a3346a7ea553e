#include "reachlab/ik/body_model.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstring>
#include <sstream>
#include <stdexcept>

#include "body_model_detail.h"
#include "reachlab/ik/enum_names.h"
#include "reachlab/ik/legs.h"

namespace reachlab::ik {
namespace {

constexpr std::array<std::string_view, kBodyDofs> kDofNames = {"foot_flexion",
                                                               "foot_lateral",
                                                               "back_flexion",
                                                               "back_lateral",
                                                               "thorax_flexion",
                                                               "thorax_lateral",
                                                               "thorax_twist",
                                                               "shoulder_left_flexion",
                                                               "shoulder_left_abduction",
                                                               "shoulder_left_rotation",
                                                               "shoulder_right_flexion",
                                                               "shoulder_right_abduction",
                                                               "shoulder_right_rotation",
                                                               "elbow_left_flexion",
                                                               "elbow_right_flexion"};

// The Pelvis layout's names of the trunk dofs (the arms' are kDofNames').
constexpr std::array<std::string_view, kTrunkDofs> kPelvisTrunkNames = {
    "pelvis_forward", "pelvis_left",   "back_flexion", "spine_lateral",
    "thorax_flexion", "pelvis_height", "thorax_twist"};

}  // namespace

namespace detail {

// A point x rigid on the head's frame moves with the neck (rigid on the thorax) and turns with
// the head's own chain: column d = a_d x (neck - pivot_d) + f_d a'_d x (x - neck). The rigid
// columns already hold a_d x (x - pivot_d); this adds weight x the difference.
void addHeadChain(const BodyModel& model, const BodyKinematics& kin, const Eigen::Vector3d& x, double weight,
                  PointJacobian& J) {
  const Eigen::Vector3d lever = x - kin.position(Joint::Neck);
  for (int d = 0; d < kTrunkDofs; ++d)
    J.col(d) += weight * (model.headDofFactor(d) * kin.head_axis_W[d] - kin.axis_W[d]).cross(lever);
}

// The shoulder girdle's rhythm: each shoulder centre turns about the neck by the clavicle's
// elevation e = ratio x (humeral elevation - onset) (0 below the onset), carrying its arm. The
// humeral elevation h is the angle between the upper arm and its hanging calibration direction,
// both in the thorax frame (so the trunk dofs do not change it); d h / d q_k comes from the
// shoulder dofs' world axes, d shoulder / d e = +-forward x (shoulder - neck).
void raiseClavicles(const BodyModel& model, BodyKinematics& kin) {
  const BodyModelOptions& options = model.options();
  const Eigen::Matrix3d& R_thorax = kin.R_W[index(Joint::Thorax)];
  const Eigen::Vector3d& neck = kin.position(Joint::Neck);
  for (int s = 0; s < 2; ++s) {
    const Side side = static_cast<Side>(s);
    kin.clavicle_elevation[s] = 0.0;
    kin.clavicle_lift[s].setZero();
    kin.clavicle_jacobian[s].setZero();
    if (options.clavicle_elevation_ratio == 0.0) continue;
    const Eigen::Vector3d hanging = R_thorax * model.hangingUpperArm(side);
    const Eigen::Vector3d upper = (kin.position(elbowOf(side)) - kin.position(shoulderOf(side))).normalized();
    const double c = std::clamp(hanging.dot(upper), -1.0, 1.0);
    const double humeral = std::acos(c);
    if (humeral <= options.clavicle_onset) continue;
    const double elevation = options.clavicle_elevation_ratio * (humeral - options.clavicle_onset);
    const double sign = side == Side::Left ? 1.0 : -1.0;
    const Eigen::Vector3d forward = R_thorax * model.forward();
    const Eigen::Vector3d raised =
        neck + R_thorax * (rotationAbout(model.forward(), sign * elevation) * model.neckToShoulder(side));
    const Eigen::Vector3d delta = raised - kin.position(shoulderOf(side));
    for (Joint j : {shoulderOf(side), elbowOf(side), wristOf(side)}) kin.p_W[index(j)] += delta;
    kin.clavicle_elevation[s] = elevation;
    kin.clavicle_lift[s] = delta;
    // d h = -(hanging . d upper) / sin h, d upper / d q_k = axis_k x upper (the elbow does not
    // change the upper arm's direction).
    const double sin_h = std::sqrt(std::max(1e-24, 1.0 - c * c));
    const Eigen::Vector3d lift = sign * forward.cross(raised - neck);
    const int first = dofIndex(shoulderFlexionOf(side));
    for (int k = 0; k < 3; ++k) {
      const double dh = -hanging.dot(kin.axis_W[first + k].cross(upper)) / sin_h;
      kin.clavicle_jacobian[s].col(k) = options.clavicle_elevation_ratio * dh * lift;
    }
  }
}

// Adds the clavicle's columns to J for a point carried by `joint`'s arm (nothing for the trunk).
void addClavicleColumns(const BodyKinematics& kin, Joint joint, double weight, PointJacobian& J) {
  for (int s = 0; s < 2; ++s) {
    const Side side = static_cast<Side>(s);
    const bool on_arm = joint == shoulderOf(side) || joint == elbowOf(side) || joint == wristOf(side);
    if (on_arm && kin.clavicle_elevation[s] != 0.0)
      J.middleCols<3>(dofIndex(shoulderFlexionOf(side))) += weight * kin.clavicle_jacobian[s];
  }
}

const Eigen::Matrix3d& dofTurn(const BodyModel& model, int dof, double angle, BodyKinematics& kin) {
  BodyKinematics::DofTurn& turn = kin.dof_turn[static_cast<std::size_t>(dof)];
  const Eigen::Vector3d& axis = model.axisLocal(dof);
  if (std::memcmp(&turn.angle, &angle, sizeof angle) != 0 ||
      std::memcmp(turn.axis.data(), axis.data(), sizeof(double) * 3) != 0) {
    turn.R = rotationAbout(axis, angle);
    turn.axis = axis;
    turn.angle = angle;
  }
  return turn.R;
}

void placeTreeJoint(const BodyModel& model, const BodyVector& q, Joint joint, BodyKinematics& kin) {
  const std::size_t j = index(joint);
  const std::size_t parent = index(model.parent(joint));
  kin.p_W[j] = kin.p_W[parent] + kin.R_W[parent] * model.offset(joint);
  Eigen::Matrix3d R = kin.R_W[parent];
  const int first = model.firstDof(joint);
  for (int d = first; d < first + model.dofCount(joint); ++d) {
    kin.axis_W[d] = R * model.axisLocal(d);
    R = R * dofTurn(model, d, q[d] - model.restAngles()[d], kin);
  }
  kin.R_W[j] = R;
}

}  // namespace detail

namespace {

using detail::addClavicleColumns;
using detail::addHeadChain;
using detail::dofTurn;
using detail::raiseClavicles;
using detail::rotationAbout;

}  // namespace

std::string_view massModelName(BodyMassModel model) {
  switch (model) {
    case BodyMassModel::Paper:
      return "paper";
    case BodyMassModel::FullBody:
      return "full_body";
    case BodyMassModel::FollowHierarchy:
      break;
  }
  return "follow_hierarchy";
}

std::string_view dofName(BodyDof dof) {
  return kDofNames[static_cast<std::size_t>(dofIndex(dof))];
}

std::string_view dofName(BodyLayout layout, int dof) {
  if (layout == BodyLayout::Pelvis && dof < kTrunkDofs)
    return kPelvisTrunkNames[static_cast<std::size_t>(dof)];
  return kDofNames[static_cast<std::size_t>(dof)];
}

std::string_view layoutName(BodyLayout layout) {
  return enumName(layout, kBodyLayoutNames);
}

JointLimits JointLimits::anatomical() {
  JointLimits limits;
  // Order: foot (flex, lat), back (flex, lat), thorax (flex, lat, twist), shoulder L (flex,
  // abd, rot), shoulder R (flex, abd, rot), elbow L, elbow R.
  limits.lower << -0.25, -0.20, -0.40, -0.40, -0.35, -0.40, -0.70, -0.90, -0.50, -1.20, -0.90, -0.50, -1.20,
      0.0, 0.0;
  limits.upper << 0.35, 0.20, 1.60, 0.40, 0.60, 0.40, 0.70, 3.00, 2.80, 1.40, 3.00, 2.80, 1.40, 2.70, 2.70;
  return limits;
}

JointLimits JointLimits::pelvisAnatomical() {
  JointLimits limits = anatomical();
  // Order: pelvis forward, left (m), back flexion, spine lateral, thorax flexion, pelvis height
  // (m), thorax twist; the arms as anatomical().
  limits.lower.head<kTrunkDofs>() << -0.5, -0.5, -0.35, -0.6, -0.35, -0.7, -0.7;
  limits.upper.head<kTrunkDofs>() << 0.5, 0.5, 1.0, 0.6, 0.6, 0.2, 0.7;
  return limits;
}

BodyModel::BodyModel(const Skeleton& skeleton, const BodyModelOptions& options)
    : m_skeleton(skeleton), m_options(options) {
  for (const auto& p : skeleton.rest_W)
    if (!p.allFinite())
      throw std::invalid_argument("BodyModel: the skeleton has a non-finite rest joint position");

  const Eigen::Vector3d ex = Eigen::Vector3d::UnitX(), ey = Eigen::Vector3d::UnitY(),
                        ez = Eigen::Vector3d::UnitZ();
  m_parent = {Joint::Foot,          Joint::Foot,      Joint::Back,      Joint::Thorax,
              Joint::Thorax,        Joint::Thorax,    Joint::Thorax,    Joint::ShoulderLeft,
              Joint::ShoulderRight, Joint::ElbowLeft, Joint::ElbowRight};
  m_first_dof.fill(0);
  m_dof_count.fill(0);
  auto setDofs = [&](Joint j, BodyDof first, int count) {
    m_first_dof[index(j)] = dofIndex(first);
    m_dof_count[index(j)] = count;
    for (int d = 0; d < count; ++d) m_joint_of_dof[dofIndex(first) + d] = j;
  };
  setDofs(Joint::Foot, BodyDof::FootFlexion, 2);
  setDofs(Joint::Back, BodyDof::BackFlexion, 2);
  setDofs(Joint::Thorax, BodyDof::ThoraxFlexion, 3);
  setDofs(Joint::ShoulderLeft, BodyDof::ShoulderLeftFlexion, 3);
  setDofs(Joint::ShoulderRight, BodyDof::ShoulderRightFlexion, 3);
  setDofs(Joint::ElbowLeft, BodyDof::ElbowLeftFlexion, 1);
  setDofs(Joint::ElbowRight, BodyDof::ElbowRightFlexion, 1);
  for (Joint j : {Joint::Neck, Joint::Head, Joint::WristLeft, Joint::WristRight})
    m_first_dof[index(j)] = 0, m_dof_count[index(j)] = 0;

  // Trunk axes: flexion about +y tilts +z toward +x; lateral about -x tilts +z toward +y.
  m_axis[dofIndex(BodyDof::FootFlexion)] = ey;
  m_axis[dofIndex(BodyDof::FootLateral)] = -ex;
  m_axis[dofIndex(BodyDof::BackFlexion)] = ey;
  m_axis[dofIndex(BodyDof::BackLateral)] = -ex;
  m_axis[dofIndex(BodyDof::ThoraxFlexion)] = ey;
  m_axis[dofIndex(BodyDof::ThoraxLateral)] = -ex;
  m_axis[dofIndex(BodyDof::ThoraxTwist)] = ez;

  m_rest_q.setZero();
  for (int s = 0; s < 2; ++s) {
    const Side side = static_cast<Side>(s);
    const double sign = side == Side::Left ? 1.0 : -1.0;
    const Eigen::Vector3d u0 = (skeleton.rest(elbowOf(side)) - skeleton.rest(shoulderOf(side))).normalized();
    const Eigen::Vector3d f0 = (skeleton.rest(wristOf(side)) - skeleton.rest(elbowOf(side))).normalized();
    const int first = dofIndex(shoulderFlexionOf(side));
    m_axis[first] = -ey;            // arm forward
    m_axis[first + 1] = sign * ex;  // arm sideways, away from the body
    m_axis[first + 2] = sign * u0;  // internal rotation about the upper-arm axis
    // Elbow axis: normal of the calibration arm plane when the elbow was visibly flexed;
    // for a straight arm, the axis that swings the forearm forward.
    const Eigen::Vector3d normal = u0.cross(f0);
    const double flexion = std::atan2(normal.norm(), u0.dot(f0));
    const int elbow = dofIndex(elbowFlexionOf(side));
    if (flexion > 1e-3) {
      m_axis[elbow] = normal.normalized();
      m_rest_q[elbow] = flexion;
    } else {
      m_axis[elbow] = u0.cross(ex).normalized();
    }
  }

  // The legs hang from the pelvis by closed-form two-bone chains (legs.h), outside the dofs.
  for (std::size_t j = 0; j < kUpperJointCount; ++j)
    m_offset[j] = j == index(Joint::Foot)
                      ? skeleton.rest_W[j]
                      : Eigen::Vector3d(skeleton.rest_W[j] - skeleton.rest_W[index(m_parent[j])]);
  for (std::size_t j = 0; j < kUpperJointCount; ++j) {
    unsigned mask = 0;
    // A dof moves a joint when it belongs to a strict ancestor (own dofs rotate about it).
    for (Joint a = m_parent[j];; a = m_parent[index(a)]) {
      if (j != index(Joint::Foot))
        for (int d = 0; d < m_dof_count[index(a)]; ++d) mask |= 1u << (m_first_dof[index(a)] + d);
      if (a == Joint::Foot) break;
    }
    m_moving[j] = mask;
  }
  // The hips are rigid on the lower body (the foot's frame); knees and ankles follow their chains.
  for (Joint hip : {Joint::HipLeft, Joint::HipRight})
    m_moving[index(hip)] = (1u << dofIndex(BodyDof::FootFlexion)) | (1u << dofIndex(BodyDof::FootLateral));

  if (!(options.neck_lean >= 0.0 && options.neck_lean <= 1.0))
    throw std::invalid_argument("BodyModel: neck_lean must be a fraction in [0, 1]");
  for (int d = 0; d < kTrunkDofs; ++d)
    m_head_factor[d] = d == dofIndex(BodyDof::ThoraxTwist) ? 1.0 : options.neck_lean;
  m_neck_to_head = skeleton.rest(Joint::Head) - skeleton.rest(Joint::Neck);
  if (!(options.clavicle_elevation_ratio >= 0.0 && options.clavicle_elevation_ratio <= 0.5))
    throw std::invalid_argument("BodyModel: clavicle_elevation_ratio must be a ratio in [0, 0.5]");
  if (!(options.clavicle_onset >= 0.0 && options.clavicle_onset < M_PI))
    throw std::invalid_argument("BodyModel: clavicle_onset must be radians in [0, pi)");
  for (int s = 0; s < 2; ++s) {
    const Side side = static_cast<Side>(s);
    m_neck_to_shoulder[s] = skeleton.rest(shoulderOf(side)) - skeleton.rest(Joint::Neck);
    m_hanging_upper_arm[s] = (skeleton.rest(elbowOf(side)) - skeleton.rest(shoulderOf(side))).normalized();
  }

  if (options.layout != BodyLayout::VirtualFoot && options.layout != BodyLayout::Pelvis)
    throw std::invalid_argument("BodyModel: layout must be virtual_foot or pelvis");
  const JointLimits& lim = limits();
  for (int d = 0; d < kBodyDofs; ++d) {
    const std::string name(dofName(options.layout, d));
    if (!std::isfinite(lim.lower[d]) || !std::isfinite(lim.upper[d]) || !(lim.lower[d] < lim.upper[d]))
      throw std::invalid_argument("BodyModel: joint limits of " + name +
                                  " must be finite with lower < upper");
    if (m_rest_q[d] < lim.lower[d] || m_rest_q[d] > lim.upper[d]) {
      std::ostringstream out;
      out << "BodyModel: the calibration value " << m_rest_q[d] << " rad of " << name
          << " lies outside its limits [" << lim.lower[d] << ", " << lim.upper[d] << "]";
      throw std::invalid_argument(out.str());
    }
  }

  if (options.mass_model != BodyMassModel::FollowHierarchy && options.mass_model != BodyMassModel::Paper &&
      options.mass_model != BodyMassModel::FullBody)
    throw std::invalid_argument("BodyModel: mass_model must be follow_hierarchy, paper or full_body");
  m_mass_model = options.mass_model == BodyMassModel::Paper ? BodyMassModel::Paper : BodyMassModel::FullBody;
  if (m_mass_model == BodyMassModel::Paper) {
    const MassDistribution& m = options.mass;
    const double sum = m.lower_body + m.back + m.thorax;
    for (double f :
         {m.lower_body, m.back, m.thorax, m.lower_body_fraction, m.back_fraction, m.thorax_fraction})
      if (!(std::isfinite(f) && f >= 0.0 && f <= 1.0))
        throw std::invalid_argument("BodyModel: mass fractions and positions must lie in [0, 1]");
    if (std::abs(sum - 1.0) > 1e-9)
      throw std::invalid_argument("BodyModel: the three mass fractions must sum to 1");
  } else if (const std::string error = validateBalanceMasses(options.full_body); !error.empty()) {
    throw std::invalid_argument("BodyModel: " + error);
  }
  const bool pelvis = options.layout == BodyLayout::Pelvis;
  if (pelvis) {
    // The pelvis body always carries the whole body, legs segment by segment.
    m_mass_model = BodyMassModel::FullBody;
    if (const std::string error = validateSegmentMasses(options.segments); !error.empty())
      throw std::invalid_argument("BodyModel: " + error);
  }
  const MassPoints points = pelvis                                 ? massPoints(options.segments)
                            : m_mass_model == BodyMassModel::Paper ? massPoints(options.mass)
                                                                   : massPoints(options.full_body);
  // Calibration forward: horizontal, perpendicular to the shoulder line (the subject faces it).
  const Eigen::Vector3d across = skeleton.rest(Joint::ShoulderLeft) - skeleton.rest(Joint::ShoulderRight);
  Eigen::Vector3d forward(across.y(), -across.x(), 0.0);
  forward = forward.norm() > 1e-9 ? Eigen::Vector3d(forward.normalized()) : ex;
  m_forward_scaled = skeleton.subject_height * forward;
  m_forward = forward;
  const auto& r = skeleton.rest_W;
  m_mass_count = points.count;
  for (int i = 0; i < points.count; ++i) {
    const MassPoint& p = points.point[static_cast<std::size_t>(i)];
    // Rigid on `from`'s frame, which equals the world axes in the calibration posture.
    m_mass_carrier[i] = p.from;
    m_mass_offset[i] = p.fraction * (r[index(p.to)] - r[index(p.from)]);
    // World-fixed, as in centreOfMass(): the feet stay flat while the virtual foot tilts.
    m_mass_shift[i] = p.forward * skeleton.subject_height * forward;
    m_mass_fraction[i] = p.mass / points.total;
  }
  if (pelvis) setUpPelvis(points);

  BodyKinematics kin;
  for (int s = 0; s < 2; ++s) kin.ankle_goal_W[s] = skeleton.rest(ankleOf(static_cast<Side>(s)));
  forwardKinematics(*this, m_rest_q, kin);
  m_rest_com_xy = kin.com_W.head<2>();
}

void BodyModel::setUpPelvis(const MassPoints& points) {
  const BodyModelOptions& o = m_options;
  if (!(o.pelvis_rhythm >= 0.0 && o.pelvis_rhythm <= 3.0))
    throw std::invalid_argument(
        "BodyModel: pelvis_rhythm must lie in [0, 3] (radians of pelvis per lumbar radian)");
  if (!(o.lumbar_lateral_share >= 0.0 && o.lumbar_lateral_share <= 1.0))
    throw std::invalid_argument("BodyModel: lumbar_lateral_share must be a fraction in [0, 1]");
  if (!(o.min_leg_extension > 0.1 && o.min_leg_extension < o.max_leg_extension &&
        o.max_leg_extension < 0.9995))
    throw std::invalid_argument(
        "BodyModel: leg extensions must satisfy 0.1 < min_leg_extension < max_leg_extension < 0.9995");
  const Skeleton& k = m_skeleton;
  m_rest_pelvis = 0.5 * (k.rest(Joint::HipLeft) + k.rest(Joint::HipRight));
  m_back_from_pelvis = k.rest(Joint::Back) - m_rest_pelvis;
  const Eigen::Vector3d ey = Eigen::Vector3d::UnitY(), lateral = -Eigen::Vector3d::UnitX(),
                        ez = Eigen::Vector3d::UnitZ();
  const double lean = o.neck_lean, share = o.lumbar_lateral_share;
  const int flexion = dofIndex(BodyDof::BackFlexion), bend = dofIndex(BodyDof::SpineLateral);
  m_stages = {{{flexion, o.pelvis_rhythm, ey, lean, false},
               {flexion, 1.0, ey, lean, true},
               {bend, share, lateral, lean, true},
               {dofIndex(BodyDof::ThoraxFlexion), 1.0, ey, lean, true},
               {bend, 1.0 - share, lateral, lean, false},
               {dofIndex(BodyDof::ThoraxTwist), 1.0, ez, 1.0, true}}};
  for (int k = 0; k < kPelvisStages; ++k) {
    PelvisStage& stage = m_stages[static_cast<std::size_t>(k)];
    for (int j = k - 1; j >= 0; --j) {  // the latest equal one: any of them gives the same matrix
      const PelvisStage& earlier = m_stages[static_cast<std::size_t>(j)];
      if (earlier.dof != stage.dof || earlier.factor != stage.factor || earlier.axis != stage.axis) continue;
      if (stage.rotation_of < 0) stage.rotation_of = j;
      if (stage.head_rotation_of < 0 && earlier.head_factor == stage.head_factor) stage.head_rotation_of = j;
    }
  }
  // Which trunk dofs move each joint: the translations everything; the pelvis pitch (back
  // flexion) the back joint and the hips too; the thorax joint also the lumbar lateral bend.
  const unsigned translations = (1u << 0) | (1u << 1) | (1u << 5);
  const unsigned trunk = (1u << kTrunkDofs) - 1u;
  for (std::size_t j = 0; j < kJointCount; ++j) {
    const Joint joint = static_cast<Joint>(j);
    const unsigned arms = m_moving[j] & ~trunk;
    if (joint == Joint::Back || joint == Joint::HipLeft || joint == Joint::HipRight)
      m_moving[j] = translations | (1u << flexion);
    else if (joint == Joint::Thorax)
      m_moving[j] = translations | (1u << flexion) | (1u << bend);
    else if (isLegJoint(joint) || joint == Joint::Foot)
      m_moving[j] = 0u;  // the legs follow their chains, not a dof tree
    else
      m_moving[j] = trunk | arms;
  }
  // The calibration stance's legs are about straight; a straight two-bone leg is singular, so
  // the standing pelvis sits low enough for both legs to lie within max_leg_extension (a few
  // millimetres: the rest pelvis height).
  double drop = 0.0;
  for (int s = 0; s < 2; ++s) {
    const Side side = static_cast<Side>(s);
    const Eigen::Vector3d d = k.rest(hipOf(side)) - k.rest(ankleOf(side));
    const double longest = o.max_leg_extension * (k.thigh_length[s] + k.shank_length[s]);
    const double horizontal2 = d.head<2>().squaredNorm();
    if (d.squaredNorm() > longest * longest && horizontal2 < longest * longest)
      drop = std::max(drop, d.z() - std::sqrt(longest * longest - horizontal2));
  }
  m_rest_q[dofIndex(BodyDof::PelvisHeight)] = -drop;
  m_segment_points = points;
  for (int i = 0; i < points.count; ++i) {
    const MassPoint& p = points.point[static_cast<std::size_t>(i)];
    // Stages carrying a point rigidly: the pelvis' (back → hips) ride on the pelvis pitch, the
    // abdomen's on the back joint's frame, everything from the thorax up on all; the legs' none.
    int stages = kPelvisStages;
    if (p.from == Joint::Back) stages = isLegJoint(p.to) ? 1 : 3;
    if (isLegJoint(p.from)) stages = 0;
    m_mass_stages[static_cast<std::size_t>(i)] = stages;
  }
}

double BodyModel::armLength(Side side) const {
  const int s = static_cast<int>(side);
  return m_skeleton.upper_arm_length[s] + m_skeleton.forearm_length[s];
}

void forwardKinematics(const BodyModel& model, const BodyVector& q, BodyKinematics& kin) {
  if (model.layout() == BodyLayout::Pelvis) return detail::pelvisKinematics(model, q, kin);
  kin.q = q;
  const BodyVector& rest = model.restAngles();
  for (std::size_t j = 0; j < kUpperJointCount; ++j) {
    const Joint joint = static_cast<Joint>(j);
    Eigen::Matrix3d R;
    if (joint == Joint::Foot) {
      kin.p_W[j] = model.offset(joint);
      R.setIdentity();
    } else {
      const std::size_t parent = index(model.parent(joint));
      kin.p_W[j] = kin.p_W[parent] + kin.R_W[parent] * model.offset(joint);
      R = kin.R_W[parent];
    }
    const int first = model.firstDof(joint);
    for (int d = first; d < first + model.dofCount(joint); ++d) {
      kin.axis_W[d] = R * model.axisLocal(d);
      R = R * dofTurn(model, d, q[d] - rest[d], kin);
    }
    kin.R_W[j] = R;
  }
  // The head on its own, partly leaning chain about the neck (eyes kept level).
  Eigen::Matrix3d R_head = Eigen::Matrix3d::Identity();
  for (int d = 0; d < kTrunkDofs; ++d) {
    kin.head_axis_W[d] = R_head * model.axisLocal(d);
    R_head = R_head * rotationAbout(model.axisLocal(d), model.headDofFactor(d) * (q[d] - rest[d]));
  }
  kin.p_W[index(Joint::Head)] = kin.p_W[index(Joint::Neck)] + R_head * model.neckToHead();
  kin.R_W[index(Joint::Head)] = R_head;
  raiseClavicles(model, kin);
  // The legs hang under the rigid lower body (closed form; the hips ride on the foot's dofs).
  legPositionsUnderRigidLowerBody(model.skeleton(), kin.R_W[index(Joint::Foot)], kin.p_W);
  kin.com_W.setZero();
  for (int i = 0; i < model.massPointCount(); ++i) {
    const std::size_t carrier = index(model.massCarrier(i));
    kin.mass_W[i] = kin.p_W[carrier] + kin.R_W[carrier] * model.massOffset(i) + model.massShift(i);
    kin.com_W += model.massFraction(i) * kin.mass_W[i];
  }
}

void pointJacobian(const BodyModel& model, const BodyKinematics& kin, Joint joint, PointJacobian& J,
                   ClavicleColumns clavicle) {
  if (model.layout() == BodyLayout::Pelvis)
    return detail::pelvisPointJacobian(model, kin, joint, J, clavicle);
  const unsigned moving = model.dofsMoving(joint);
  const Eigen::Vector3d& p = kin.position(joint);
  for (int d = 0; d < kBodyDofs; ++d) {
    if (moving & (1u << d))
      J.col(d) = kin.axis_W[d].cross(p - kin.position(model.jointOfDof(d)));
    else
      J.col(d).setZero();
  }
  if (joint == Joint::Head) addHeadChain(model, kin, p, 1.0, J);
  if (clavicle == ClavicleColumns::Exact) addClavicleColumns(kin, joint, 1.0, J);
}

void comJacobian(const BodyModel& model, const BodyKinematics& kin, PointJacobian& J) {
  if (model.layout() == BodyLayout::Pelvis) return detail::pelvisComJacobian(model, kin, J);
  // Column d = a_d × Σ_i m_i (c_i − pivot_d) over the mass points d moves: accumulate the moved
  // mass and its first moment per dof, then one cross product per dof (8 points, 15 dofs).
  std::array<Eigen::Vector3d, kBodyDofs> moment;
  std::array<double, kBodyDofs> mass{};
  for (auto& m : moment) m.setZero();
  for (int i = 0; i < model.massPointCount(); ++i) {
    const Joint carrier = model.massCarrier(i);
    // The mass point rides on its carrier's frame, so the carrier's own dofs move it too.
    unsigned moving =
        model.dofsMoving(carrier) | (((1u << model.dofCount(carrier)) - 1u) << model.firstDof(carrier));
    const double m = model.massFraction(i);
    // The world-fixed shift does not turn with the dofs.
    const Eigen::Vector3d rigid = kin.mass_W[i] - model.massShift(i);
    while (moving != 0u) {
      const int d = __builtin_ctz(moving);
      moving &= moving - 1u;
      moment[d] += m * rigid;
      mass[d] += m;
    }
  }
  for (int d = 0; d < kBodyDofs; ++d)
    J.col(d) = kin.axis_W[d].cross(moment[d] - mass[d] * kin.position(model.jointOfDof(d)));
  for (int i = 0; i < model.massPointCount(); ++i)
    if (model.massCarrier(i) == Joint::Head)
      addHeadChain(model, kin, kin.mass_W[i] - model.massShift(i), model.massFraction(i), J);
    else
      addClavicleColumns(kin, model.massCarrier(i), model.massFraction(i), J);
}

void fillPosture(const BodyModel& model, const BodyKinematics& kin, Posture& posture) {
  posture.solver = SolverKind::Numeric;
  posture.valid = true;
  for (std::size_t j = 0; j < kUpperJointCount; ++j) {
    posture.p_W[j] = kin.p_W[j];
    posture.R_W[j] = Eigen::Quaterniond(kin.R_W[j]);
  }
  if (model.layout() == BodyLayout::Pelvis) {
    for (std::size_t j = kUpperJointCount; j < kJointCount; ++j) posture.p_W[j] = kin.p_W[j];
    setLegOrientations(model.skeleton(), kin.R_pelvis, {kin.pelvis_yaw, kin.pelvis_yaw}, posture);
  } else {
    placeLegsUnderRigidLowerBody(model.skeleton(), kin.R_W[index(Joint::Foot)], posture);
  }
  posture.com_W = kin.com_W;
}

}  // namespace reachlab::ik
