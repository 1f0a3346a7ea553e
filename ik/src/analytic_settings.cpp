// The analytic solver's settings check: the one place that knows every field's range.
#include <cmath>
#include <sstream>

#include "reachlab/ik/analytic_solver.h"

namespace reachlab::ik {
namespace {

constexpr double kPi = 3.14159265358979323846;

}  // namespace

std::string validateAnalyticSettings(const AnalyticSettings& s) {
  std::ostringstream out;
  const auto bad = [&](const char* field, double value, const char* expected) {
    out << "analytic settings: " << field << " = " << value << " is invalid (expected " << expected << ")";
    return out.str();
  };
  if (!(s.trunk_hand_weight >= 0.0 && s.trunk_hand_weight <= 1.0))
    return bad("trunk_hand_weight", s.trunk_hand_weight, "a number in [0, 1]");
  if (!(s.trunk_model == AnalyticTrunkModel::Paper || s.trunk_model == AnalyticTrunkModel::Balanced))
    return bad("trunk_model", static_cast<int>(s.trunk_model), "paper (0) or balanced (1)");
  if (!(s.hand_symmetry_scale > 0.0 && std::isfinite(s.hand_symmetry_scale)))
    return bad("hand_symmetry_scale", s.hand_symmetry_scale, "metres > 0");
  if (!(s.neck_lean >= 0.0 && s.neck_lean <= 1.0))
    return bad("neck_lean", s.neck_lean, "a fraction in [0, 1]");
  if (!(s.support_weight >= 0.0 && s.support_weight <= 1.0))
    return bad("support_weight", s.support_weight, "a fraction in [0, 1]");
  if (!(s.lateral_support_weight >= 0.0 && s.lateral_support_weight <= 1.0))
    return bad("lateral_support_weight", s.lateral_support_weight, "a fraction in [0, 1]");
  if (!(s.leg_lead_gain >= 0.0 && s.leg_lead_gain <= 10.0))
    return bad("leg_lead_gain", s.leg_lead_gain, "a gain in [0, 10]");
  if (!(s.leg_lead_leak >= 0.0 && s.leg_lead_leak <= 1.0))
    return bad("leg_lead_leak", s.leg_lead_leak, "a fraction in [0, 1]");
  if (!(s.pelvis_weight >= 0.0 && s.pelvis_weight <= 1.0))
    return bad("pelvis_weight", s.pelvis_weight, "a fraction in [0, 1]");
  if (const std::string error = validateSegmentMasses(s.segment_masses); !error.empty())
    return "analytic settings: " + error;
  if (!(s.max_trunk_tilt > 0.0 && s.max_trunk_tilt <= 1.5))
    return bad("max_trunk_tilt", s.max_trunk_tilt, "radians in (0, 1.5]");
  if (!(s.max_trunk_flexion > 0.0 && s.max_trunk_flexion <= 2.0))
    return bad("max_trunk_flexion", s.max_trunk_flexion, "radians in (0, 2]");
  if (!(s.pelvis_flexion_share >= 0.0 && s.pelvis_flexion_share <= 1.0))
    return bad("pelvis_flexion_share", s.pelvis_flexion_share, "a fraction in [0, 1]");
  if (!(s.swivel_coarse_step >= 1e-4 && s.swivel_coarse_step <= kPi))
    return bad("swivel_coarse_step", s.swivel_coarse_step, "radians in [1e-4, pi]");
  if (!(s.swivel_fine_step >= 1e-5 && s.swivel_fine_step <= s.swivel_coarse_step))
    return bad("swivel_fine_step", s.swivel_fine_step, "radians in [1e-5, swivel_coarse_step]");
  if (!(s.swivel_fine_half_range >= 0.0 && s.swivel_fine_half_range <= kPi &&
        s.swivel_fine_half_range / s.swivel_fine_step <= 10000.0))
    return bad("swivel_fine_half_range", s.swivel_fine_half_range,
               "radians in [0, pi], at most 10000 fine steps");
  const char* names_min[3] = {"shoulder_limits.min[0]", "shoulder_limits.min[1]", "shoulder_limits.min[2]"};
  const char* names_max[3] = {"shoulder_limits.max[0]", "shoulder_limits.max[1]", "shoulder_limits.max[2]"};
  for (int k = 0; k < 3; ++k) {
    if (!(std::isfinite(s.shoulder_limits.min[k]) && s.shoulder_limits.min[k] <= 0.0 &&
          s.shoulder_limits.min[k] >= -kPi))
      return bad(names_min[k], s.shoulder_limits.min[k], "radians in [-pi, 0]: the calibration posture is 0");
    if (!(std::isfinite(s.shoulder_limits.max[k]) && s.shoulder_limits.max[k] >= 0.0 &&
          s.shoulder_limits.max[k] <= kPi && s.shoulder_limits.max[k] > s.shoulder_limits.min[k]))
      return bad(names_max[k], s.shoulder_limits.max[k], "radians in [0, pi], above the minimum");
  }
  if (!(s.elbow_min >= 0.0 && s.elbow_min < kPi)) return bad("elbow_min", s.elbow_min, "radians in [0, pi)");
  if (!(s.elbow_max > s.elbow_min && s.elbow_max < kPi))
    return bad("elbow_max", s.elbow_max, "radians in (elbow_min, pi): full flexion is singular");
  if (!(s.swivel_refined_minima >= 1 && s.swivel_refined_minima <= 4))
    return bad("swivel_refined_minima", s.swivel_refined_minima, "an integer in [1, 4]");
  if (!(s.limit_penalty >= 0.0 && std::isfinite(s.limit_penalty)))
    return bad("limit_penalty", s.limit_penalty, "a finite number >= 0");
  if (!(s.reach_tolerance > 0.0 && std::isfinite(s.reach_tolerance)))
    return bad("reach_tolerance", s.reach_tolerance, "metres > 0");
  if (!(s.elbow_goal_sigma > 0.0 && std::isfinite(s.elbow_goal_sigma)))
    return bad("elbow_goal_sigma", s.elbow_goal_sigma, "metres > 0");
  if (!(s.clavicle_elevation_ratio >= 0.0 && s.clavicle_elevation_ratio <= 0.5))
    return bad("clavicle_elevation_ratio", s.clavicle_elevation_ratio, "a ratio in [0, 0.5]");
  if (!(s.clavicle_onset >= 0.0 && s.clavicle_onset < kPi))
    return bad("clavicle_onset", s.clavicle_onset, "radians in [0, pi)");
  const MassDistribution& m = s.masses;
  for (const auto& [field, value] : {std::pair{"masses.lower_body", m.lower_body},
                                     std::pair{"masses.back", m.back}, std::pair{"masses.thorax", m.thorax}})
    if (!(value >= 0.0 && std::isfinite(value))) return bad(field, value, "a finite mass fraction >= 0");
  if (!(m.lower_body + m.back + m.thorax > 0.0))
    return bad("masses.lower_body", m.lower_body, "masses summing to more than 0");
  for (const auto& [field, value] : {std::pair{"masses.lower_body_fraction", m.lower_body_fraction},
                                     std::pair{"masses.back_fraction", m.back_fraction},
                                     std::pair{"masses.thorax_fraction", m.thorax_fraction}})
    if (!(value >= 0.0 && value <= 1.0)) return bad(field, value, "a fraction in [0, 1]");
  return {};
}

}  // namespace reachlab::ik
