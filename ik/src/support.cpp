#include "reachlab/ik/support.h"

#include <algorithm>
#include <cmath>

namespace reachlab::ik {
namespace {

double cross2(const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  return a.x() * b.y() - a.y() * b.x();
}

// Heading of the horizontal perpendicular of right → left ankle (forward for a subject facing
// +x with the left foot at +y).
double lineHeading(const Eigen::Vector3d& left, const Eigen::Vector3d& right) {
  const Eigen::Vector2d across = (left - right).head<2>();
  return std::atan2(-across.x(), across.y());
}

}  // namespace

FeetState FeetState::standing(const Skeleton& skeleton) {
  FeetState feet;
  for (int s = 0; s < 2; ++s) feet.ankle_W[s] = skeleton.rest(ankleOf(static_cast<Side>(s)));
  return feet;
}

void FeetState::update(const Skeleton& skeleton, const EffectorGoals& goals) {
  std::array<bool, 2> has_yaw{};
  for (int s = 0; s < 2; ++s) {
    const std::optional<FootGoal>& goal = goals.foot(s);
    if (!goal) continue;
    ankle_W[s] = goal->ankle_W;
    planted[s] = goal->planted;
    heel_lift[s] = goal->heel_lift;
    if (goal->yaw) {
      yaw[s] = *goal->yaw;
      has_yaw[s] = true;
    }
  }
  if (has_yaw[0] && has_yaw[1]) {
    pelvis_yaw = std::atan2(std::sin(yaw[0]) + std::sin(yaw[1]), std::cos(yaw[0]) + std::cos(yaw[1]));
  } else if ((ankle_W[0] - ankle_W[1]).head<2>().norm() > 0.05) {
    const double rest = lineHeading(skeleton.rest(Joint::AnkleLeft), skeleton.rest(Joint::AnkleRight));
    pelvis_yaw = std::remainder(lineHeading(ankle_W[0], ankle_W[1]) - rest, 2.0 * M_PI);
  }
  pelvis_yaw = std::clamp(pelvis_yaw, -kMaxPelvisYaw, kMaxPelvisYaw);
  for (int s = 0; s < 2; ++s)
    if (!has_yaw[s]) yaw[s] = pelvis_yaw;
}

double SupportPolygon::depth(const Eigen::Vector2d& p) const {
  if (count == 0) return -1e9;
  if (count == 1) return -(p - vertex[0]).norm();
  double inside = 1e9;
  for (int i = 0; i < count; ++i) {
    const Eigen::Vector2d& a = vertex[i];
    const Eigen::Vector2d& b = vertex[(i + 1) % count];
    const Eigen::Vector2d edge = b - a;
    const double length = edge.norm();
    if (length < 1e-12) continue;
    inside = std::min(inside, cross2(edge, p - a) / length);
  }
  if (count == 2) return -std::abs(inside);
  return inside;
}

Eigen::Vector2d headingDirection(double yaw) {
  return Eigen::Vector2d(std::cos(yaw), std::sin(yaw));
}

Eigen::Vector2d ForwardLead::apply(const Eigen::Vector2d& target, const SupportPolygon& support, double yaw,
                                   double margin) {
  const Eigen::Vector2d forward = headingDirection(yaw);
  const Eigen::Vector2d led = support.clamp(target + shift * forward, margin);
  shift = (led - target).dot(forward);
  return led;
}

Eigen::Vector2d SupportPolygon::centroid() const {
  Eigen::Vector2d c = Eigen::Vector2d::Zero();
  for (int i = 0; i < count; ++i) c += vertex[i];
  return count > 0 ? Eigen::Vector2d(c / count) : c;
}

Eigen::Vector2d SupportPolygon::clamp(const Eigen::Vector2d& p, double margin) const {
  if (count < 3 || depth(p) >= margin) return count < 3 && count > 0 ? centroid() : p;
  const Eigen::Vector2d c = centroid();
  if (depth(c) < margin) return c;
  // Depth is concave along a line through a convex polygon: bisect [c, p] for the point `margin`
  // deep nearest to p.
  double inside = 0.0, outside = 1.0;
  for (int i = 0; i < 30; ++i) {
    const double t = 0.5 * (inside + outside);
    (depth(c + t * (p - c)) >= margin ? inside : outside) = t;
  }
  return c + inside * (p - c);
}

FootSupportSpan footSupportSpan(double heel_lift, const FootPrint& print) {
  if (!(heel_lift > 0.0)) return {-print.heel, print.toe};
  // The ankle turns about the ball: flat it stands `ball` behind and `ankle_height` above it;
  // raised, its horizontal distance behind the ball shrinks to ball cos - height sin.
  const double ankle_to_ball = print.ball * std::cos(heel_lift) - print.ankle_height * std::sin(heel_lift);
  return {ankle_to_ball, ankle_to_ball + print.toe - print.ball};
}

double heelLiftForRise(double rise, double subject_height, double ankle_height, const FootPrint& print) {
  if (!(rise > 0.0)) return 0.0;
  // The ankle, `ball` behind and ankle_height above the ball, turns about it:
  // height(θ) = ρ sin(θ + φ) with ρ the ankle's distance from the ball and φ its flat angle.
  const double ball = print.ball * subject_height;
  const double rho = std::hypot(ball, ankle_height), phi = std::atan2(ankle_height, ball);
  const double s = std::min(1.0, (ankle_height + rise) / rho);
  return std::clamp(std::asin(s) - phi, 0.0, kMaxHeelLift);
}

Eigen::Vector3d raisedAnkle(const Eigen::Vector3d& flat_ankle_W, const Eigen::Vector3d& forward,
                            double heel_lift, double subject_height, double ankle_height,
                            const FootPrint& print) {
  const double ball = print.ball * subject_height;
  const double c = std::cos(heel_lift), sn = std::sin(heel_lift);
  // Ball-relative: flat (-ball, ankle_height) along (forward, up); turned heel-up by heel_lift.
  const double along = ball - (ball * c - ankle_height * sn);
  const double up = ball * sn + ankle_height * c - ankle_height;
  return flat_ankle_W + along * forward + up * Eigen::Vector3d::UnitZ();
}

bool onTheBalls(const FeetState& feet) {
  for (int s = 0; s < 2; ++s)
    if (feet.supports(s) && feet.heel_lift[s] > 0.0) return true;
  return false;
}

Eigen::Vector2d overTheBalls(const FeetState& feet, const Eigen::Vector2d& target, double subject_height,
                             const FootPrint& print) {
  if (!onTheBalls(feet)) return target;
  const Eigen::Vector2d forward(std::cos(feet.pelvis_yaw), std::sin(feet.pelvis_yaw));
  double middle = 0.0;
  int n = 0;
  for (int s = 0; s < 2; ++s) {
    if (!feet.supports(s)) continue;
    const FootSupportSpan span = footSupportSpan(feet.heel_lift[s], print);
    const Eigen::Vector2d foot_forward(std::cos(feet.yaw[s]), std::sin(feet.yaw[s]));
    const Eigen::Vector2d centre =
        feet.ankle_W[s].head<2>() + 0.5 * (span.from + span.to) * subject_height * foot_forward;
    middle += centre.dot(forward);
    ++n;
  }
  middle /= n;
  return target + (middle - target.dot(forward)) * forward;
}

SupportPolygon supportPolygon(const FeetState& feet, double subject_height, const FootPrint& print) {
  // Four corners per supporting foot (both when none is planted: the body still stands on them).
  std::array<Eigen::Vector2d, 8> points;
  int n = 0;
  for (int s = 0; s < 2; ++s) {
    if (!feet.supports(s)) continue;
    const double c = std::cos(feet.yaw[s]), sn = std::sin(feet.yaw[s]);
    const Eigen::Vector2d forward(c, sn), left(-sn, c);
    const Eigen::Vector2d ankle = feet.ankle_W[s].head<2>();
    const FootSupportSpan span = footSupportSpan(feet.heel_lift[s], print);
    const std::array<double, 2> along = {span.from, span.to}, across = {-print.half_width, print.half_width};
    for (int corner = 0; corner < 4; ++corner)
      points[static_cast<std::size_t>(4 * (n / 4) + corner)] =
          ankle + subject_height * (along[corner / 2] * forward + across[corner % 2] * left);
    n += 4;
  }
  // Monotone chain convex hull, counter-clockwise; the points sorted by x then y (insertion
  // sort: at most 8).
  const auto before = [](const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
    return a.x() < b.x() || (a.x() == b.x() && a.y() < b.y());
  };
  for (std::size_t i = 1; i < static_cast<std::size_t>(n) && i < points.size(); ++i)
    for (std::size_t j = i; j > 0 && before(points[j], points[j - 1]); --j)
      std::swap(points[j], points[j - 1]);
  SupportPolygon hull;
  std::array<Eigen::Vector2d, 16> h;
  int k = 0;
  for (int i = 0; i < n; ++i) {
    while (k >= 2 && cross2(h[k - 1] - h[k - 2], points[i] - h[k - 2]) <= 0.0) --k;
    h[k++] = points[i];
  }
  for (int i = n - 2, lower = k + 1; i >= 0; --i) {
    while (k >= lower && cross2(h[k - 1] - h[k - 2], points[i] - h[k - 2]) <= 0.0) --k;
    h[k++] = points[i];
  }
  hull.count = std::min(std::max(k - 1, 0), 8);
  for (int i = 0; i < hull.count; ++i) hull.vertex[i] = h[i];
  return hull;
}

Eigen::Vector2d balanceTarget(const FeetState& feet, const SupportPolygon& support,
                              const Eigen::Vector2d& standing_offset_xy,
                              const std::optional<Eigen::Vector3d>& cog_W,
                              const BalanceTargetSettings& settings, double subject_height) {
  Eigen::Vector2d base = Eigen::Vector2d::Zero();
  int n = 0;
  for (int s = 0; s < 2; ++s)
    if (feet.supports(s)) base += feet.ankle_W[s].head<2>(), ++n;
  base /= n;
  const double c = std::cos(feet.pelvis_yaw), sn = std::sin(feet.pelvis_yaw);
  Eigen::Vector2d target = base + Eigen::Vector2d(c * standing_offset_xy.x() - sn * standing_offset_xy.y(),
                                                  sn * standing_offset_xy.x() + c * standing_offset_xy.y());
  if (cog_W) target += settings.cog_weight.cwiseProduct(cog_W->head<2>() - target);
  return support.clamp(overTheBalls(feet, target, subject_height), settings.margin);
}

}  // namespace reachlab::ik
