// The numbers the comparison panel and charts show for one frame: each solver's wrist error
// (to the ground truth when the source has it, else to the wrist goal) and how far the two
// solvers' postures disagree (elbows, swivel angles, trunk axes). Pure functions, no Qt.
#pragma once

#include <array>
#include <optional>

#include "reachlab/ik/goals.h"
#include "reachlab/ik/posture.h"
#include "reachlab/pipeline/sources/stereo_frame.h"

namespace reachlab::widgets {

struct PostureDisagreement {
  bool valid = false;                      // both postures valid
  std::array<double, 2> elbow_distance{};  // per ik::Side, metres
  std::array<double, 2> wrist_distance{};  // per ik::Side, metres
  // Per ik::Side: the numeric elbow's swivel minus the analytic one's about the shoulder–wrist
  // axis, radians in (-pi, pi] (ik::swivelDifference, as `evaluate` prints it); NaN when an
  // elbow lies within 3 cm of that axis (a nearly straight arm: no swivel to compare).
  std::array<double, 2> swivel_difference{};
  double trunk_axis_angle = 0.0;     // between the back→neck axes, radians
  double shoulder_line_angle = 0.0;  // between the left→right shoulder lines, radians
};

PostureDisagreement comparePostures(const ik::Posture& analytic, const ik::Posture& numeric);

// Largest of the two wrists' errors of `posture`, metres: to the true wrist centres when
// `truth` is given, else to the wrist goals present. Empty when nothing to compare with.
std::optional<double> wristError(const ik::Posture& posture, const ik::EffectorGoals& goals,
                                 const std::optional<pipeline::GroundTruth>& truth);

}  // namespace reachlab::widgets
