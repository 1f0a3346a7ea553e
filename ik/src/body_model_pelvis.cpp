// The Pelvis layout of the numeric body (BodyLayout::Pelvis): forward kinematics and analytic
// Jacobians of a floating pelvis with closed-form legs. The VirtualFoot layout is body_model.cpp.
#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>

#include "body_model_detail.h"
#include "reachlab/ik/body_model.h"
#include "reachlab/ik/legs.h"

namespace reachlab::ik {
namespace detail {

void pelvisKinematics(const BodyModel& model, const BodyVector& q, BodyKinematics& kin) {
  const Eigen::Vector3d ez = Eigen::Vector3d::UnitZ();
  kin.q = q;
  const Skeleton& skeleton = model.skeleton();
  const Eigen::Vector3d& mid = model.restPelvis();
  kin.pelvis_W = mid + Eigen::Vector3d(q[dofIndex(BodyDof::PelvisForward)], q[dofIndex(BodyDof::PelvisLeft)],
                                       q[dofIndex(BodyDof::PelvisHeight)]);
  for (int d : {0, 1, 5}) kin.axis_W[d].setZero();  // translations turn nothing
  // The trunk's rotation stages in order (PelvisStage): pelvis pitch about the hips, lumbar
  // flexion and lateral bend at the back joint, thoracic flexion, lateral bend and twist at the
  // thorax joint. The head's own chain takes head_factor of each (eyes kept level).
  BodyKinematics::HeadingTurn& heading = kin.heading_turn;
  if (std::memcmp(&heading.yaw, &kin.pelvis_yaw, sizeof heading.yaw) != 0) {
    heading.R = rotationAbout(ez, kin.pelvis_yaw);
    heading.forward = Eigen::Vector3d(std::cos(kin.pelvis_yaw), std::sin(kin.pelvis_yaw), 0.0);
    heading.yaw = kin.pelvis_yaw;
  }
  const Eigen::Matrix3d& yaw = heading.R;
  Eigen::Matrix3d R = yaw;
  Eigen::Matrix3d R_head = R;
  // Each stage's own rotation, and the head chain's; a stage turning like an earlier one
  // (PelvisStage::rotation_of) takes its matrix instead of another sine and cosine.
  std::array<Eigen::Matrix3d, kPelvisStages> turn, head_turn;
  const auto stage = [&](int k, const Eigen::Vector3d& pivot) {
    const PelvisStage& st = model.pelvisStage(k);
    const double angle = st.factor * q[st.dof];
    kin.stage_axis_W[k] = R * st.axis;
    kin.stage_pivot_W[k] = pivot;
    if (st.primary) kin.axis_W[st.dof] = kin.stage_axis_W[k];
    turn[k] = st.rotation_of >= 0 ? turn[st.rotation_of] : rotationAbout(st.axis, angle);
    R = R * turn[k];
    kin.head_stage_axis_W[k] = R_head * st.axis;
    head_turn[k] = st.head_factor == 1.0      ? turn[k]
                   : st.head_rotation_of >= 0 ? head_turn[st.head_rotation_of]
                                              : rotationAbout(st.axis, st.head_factor * angle);
    R_head = R_head * head_turn[k];
  };
  stage(0, kin.pelvis_W);
  kin.R_pelvis = R;
  kin.p_W[index(Joint::Back)] = kin.pelvis_W + R * model.restBackFromPelvis();
  for (Side side : {Side::Left, Side::Right})
    kin.p_W[index(hipOf(side))] = kin.pelvis_W + R * (skeleton.rest(hipOf(side)) - mid);
  stage(1, kin.position(Joint::Back));
  stage(2, kin.position(Joint::Back));
  kin.R_W[index(Joint::Back)] = R;
  kin.p_W[index(Joint::Thorax)] = kin.position(Joint::Back) + R * model.offset(Joint::Thorax);
  for (int k = 3; k < kPelvisStages; ++k) stage(k, kin.position(Joint::Thorax));
  kin.R_W[index(Joint::Thorax)] = R;
  for (Joint joint : {Joint::Neck, Joint::ShoulderLeft, Joint::ShoulderRight, Joint::ElbowLeft,
                      Joint::ElbowRight, Joint::WristLeft, Joint::WristRight})
    placeTreeJoint(model, q, joint, kin);
  kin.p_W[index(Joint::Head)] = kin.position(Joint::Neck) + R_head * model.neckToHead();
  kin.R_W[index(Joint::Head)] = R_head;
  raiseClavicles(model, kin);
  // The legs: two-bone chains from the hips to the ankles, the knees forward of the pelvis.
  const Eigen::Vector3d& forward = heading.forward;
  Eigen::Vector3d foot = Eigen::Vector3d::Zero();
  for (int s = 0; s < 2; ++s) {
    const Side side = static_cast<Side>(s);
    const LegChain leg = solveLeg(kin.position(hipOf(side)), kin.ankle_goal_W[s], skeleton.thigh_length[s],
                                  skeleton.shank_length[s], forward, &kin.knee_jacobian[s]);
    kin.p_W[index(kneeOf(side))] = leg.knee;
    kin.p_W[index(ankleOf(side))] = leg.ankle;
    kin.leg_out_of_reach[s] = leg.out_of_reach;
    foot += 0.5 * leg.ankle;
  }
  foot.z() = 0.0;
  kin.p_W[index(Joint::Foot)] = foot;
  kin.R_W[index(Joint::Foot)] = yaw;
  kin.com_W.setZero();
  for (int i = 0; i < model.massPointCount(); ++i) {
    const MassPoint& m = model.segmentMassPoint(i);
    const Eigen::Vector3d& from = kin.position(m.from);
    kin.mass_W[i] = from + m.fraction * (kin.position(m.to) - from) + model.massShift(i);
    kin.com_W += model.massFraction(i) * kin.mass_W[i];
  }
}

// How many of the stages (in order) move a joint's position: the back joint and the hips ride
// on the pelvis (stage 0), the thorax joint on the pelvis and lumbar stages, everything from the
// neck up on all six.
int stagesMoving(Joint joint) {
  if (joint == Joint::Back || joint == Joint::HipLeft || joint == Joint::HipRight) return 1;
  if (joint == Joint::Thorax) return 3;
  return kPelvisStages;
}

void pelvisPointJacobian(const BodyModel& model, const BodyKinematics& kin, Joint joint, PointJacobian& J,
                         ClavicleColumns clavicle) {
  const Eigen::Vector3d& p = kin.position(joint);
  J.setZero();
  J(0, dofIndex(BodyDof::PelvisForward)) = 1.0;
  J(1, dofIndex(BodyDof::PelvisLeft)) = 1.0;
  J(2, dofIndex(BodyDof::PelvisHeight)) = 1.0;
  const int stages = stagesMoving(joint);
  for (int k = 0; k < stages; ++k) {
    const PelvisStage& stage = model.pelvisStage(k);
    J.col(stage.dof) += stage.factor * kin.stage_axis_W[k].cross(p - kin.stage_pivot_W[k]);
  }
  const unsigned moving = model.dofsMoving(joint);
  for (int d = kTrunkDofs; d < kBodyDofs; ++d)
    if (moving & (1u << d)) J.col(d) = kin.axis_W[d].cross(p - kin.position(model.jointOfDof(d)));
  if (joint == Joint::Head) addPelvisHeadChain(model, kin, p, 1.0, J);
  if (clavicle == ClavicleColumns::Exact) addClavicleColumns(kin, joint, 1.0, J);
}

void addPelvisHeadChain(const BodyModel& model, const BodyKinematics& kin, const Eigen::Vector3d& x,
                        double weight, PointJacobian& J) {
  const Eigen::Vector3d lever = x - kin.position(Joint::Neck);
  for (int k = 0; k < kPelvisStages; ++k) {
    const PelvisStage& stage = model.pelvisStage(k);
    J.col(stage.dof) += weight * stage.factor *
                        (stage.head_factor * kin.head_stage_axis_W[k] - kin.stage_axis_W[k]).cross(lever);
  }
}

void pelvisComJacobian(const BodyModel& model, const BodyKinematics& kin, PointJacobian& J) {
  // Per stage, the mass it turns and that mass's first moment; per arm dof the same. The legs'
  // thighs and shanks follow their hips through the two-bone chain (knee_jacobian); the feet
  // stand on the fixed ankles.
  std::array<Eigen::Vector3d, kPelvisStages> stage_moment;
  std::array<double, kPelvisStages> stage_mass{};
  std::array<Eigen::Vector3d, kBodyDofs> arm_moment;
  std::array<double, kBodyDofs> arm_mass{};
  for (auto& m : stage_moment) m.setZero();
  for (auto& m : arm_moment) m.setZero();
  double rigid_mass = 0.0;
  std::array<Eigen::Matrix3d, 2> leg_gain;  // d (thigh + shank mass moment) / d hip, per side
  for (auto& g : leg_gain) g.setZero();
  for (int i = 0; i < model.massPointCount(); ++i) {
    const MassPoint& point = model.segmentMassPoint(i);
    const double m = model.massFraction(i);
    if (isLegJoint(point.from) || isLegJoint(point.to)) {
      if (point.from == Joint::Back) {  // the pelvis' own mass (back → hip), rigid on it
        rigid_mass += m;
        stage_moment[0] += m * kin.mass_W[i];
        stage_mass[0] += m;
        continue;
      }
      const Side side =
          point.from == Joint::HipLeft || point.from == Joint::KneeLeft || point.from == Joint::AnkleLeft
              ? Side::Left
              : Side::Right;
      const Eigen::Matrix3d& K = kin.knee_jacobian[static_cast<int>(side)];
      const double f = point.fraction;
      if (point.from == hipOf(side))  // thigh: hip + f (knee - hip)
        leg_gain[static_cast<int>(side)] += m * ((1.0 - f) * Eigen::Matrix3d::Identity() + f * K);
      else if (point.from == kneeOf(side))  // shank: knee + f (ankle - knee)
        leg_gain[static_cast<int>(side)] += m * (1.0 - f) * K;
      continue;  // the foot rests on its ankle
    }
    rigid_mass += m;
    const int stages = model.massStages(i);
    for (int k = 0; k < stages; ++k) {
      stage_moment[k] += m * kin.mass_W[i];
      stage_mass[k] += m;
    }
    unsigned moving = model.dofsMoving(point.from) |
                      (((1u << model.dofCount(point.from)) - 1u) << model.firstDof(point.from));
    moving &= ~((1u << kTrunkDofs) - 1u);
    while (moving != 0u) {
      const int d = __builtin_ctz(moving);
      moving &= moving - 1u;
      arm_moment[d] += m * kin.mass_W[i];
      arm_mass[d] += m;
    }
  }
  J.setZero();
  J(0, dofIndex(BodyDof::PelvisForward)) = rigid_mass;
  J(1, dofIndex(BodyDof::PelvisLeft)) = rigid_mass;
  J(2, dofIndex(BodyDof::PelvisHeight)) = rigid_mass;
  for (int k = 0; k < kPelvisStages; ++k) {
    const PelvisStage& stage = model.pelvisStage(k);
    J.col(stage.dof) +=
        stage.factor * kin.stage_axis_W[k].cross(stage_moment[k] - stage_mass[k] * kin.stage_pivot_W[k]);
  }
  for (int d = kTrunkDofs; d < kBodyDofs; ++d)
    J.col(d) = kin.axis_W[d].cross(arm_moment[d] - arm_mass[d] * kin.position(model.jointOfDof(d)));
  for (int s = 0; s < 2; ++s) {
    const Side side = static_cast<Side>(s);
    const Eigen::Matrix3d& G = leg_gain[s];
    J.col(dofIndex(BodyDof::PelvisForward)) += G.col(0);
    J.col(dofIndex(BodyDof::PelvisLeft)) += G.col(1);
    J.col(dofIndex(BodyDof::PelvisHeight)) += G.col(2);
    const PelvisStage& pitch = model.pelvisStage(0);
    J.col(pitch.dof) +=
        G * (pitch.factor * kin.stage_axis_W[0].cross(kin.position(hipOf(side)) - kin.stage_pivot_W[0]));
  }
  for (int i = 0; i < model.massPointCount(); ++i) {
    const MassPoint& point = model.segmentMassPoint(i);
    if (point.from == Joint::Head)
      addPelvisHeadChain(model, kin, kin.mass_W[i] - model.massShift(i), model.massFraction(i), J);
    else if (!isLegJoint(point.from) && !isLegJoint(point.to))
      addClavicleColumns(kin, point.from, model.massFraction(i), J);
  }
}

}  // namespace detail
}  // namespace reachlab::ik
