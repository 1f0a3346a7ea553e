#include "reachlab/ik/comparison_metrics.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

namespace reachlab::ik {
namespace {

constexpr double kTiny = 1e-9;

double angleBetween(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return std::atan2(a.cross(b).norm(), a.dot(b));
}

constexpr std::array<Joint, 7> kComparedJoints = {
    Joint::WristLeft,    Joint::WristRight,    Joint::ElbowLeft, Joint::ElbowRight,
    Joint::ShoulderLeft, Joint::ShoulderRight, Joint::Head};
// After the CoM and the pelvis: ComparedPoint::HipLeft .. AnkleRight.
constexpr std::array<Joint, 6> kComparedLegJoints = {Joint::HipLeft,   Joint::HipRight,  Joint::KneeLeft,
                                                     Joint::KneeRight, Joint::AnkleLeft, Joint::AnkleRight};

}  // namespace

std::optional<double> wristGoalError(const Posture& posture, const EffectorGoals& goals, Side side) {
  const std::optional<Eigen::Vector3d>& goal = side == Side::Left ? goals.wrist_left_W : goals.wrist_right_W;
  if (!posture.valid || !goal || !goal->allFinite()) return std::nullopt;
  return (posture.position(wristOf(side)) - *goal).norm();
}

ReferenceJoints referenceOf(const Posture& posture) {
  ReferenceJoints r;
  r.p_W = posture.p_W;
  r.com_W = posture.com_W;
  return r;
}

std::optional<PointErrors> pointErrors(const Posture& posture, const ReferenceJoints& reference) {
  if (!posture.valid) return std::nullopt;
  PointErrors e{};
  for (std::size_t k = 0; k < kComparedJoints.size(); ++k) {
    const std::size_t j = index(kComparedJoints[k]);
    e[k] = (posture.p_W[j] - reference.p_W[j]).norm();
  }
  e[static_cast<std::size_t>(ComparedPoint::Com)] = (posture.com_W - reference.com_W).norm();
  e[static_cast<std::size_t>(ComparedPoint::Pelvis)] =
      (pelvisPoint(posture.p_W) - pelvisPoint(reference.p_W)).norm();
  for (std::size_t k = 0; k < kComparedLegJoints.size(); ++k) {
    const std::size_t j = index(kComparedLegJoints[k]);
    e[static_cast<std::size_t>(ComparedPoint::HipLeft) + k] = (posture.p_W[j] - reference.p_W[j]).norm();
  }
  return e;
}

void ErrorStatistics::add(double error) {
  if (!std::isfinite(error)) {
    ++m_rejected;
    return;
  }
  ++m_count;
  const double delta = error - m_mean;
  m_mean += delta / static_cast<double>(m_count);
  m_m2 += delta * (error - m_mean);
  m_sum_squares += error * error;
  if (error > m_max) m_max = error;
}

double ErrorStatistics::rmse() const {
  return m_count == 0 ? 0.0 : std::sqrt(m_sum_squares / static_cast<double>(m_count));
}

double ErrorStatistics::stddev() const {
  return m_count == 0 ? 0.0 : std::sqrt(std::max(0.0, m_m2 / static_cast<double>(m_count)));
}

void PointErrorStatistics::add(const PointErrors& errors) {
  for (std::size_t k = 0; k < kComparedPointCount; ++k) m_stats[k].add(errors[k]);
}

void PointErrorStatistics::reset() {
  for (ErrorStatistics& s : m_stats) s.reset();
}

std::optional<double> swivelDifference(const ReferenceJoints& a, const ReferenceJoints& b, Side side,
                                       double min_elbow_offset_m) {
  const auto arm = [side, min_elbow_offset_m](const ReferenceJoints& r, Eigen::Vector3d& axis,
                                              Eigen::Vector3d& offset) {
    const Eigen::Vector3d& shoulder = r.p_W[index(shoulderOf(side))];
    axis = r.p_W[index(wristOf(side))] - shoulder;
    if (!(axis.norm() > kTiny)) return false;
    axis.normalize();
    offset = r.p_W[index(elbowOf(side))] - shoulder;
    offset -= offset.dot(axis) * axis;
    return offset.norm() > std::max(kTiny, min_elbow_offset_m);
  };
  Eigen::Vector3d axis_a, offset_a, axis_b, offset_b;
  if (!arm(a, axis_a, offset_a) || !arm(b, axis_b, offset_b)) return std::nullopt;
  // Carry b's arm plane onto a's axis by the smallest rotation, then measure about a's axis.
  const Eigen::Vector3d carried = Eigen::Quaterniond::FromTwoVectors(axis_b, axis_a) * offset_b;
  return std::atan2(offset_a.cross(carried).dot(axis_a), offset_a.dot(carried));
}

std::optional<double> swivelDifference(const Posture& a, const Posture& b, Side side,
                                       double min_elbow_offset_m) {
  if (!a.valid || !b.valid) return std::nullopt;
  return swivelDifference(referenceOf(a), referenceOf(b), side, min_elbow_offset_m);
}

std::optional<TrunkAngleDifference> trunkAngleDifference(const ReferenceJoints& a, const ReferenceJoints& b) {
  const auto axis = [](const ReferenceJoints& r, Joint from, Joint to) -> Eigen::Vector3d {
    return r.p_W[index(to)] - r.p_W[index(from)];
  };
  const Eigen::Vector3d la = axis(a, Joint::Back, Joint::Neck), lb = axis(b, Joint::Back, Joint::Neck);
  const Eigen::Vector3d ta = axis(a, Joint::ShoulderLeft, Joint::ShoulderRight);
  const Eigen::Vector3d tb = axis(b, Joint::ShoulderLeft, Joint::ShoulderRight);
  if (!(la.norm() > kTiny && lb.norm() > kTiny && ta.norm() > kTiny && tb.norm() > kTiny))
    return std::nullopt;
  return TrunkAngleDifference{angleBetween(la, lb), angleBetween(ta, tb)};
}

std::optional<TrunkAngleDifference> trunkAngleDifference(const Posture& a, const Posture& b) {
  if (!a.valid || !b.valid) return std::nullopt;
  return trunkAngleDifference(referenceOf(a), referenceOf(b));
}

}  // namespace reachlab::ik
