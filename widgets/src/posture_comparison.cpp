#include "reachlab/widgets/posture_comparison.h"

#include <algorithm>
#include <cmath>

namespace reachlab::widgets {
namespace {

double angleBetween(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  const double na = a.norm(), nb = b.norm();
  if (na < 1e-12 || nb < 1e-12) return 0.0;
  return std::atan2(a.cross(b).norm(), a.dot(b));
}

// Wrapped to [0, pi]: swivel angles are angles on a circle.
double angleDifference(double a, double b) {
  const double d = std::remainder(a - b, 2.0 * 3.14159265358979323846);
  return std::abs(d);
}

}  // namespace

PostureDisagreement comparePostures(const ik::Posture& a, const ik::Posture& n) {
  PostureDisagreement d;
  if (!a.valid || !n.valid) return d;
  d.valid = true;
  for (ik::Side side : {ik::Side::Left, ik::Side::Right}) {
    const auto s = static_cast<std::size_t>(side);
    d.elbow_distance[s] = (a.position(ik::elbowOf(side)) - n.position(ik::elbowOf(side))).norm();
    d.wrist_distance[s] = (a.position(ik::wristOf(side)) - n.position(ik::wristOf(side))).norm();
    d.swivel_difference[s] = angleDifference(a.stats.swivel_angle[s], n.stats.swivel_angle[s]);
  }
  using ik::Joint;
  d.trunk_axis_angle = angleBetween(a.position(Joint::Neck) - a.position(Joint::Back),
                                    n.position(Joint::Neck) - n.position(Joint::Back));
  d.shoulder_line_angle = angleBetween(a.position(Joint::ShoulderRight) - a.position(Joint::ShoulderLeft),
                                       n.position(Joint::ShoulderRight) - n.position(Joint::ShoulderLeft));
  return d;
}

std::optional<double> wristError(const ik::Posture& posture, const ik::EffectorGoals& goals,
                                 const std::optional<pipeline::GroundTruth>& truth) {
  if (!posture.valid) return std::nullopt;
  std::optional<double> worst;
  for (ik::Side side : {ik::Side::Left, ik::Side::Right}) {
    const ik::Joint wrist = ik::wristOf(side);
    std::optional<Eigen::Vector3d> reference;
    if (truth)
      reference = truth->p_W[ik::index(wrist)];
    else
      reference = side == ik::Side::Left ? goals.wrist_left_W : goals.wrist_right_W;
    if (!reference) continue;
    const double e = (posture.position(wrist) - *reference).norm();
    worst = worst ? std::max(*worst, e) : e;
  }
  return worst;
}

}  // namespace reachlab::widgets
