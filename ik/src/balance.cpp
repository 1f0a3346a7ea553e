#include "balance.h"

#include <cmath>

namespace reachlab::ik {

Eigen::Vector2d balanceError(const BodyModel& model, const BodyKinematics& kin, double lateral_tolerance) {
  return balanceError(model, kin, model.restComXY(), lateral_tolerance);
}

Eigen::Vector2d balanceError(const BodyModel& model, const BodyKinematics& kin,
                             const Eigen::Vector2d& target_xy, double lateral_tolerance) {
  Eigen::Vector2d e = target_xy - kin.com_W.head<2>();
  if (lateral_tolerance > 0.0 && model.massModel() == BodyMassModel::FullBody) {
    const Eigen::Vector2d forward = model.forwardScaled().head<2>().normalized();
    const Eigen::Vector2d lateral(-forward.y(), forward.x());
    const double side = lateral.dot(e);
    const double outside =
        std::abs(side) > lateral_tolerance ? side - std::copysign(lateral_tolerance, side) : 0.0;
    e += (outside - side) * lateral;
  }
  return e;
}

Eigen::Matrix<double, 2, kBodyDofs> balanceJacobian(const BodyModel& model, const BodyKinematics& kin,
                                                    PointJacobian& scratch) {
  comJacobian(model, kin, scratch);
  Eigen::Matrix<double, 2, kBodyDofs> J = scratch.topRows<2>();
  for (Side side : {Side::Left, Side::Right}) {
    J.middleCols<3>(dofIndex(shoulderFlexionOf(side))).setZero();
    J.col(dofIndex(elbowFlexionOf(side))).setZero();
  }
  return J;
}

}  // namespace reachlab::ik
