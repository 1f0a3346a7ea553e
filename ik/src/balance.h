// The balance task of the numeric IK (CoM over the foot), shared by the tracking PIK and the
// reach predictor so both keep a body standing the same way.
#pragma once

#include <Eigen/Core>

#include "reachlab/ik/body_model.h"

namespace reachlab::ik {

// Calibration CoM (x, y) minus the current one. With whole-body masses the stance leaves the
// CoM free sideways within `lateral_tolerance` metres of its calibration point (a standing
// stance is wide); forward it stays strict (the feet are short).
Eigen::Vector2d balanceError(const BodyModel& model, const BodyKinematics& kin, double lateral_tolerance);
// The same toward another CoM (x, y) target (the tracking PIK's, from the feet and the measured
// CoG: support.h).
Eigen::Vector2d balanceError(const BodyModel& model, const BodyKinematics& kin,
                             const Eigen::Vector2d& target_xy, double lateral_tolerance);

// The balance task's Jacobian: the CoM's horizontal rows with the arms' columns left out. The
// arms' mass is in the CoM, but the task moves the lower body and trunk only: at the top
// priority the arm columns let balance swing a free arm as a counterweight, and in the
// projector they lock the elbow swivel whenever the trunk is held (see pik_solver.cpp).
// `scratch` receives the full CoM Jacobian.
Eigen::Matrix<double, 2, kBodyDofs> balanceJacobian(const BodyModel& model, const BodyKinematics& kin,
                                                    PointJacobian& scratch);

}  // namespace reachlab::ik
