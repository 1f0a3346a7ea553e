// Shared pieces of the two body layouts' kinematics (body_model.cpp: VirtualFoot,
// body_model_pelvis.cpp: Pelvis). Internal to reachlab::ik.
#pragma once

#include <Eigen/Core>
#include <cmath>

#include "reachlab/ik/body_model.h"

namespace reachlab::ik::detail {

// Rotation about a unit axis (Rodrigues), cheaper than going through AngleAxis. Inline: the
// kinematics calls it a dozen times per pass.
inline Eigen::Matrix3d rotationAbout(const Eigen::Vector3d& u, double angle) {
  const double c = std::cos(angle), s = std::sin(angle), t = 1.0 - c;
  Eigen::Matrix3d R;
  R << t * u.x() * u.x() + c, t * u.x() * u.y() - s * u.z(), t * u.x() * u.z() + s * u.y(),
      t * u.x() * u.y() + s * u.z(), t * u.y() * u.y() + c, t * u.y() * u.z() - s * u.x(),
      t * u.x() * u.z() - s * u.y(), t * u.y() * u.z() + s * u.x(), t * u.z() * u.z() + c;
  return R;
}
// Dof d's own rotation about its local axis by `angle`, from kin.dof_turn when axis and angle
// are those it holds (bit for bit), else computed and stored there.
const Eigen::Matrix3d& dofTurn(const BodyModel& model, int dof, double angle, BodyKinematics& kin);
// One joint of the tree below the thorax (neck, shoulders, elbows, wrists): position from its
// parent, its own dofs' axes and frame.
void placeTreeJoint(const BodyModel& model, const BodyVector& q, Joint joint, BodyKinematics& kin);
// The shoulder girdle's rhythm on the kinematics (see body_model.cpp).
void raiseClavicles(const BodyModel& model, BodyKinematics& kin);
void addClavicleColumns(const BodyKinematics& kin, Joint joint, double weight, PointJacobian& J);

// The Pelvis layout (body_model_pelvis.cpp).
void pelvisKinematics(const BodyModel& model, const BodyVector& q, BodyKinematics& kin);
void pelvisPointJacobian(const BodyModel& model, const BodyKinematics& kin, Joint joint, PointJacobian& J,
                         ClavicleColumns clavicle);
void pelvisComJacobian(const BodyModel& model, const BodyKinematics& kin, PointJacobian& J);
void addPelvisHeadChain(const BodyModel& model, const BodyKinematics& kin, const Eigen::Vector3d& x,
                        double weight, PointJacobian& J);
int stagesMoving(Joint joint);

}  // namespace reachlab::ik::detail
