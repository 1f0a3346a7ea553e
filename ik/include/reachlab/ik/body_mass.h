// Whole-body centre of mass from joint positions alone, with the numeric body's mass
// distribution (paper §6.1), so the analytic solver's CoM is comparable with the PIK's and truth.
#pragma once

#include <Eigen/Core>
#include <array>

#include "reachlab/ik/body_model.h"
#include "reachlab/ik/joints.h"

namespace reachlab::ik {

// p_W: joint centres, world frame, metres, indexed by Joint; only foot, back, thorax and neck
// are read. The mass points lie along foot→back, back→thorax, thorax→neck at the distribution's
// fractions (the same points BodyModel attaches rigidly to those segments). Masses are
// normalised by their sum. No allocation, never throws.
Eigen::Vector3d centreOfMass(const std::array<Eigen::Vector3d, kJointCount>& p_W,
                             const MassDistribution& masses = {});

}  // namespace reachlab::ik
