#include "reachlab/widgets/posture_comparison.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "reachlab/ik/comparison_metrics.h"

namespace reachlab::widgets {
namespace {

// Metres from the shoulder–wrist axis: nearer, the arm is almost straight and a few mm of elbow
// position swing the angle by tens of degrees (two elbows 12 mm apart read 180 deg at 6 mm).
constexpr double kStraightArm = 0.03;

}  // namespace

PostureDisagreement comparePostures(const ik::Posture& a, const ik::Posture& n) {
  PostureDisagreement d;
  if (!a.valid || !n.valid) return d;
  d.valid = true;
  for (ik::Side side : {ik::Side::Left, ik::Side::Right}) {
    const auto s = static_cast<std::size_t>(side);
    d.elbow_distance[s] = (a.position(ik::elbowOf(side)) - n.position(ik::elbowOf(side))).norm();
    d.wrist_distance[s] = (a.position(ik::wristOf(side)) - n.position(ik::wristOf(side))).norm();
    // ik's metric, the one `evaluate` prints (from the geometry: only the analytic solver
    // reports a swivel of its own, in its own parameterisation; the PIK leaves 0).
    d.swivel_difference[s] =
        ik::swivelDifference(a, n, side, kStraightArm).value_or(std::numeric_limits<double>::quiet_NaN());
  }
  // ik's trunk metric, as `evaluate` compares postures (0 when an axis is degenerate).
  const ik::TrunkAngleDifference trunk = ik::trunkAngleDifference(a, n).value_or(ik::TrunkAngleDifference{});
  d.trunk_axis_angle = trunk.longitudinal;
  d.shoulder_line_angle = trunk.lateral;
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
