// How far a posture is from its goals, from ground truth or from the other solver: the numbers
// behind the paper's Table 2, the evaluation reports and the GUI's side-by-side comparison.
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstddef>
#include <optional>
#include <string_view>

#include "reachlab/ik/goals.h"
#include "reachlab/ik/joints.h"
#include "reachlab/ik/posture.h"

namespace reachlab::ik {

// All functions here are allocation-free and never throw. Positions: world frame, metres;
// angles: radians. A result that does not exist (absent goal, invalid posture, degenerate
// geometry) is std::nullopt, never NaN.

// ‖posture wrist − goal‖ for one side; nullopt when the goal is absent or the posture invalid.
std::optional<double> wristGoalError(const Posture& posture, const EffectorGoals& goals, Side side);

// The points compared against ground truth (or the other solver), in this order.
enum class ComparedPoint : int {
  WristLeft = 0,
  WristRight,
  ElbowLeft,
  ElbowRight,
  ShoulderLeft,
  ShoulderRight,
  Head,
  Com,
  // The pelvis: the mid-point of the two hip joint centres (the pelvis' centre between the
  // femoral heads, where its translation and height are defined whatever its tilt).
  Pelvis,
  HipLeft,
  HipRight,
  KneeLeft,
  KneeRight,
  AnkleLeft,
  AnkleRight,
};
inline constexpr std::size_t kComparedPointCount = 15;
constexpr std::string_view comparedPointName(ComparedPoint point) {
  constexpr std::array<std::string_view, kComparedPointCount> names = {
      "wrist_left",     "wrist_right", "elbow_left", "elbow_right", "shoulder_left",
      "shoulder_right", "head",        "com",        "pelvis",      "hip_left",
      "hip_right",      "knee_left",   "knee_right", "ankle_left",  "ankle_right"};
  return names[static_cast<std::size_t>(point)];
}

// The pelvis point of joint centres (ComparedPoint::Pelvis): mid-point of the hip joint centres.
inline Eigen::Vector3d pelvisPoint(const std::array<Eigen::Vector3d, kJointCount>& p_W) {
  return 0.5 * (p_W[index(Joint::HipLeft)] + p_W[index(Joint::HipRight)]);
}

// Error norms per ComparedPoint, metres.
using PointErrors = std::array<double, kComparedPointCount>;

// Joint centres (indexed by Joint) and CoM of a reference posture: ground truth from the
// synthetic performer or a BVH clip, or another solver's posture.
struct ReferenceJoints {
  std::array<Eigen::Vector3d, kJointCount> p_W{};
  Eigen::Vector3d com_W = Eigen::Vector3d::Zero();
};
ReferenceJoints referenceOf(const Posture& posture);

// ‖posture point − reference point‖ for every ComparedPoint; nullopt when the posture is invalid.
std::optional<PointErrors> pointErrors(const Posture& posture, const ReferenceJoints& reference);

// Running statistics of an error norm e_i ≥ 0 over a sequence (Welford, stable for long clips).
// The paper's Table 2 column "RMSE" is, by its text, the average error norm: mean() gives that,
// rmse() the root of the mean square, stddev() the population standard deviation (divide by n)
// of the norm about its mean, so rmse² = mean² + stddev². Empty: count 0 and every value 0.
class ErrorStatistics {
 public:
  // Non-finite values are not added; they are counted in rejected().
  void add(double error);
  void reset() { *this = ErrorStatistics{}; }

  std::size_t count() const { return m_count; }
  std::size_t rejected() const { return m_rejected; }
  double mean() const { return m_mean; }
  double rmse() const;
  double stddev() const;
  double max() const { return m_max; }

 private:
  std::size_t m_count = 0, m_rejected = 0;
  double m_mean = 0.0, m_m2 = 0.0, m_sum_squares = 0.0, m_max = 0.0;
};

// One ErrorStatistics per ComparedPoint.
class PointErrorStatistics {
 public:
  void add(const PointErrors& errors);
  void reset();
  const ErrorStatistics& of(ComparedPoint point) const { return m_stats[static_cast<std::size_t>(point)]; }

 private:
  std::array<ErrorStatistics, kComparedPointCount> m_stats{};
};

// Swivel angle of b minus that of a for one arm: the signed angle, about a's shoulder→wrist
// axis, from a's elbow to b's elbow once b's arm plane is carried onto a's axis by the smallest
// rotation. In (−π, π]. nullopt when either arm is straight (elbow on its axis, within 1e-9 m)
// or a wrist sits on its shoulder, or a posture is invalid. A display may ask for a larger
// `min_elbow_offset_m`: an elbow a few mm off its axis swings the angle by tens of degrees.
std::optional<double> swivelDifference(const Posture& a, const Posture& b, Side side,
                                       double min_elbow_offset_m = 1e-9);
std::optional<double> swivelDifference(const ReferenceJoints& a, const ReferenceJoints& b, Side side,
                                       double min_elbow_offset_m = 1e-9);

// Trunk orientation differences between two postures, from positions only (so any solver and
// ground truth compare alike), radians in [0, π]:
struct TrunkAngleDifference {
  double longitudinal = 0.0;  // between the back→neck axes
  double lateral = 0.0;       // between the left→right shoulder lines
};
std::optional<TrunkAngleDifference> trunkAngleDifference(const ReferenceJoints& a, const ReferenceJoints& b);
std::optional<TrunkAngleDifference> trunkAngleDifference(const Posture& a, const Posture& b);

}  // namespace reachlab::ik
