// The ReachLab PIK's thorax facing task: the twist toward two-handed work in front, only while
// the hands mirror each other across the trunk. The rest of PikSolver is pik_solver.cpp.
#include <cmath>

#include "hand_symmetry.h"
#include "reachlab/ik/pik_solver.h"

namespace reachlab::ik {

void PikSolver::facingError(const EffectorGoals& goals, double& sum) {
  if (m_facing_task < 0) return;
  const double weight = facingWeight(goals);
  m_ik.setActive(m_facing_task, weight > 0.0);
  if (weight > 0.0) {
    const Eigen::Vector3d forward = m_kin.R_W[index(Joint::Thorax)].col(0);
    const double e = std::remainder(m_facing_yaw - std::atan2(forward.y(), forward.x()), 2.0 * M_PI);
    m_ik.error(m_facing_task)[0] = weight * e;
    sum += std::abs(weight * e);  // a preference: in the stall test, not in convergence
  }
}

double PikSolver::facingWeight(const EffectorGoals& goals) {
  if (!goals.wrist_left_W || !goals.wrist_right_W) return 0.0;
  const PikFacingSettings& f = m_settings.facing;
  const Eigen::Vector2d across = (*goals.wrist_left_W - *goals.wrist_right_W).head<2>();
  const double separation = across.norm();
  if (!(separation >= f.min_separation)) return 0.0;
  // Facing direction: the horizontal perpendicular of right → left hand, pointing forward
  // (+x when the hands are side by side in front of a subject facing the cameras).
  const Eigen::Vector2d facing(across.y() / separation, -across.x() / separation);
  // "In front" along the thorax's current forward axis: a hand hanging at the side of a
  // subject who reaches with the other one is not in front, whatever the hands' line says.
  const Eigen::Vector3d thorax_x = m_kin.R_W[index(Joint::Thorax)].col(0);
  const Eigen::Vector2d ahead = thorax_x.head<2>().normalized();
  const Eigen::Vector2d neck = m_kin.position(Joint::Neck).head<2>();
  const double forward = std::min((goals.wrist_left_W->head<2>() - neck).dot(ahead),
                                  (goals.wrist_right_W->head<2>() - neck).dot(ahead));
  if (!(forward > f.min_forward)) return 0.0;
  // Crossed hands (the left one right of the right one, as when both reach to the face) turn
  // the hands' line around, and its perpendicular points behind the subject: following it
  // twisted the thorax toward its limit (shoulders 77 mm off on hands-cross-face, true goals).
  // The line is trusted only while it faces within 60° of the thorax, fading in up to 45°.
  const double alignment = facing.dot(ahead);
  constexpr double kMinAlignment = 0.5, kFullAlignment = 0.7071;
  if (!(alignment > kMinAlignment)) return 0.0;
  // One hand reaching past the other (one far across a deep bench, the other on its near edge)
  // draws a hands' line that no turn of the trunk faces: on reach-deep-bench (seed 1) it asked
  // for 41 degrees, the shoulders' line turned 20 and the shoulders were 124 / 64 mm off at the
  // reach (with this test: 9 degrees, 49 / 24 mm). The analytic's twist is gated by the same
  // mirror test (paper §5.1).
  const double bimanual =
      f.symmetry_scale > 0.0
          ? detail::bimanualWeight(
                detail::handAsymmetry(*goals.wrist_left_W, *goals.wrist_right_W, m_kin.position(Joint::Head),
                                      m_kin.R_W[index(Joint::Thorax)].col(2)),
                f.symmetry_scale)
          : 1.0;
  m_facing_yaw = std::atan2(facing.y(), facing.x());
  const auto smoothstep = [](double x) {  // no jump when a hand comes forward or turns the line
    x = std::min(1.0, x);
    return x * x * (3.0 - 2.0 * x);
  };
  return bimanual * smoothstep((forward - f.min_forward) / (f.full_forward - f.min_forward)) *
         smoothstep((alignment - kMinAlignment) / (kFullAlignment - kMinAlignment));
}

}  // namespace reachlab::ik
