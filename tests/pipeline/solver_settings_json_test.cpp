#include "reachlab/pipeline/settings/solver_settings_json.h"

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

namespace reachlab::pipeline {
namespace {

std::string errorOf(const std::string& json) {
  try {
    analyticSettingsFromJson(json);
  } catch (const SettingsError& e) {
    return e.what();
  }
  return "";
}

TEST(SolverSettingsJson, AnalyticSettingsRoundTripExactly) {
  ik::AnalyticSettings s;
  s.use_cog = false;
  s.trunk_hand_weight = 0.3;
  s.swivel_coarse_step = 0.05;
  s.swivel_fine_step = 0.005;
  s.swivel_fine_half_range = 0.05;
  s.swivel_refined_minima = 1;
  s.shoulder_limits.min = {-2.9, -0.4, -1.2};
  s.shoulder_limits.max = {0.9, 1.4, 1.3};
  s.elbow_min = 0.01;
  s.elbow_max = 2.4;
  s.limit_penalty = 1234.5;
  s.reach_tolerance = 2e-4;
  s.masses.lower_body_fraction = 0.65;
  s.masses.back = 0.3;
  s.trunk_model = ik::AnalyticTrunkModel::Paper;
  s.hand_symmetry_scale = 0.12;
  s.neck_lean = 0.6;
  s.support_weight = 0.3;
  s.leg_lead_gain = 1.5;
  s.leg_lead_leak = 0.2;
  s.pelvis_weight = 0.25;
  s.max_trunk_tilt = 0.8;
  s.max_trunk_flexion = 1.2;
  s.pelvis_flexion_share = 0.3;
  s.elbow_goal_sigma = 0.07;
  s.clavicle_elevation_ratio = 0.2;
  s.clavicle_onset = 0.4;
  s.segment_masses.foot_forward = 0.03;
  s.segment_masses.head = 0.071;  // with thorax 0.226 the fractions still sum to 1
  s.segment_masses.thorax = 0.226;
  const ik::AnalyticSettings t = analyticSettingsFromJson(analyticSettingsToJson(s));
  EXPECT_EQ(t.trunk_model, s.trunk_model);
  EXPECT_EQ(t.hand_symmetry_scale, s.hand_symmetry_scale);
  EXPECT_EQ(t.neck_lean, s.neck_lean);
  EXPECT_EQ(t.support_weight, s.support_weight);
  EXPECT_EQ(t.leg_lead_gain, s.leg_lead_gain);
  EXPECT_EQ(t.leg_lead_leak, s.leg_lead_leak);
  EXPECT_EQ(t.pelvis_weight, s.pelvis_weight);
  EXPECT_EQ(t.max_trunk_tilt, s.max_trunk_tilt);
  EXPECT_EQ(t.max_trunk_flexion, s.max_trunk_flexion);
  EXPECT_EQ(t.pelvis_flexion_share, s.pelvis_flexion_share);
  EXPECT_EQ(t.elbow_goal_sigma, s.elbow_goal_sigma);
  EXPECT_EQ(t.clavicle_elevation_ratio, s.clavicle_elevation_ratio);
  EXPECT_EQ(t.clavicle_onset, s.clavicle_onset);
  EXPECT_EQ(t.segment_masses.foot_forward, s.segment_masses.foot_forward);
  EXPECT_EQ(t.segment_masses.head, s.segment_masses.head);
  EXPECT_EQ(t.segment_masses.thorax, s.segment_masses.thorax);
  EXPECT_EQ(t.use_cog, s.use_cog);
  EXPECT_EQ(t.trunk_hand_weight, s.trunk_hand_weight);
  EXPECT_EQ(t.swivel_coarse_step, s.swivel_coarse_step);
  EXPECT_EQ(t.swivel_fine_step, s.swivel_fine_step);
  EXPECT_EQ(t.swivel_fine_half_range, s.swivel_fine_half_range);
  EXPECT_EQ(t.swivel_refined_minima, s.swivel_refined_minima);
  EXPECT_EQ(t.shoulder_limits.min, s.shoulder_limits.min);
  EXPECT_EQ(t.shoulder_limits.max, s.shoulder_limits.max);
  EXPECT_EQ(t.elbow_min, s.elbow_min);
  EXPECT_EQ(t.elbow_max, s.elbow_max);
  EXPECT_EQ(t.limit_penalty, s.limit_penalty);
  EXPECT_EQ(t.reach_tolerance, s.reach_tolerance);
  EXPECT_EQ(t.masses.lower_body_fraction, s.masses.lower_body_fraction);
  EXPECT_EQ(t.masses.back, s.masses.back);
  // Every field is written (a session must record all of them).
  const auto j = nlohmann::json::parse(analyticSettingsToJson(s));
  EXPECT_EQ(j.size(), 27u);
  EXPECT_EQ(j["masses"].size(), 6u);
  EXPECT_EQ(j["segment_masses"].size(), 12u);
  EXPECT_EQ(j["trunk_model"], "paper");
}

// A session recorded before the balanced trunk weighed the body by segments still opens: its
// lower-body-point masses are read (and checked) but no longer used.
TEST(SolverSettingsJson, TheEarlierBalanceMassesOfOldSessionsAreAccepted) {
  const ik::AnalyticSettings s = analyticSettingsFromJson(
      R"({"balance_masses": {"lower_body": 0.464, "lower_body_fraction": 0.7, "lower_body_forward": 0.0165,
          "back": 0.139, "back_fraction": 0.5, "thorax": 0.216, "thorax_fraction": 0.5, "head": 0.081,
          "arm": 0.05}, "neck_lean": 0.4})");
  EXPECT_EQ(s.neck_lean, 0.4);
  EXPECT_EQ(s.segment_masses.thigh, ik::SegmentMasses{}.thigh);
}

TEST(SolverSettingsJson, AbsentFieldsKeepThePaperDefaults) {
  const ik::AnalyticSettings s = analyticSettingsFromJson(R"({"swivel_fine_step": 0.02})");
  EXPECT_EQ(s.swivel_fine_step, 0.02);
  EXPECT_EQ(s.trunk_hand_weight, 0.5);
  EXPECT_EQ(s.swivel_coarse_step, 0.1);
  EXPECT_TRUE(s.use_cog);
}

TEST(SolverSettingsJson, BadInputNamesTheField) {
  EXPECT_NE(errorOf(R"({"use_cgo": true})").find("use_cgo"), std::string::npos);
  EXPECT_NE(errorOf(R"({"trunk_hand_weight": "half"})").find("trunk_hand_weight"), std::string::npos);
  EXPECT_NE(errorOf(R"({"trunk_hand_weight": 2})").find("trunk_hand_weight"), std::string::npos);
  EXPECT_NE(errorOf(R"({"pelvis_weight": -0.5})").find("pelvis_weight"), std::string::npos);
  EXPECT_NE(errorOf(R"({"elbow_max": 3.5})").find("elbow_max"), std::string::npos);
  EXPECT_NE(errorOf(R"({"swivel_refined_minima": 1.5})").find("swivel_refined_minima"), std::string::npos);
  EXPECT_NE(errorOf(R"({"shoulder_limits": {"min": [0, "x", 0]}})").find("shoulder_limits.min[1]"),
            std::string::npos);
  EXPECT_NE(errorOf(R"({"shoulder_limits": {"min": [-1, -1]}})").find("shoulder_limits.min"),
            std::string::npos);
  EXPECT_NE(errorOf(R"({"masses": {"legs": 0.5}})").find("masses.legs"), std::string::npos);
  EXPECT_NE(errorOf(R"({"trunk_model": "rigid"})").find("trunk_model"), std::string::npos);
  EXPECT_NE(errorOf(R"({"balance_masses": {"head": 0.5}})").find("balance_masses"), std::string::npos);
  EXPECT_NE(errorOf(R"({"segment_masses": {"thigh": 0.5}})").find("segment_masses"), std::string::npos);
  EXPECT_NE(errorOf(R"({"segment_masses": {"knee": 0.1}})").find("segment_masses.knee"), std::string::npos);
  EXPECT_NE(errorOf(R"({"masses": {"back_fraction": 1.5}})").find("masses.back_fraction"), std::string::npos);
  EXPECT_NE(errorOf(R"([1, 2])").find("expected a JSON object"), std::string::npos);
  EXPECT_NE(errorOf("{\"use_cog\": tru").find("not valid JSON"), std::string::npos);
}

std::string pikErrorOf(const std::string& json) {
  try {
    pikSettingsFromJson(json);
  } catch (const SettingsError& e) {
    return e.what();
  }
  return "";
}

TEST(SolverSettingsJson, PikSettingsRoundTripExactly) {
  ik::PikSettings s;
  s.steps = 20;
  s.tolerance = 0.001;
  s.wrist.damping = 0.02;
  s.shoulder.max_error_norm = 0.01;
  s.joint_weights[3] = 0.25;
  s.observer.enabled = false;
  s.observer.direction_threshold = 0.1745;
  s.body.limits.upper[ik::dofIndex(ik::BodyDof::ThoraxTwist)] = 0.6;
  s.body.mass.lower_body_fraction = 0.68;
  s.body.neck_lean = 0.6;
  s.body.clavicle_elevation_ratio = 0.0;
  s.body.clavicle_onset = 0.4;
  s.cold_start_steps = 12;
  s.elbow_goals = false;
  s.elbow_level = 4;
  s.elbow.damping = 0.06;
  s.elbow_tolerance = 0.03;
  ik::PikExtraTask head;
  head.joint = ik::Joint::Head;
  head.level = 3;
  head.counts_for_convergence = false;
  s.extra_tasks.push_back(head);
  const ik::PikSettings t = pikSettingsFromJson(pikSettingsToJson(s));
  EXPECT_EQ(t.steps, 20);
  EXPECT_EQ(t.tolerance, s.tolerance);
  EXPECT_EQ(t.wrist.damping, s.wrist.damping);
  EXPECT_EQ(t.shoulder.max_error_norm, s.shoulder.max_error_norm);
  EXPECT_EQ(t.joint_weights, s.joint_weights);
  EXPECT_EQ(t.observer.enabled, false);
  EXPECT_EQ(t.observer.direction_threshold, s.observer.direction_threshold);
  EXPECT_EQ(t.body.limits.lower, s.body.limits.lower);
  EXPECT_EQ(t.body.limits.upper, s.body.limits.upper);
  EXPECT_EQ(t.body.mass.lower_body_fraction, 0.68);
  EXPECT_EQ(t.body.neck_lean, 0.6);
  EXPECT_EQ(t.body.clavicle_elevation_ratio, 0.0);
  EXPECT_EQ(t.body.clavicle_onset, 0.4);
  EXPECT_EQ(t.cold_start_steps, 12);
  EXPECT_FALSE(t.elbow_goals);
  EXPECT_EQ(t.elbow_level, 4);
  EXPECT_EQ(t.elbow.damping, 0.06);
  EXPECT_EQ(t.elbow_tolerance, 0.03);
  ASSERT_EQ(t.extra_tasks.size(), 1u);
  EXPECT_EQ(t.extra_tasks[0].joint, ik::Joint::Head);
  EXPECT_EQ(t.extra_tasks[0].level, 3);
  EXPECT_FALSE(t.extra_tasks[0].counts_for_convergence);
  EXPECT_EQ(pikSettingsFromJson("{}").steps, 5);  // the paper's compromise
}

TEST(SolverSettingsJson, PikHierarchyRoundTripsAndDefaultsToReachLab) {
  ik::PikSettings s;
  s.hierarchy = ik::PikHierarchy::Paper;
  s.head.max_error_norm = 0.02;
  s.facing.min_forward = 0.1;
  s.facing.max_error = 0.05;
  s.facing.symmetry_scale = 0.07;
  const ik::PikSettings t = pikSettingsFromJson(pikSettingsToJson(s));
  EXPECT_EQ(t.hierarchy, ik::PikHierarchy::Paper);
  EXPECT_EQ(t.head.max_error_norm, 0.02);
  EXPECT_EQ(t.facing.min_forward, 0.1);
  EXPECT_EQ(t.facing.max_error, 0.05);
  EXPECT_EQ(t.facing.symmetry_scale, 0.07);
  EXPECT_EQ(pikSettingsFromJson(R"({"hierarchy": "reachlab"})").hierarchy, ik::PikHierarchy::ReachLab);
  EXPECT_EQ(pikSettingsFromJson("{}").hierarchy, ik::PikHierarchy::ReachLab);
  EXPECT_NE(pikErrorOf(R"({"hierarchy": "table1"})").find("hierarchy"), std::string::npos);
  EXPECT_NE(pikErrorOf(R"({"facing": {"min_separation": -1}})").find("facing.min_separation"),
            std::string::npos);
}

// The legged body (layout pelvis) and its settings are stored, so a session recorded on it is
// reanalysed on it; a "body" written before the layout was stored ran the virtual foot.
TEST(SolverSettingsJson, ThePikBodyLayoutAndItsLegSettingsRoundTrip) {
  ik::PikSettings s;
  s.body.layout = ik::BodyLayout::Pelvis;
  s.body.pelvis_rhythm = 0.8;
  s.body.lumbar_lateral_share = 0.4;
  s.body.max_leg_extension = 0.99;
  s.body.min_leg_extension = 0.5;
  s.body.pelvis_limits.upper[ik::dofIndex(ik::BodyDof::PelvisHeight)] = 0.05;
  s.wrist_within_reach = false;
  s.leg.damping = 0.004;
  s.balance_target.cog_weight = Eigen::Vector2d(0.25, 0.75);
  s.balance_target.margin = 0.03;
  s.balance_target.pelvis_weight = 0.4;
  s.pelvis_joint_weights[2] = 0.2;
  const std::string json = pikSettingsToJson(s);
  const ik::PikSettings t = pikSettingsFromJson(json);
  EXPECT_EQ(t.body.layout, ik::BodyLayout::Pelvis);
  EXPECT_EQ(t.body.pelvis_rhythm, 0.8);
  EXPECT_EQ(t.body.lumbar_lateral_share, 0.4);
  EXPECT_EQ(t.body.max_leg_extension, 0.99);
  EXPECT_EQ(t.body.min_leg_extension, 0.5);
  EXPECT_EQ(t.body.pelvis_limits.upper, s.body.pelvis_limits.upper);
  EXPECT_EQ(t.body.pelvis_limits.lower, s.body.pelvis_limits.lower);
  EXPECT_FALSE(t.wrist_within_reach);
  EXPECT_EQ(t.leg.damping, 0.004);
  EXPECT_EQ(t.balance_target.cog_weight, s.balance_target.cog_weight);
  EXPECT_EQ(t.balance_target.margin, 0.03);
  EXPECT_EQ(t.balance_target.pelvis_weight, 0.4);
  EXPECT_EQ(t.pelvis_joint_weights, s.pelvis_joint_weights);
  EXPECT_NE(json.find("\"layout\": \"pelvis\""), std::string::npos);
  EXPECT_EQ(pikSettingsFromJson(R"({"body": {"neck_lean": 0.45}})").body.layout, ik::BodyLayout::VirtualFoot);
  EXPECT_NE(pikErrorOf(R"({"body": {"layout": "stilts"}})").find("body.layout"), std::string::npos);
  EXPECT_NE(pikErrorOf(R"({"balance_target": {"margin": 0.5}})").find("margin"), std::string::npos);
  EXPECT_NE(pikErrorOf(R"({"balance_target": {"pelvis_weight": 1.5}})").find("pelvis_weight"),
            std::string::npos);
}

TEST(SolverSettingsJson, BadPikInputNamesTheField) {
  EXPECT_NE(pikErrorOf(R"({"stepz": 5})").find("stepz"), std::string::npos);
  EXPECT_NE(pikErrorOf(R"({"steps": 0})").find("steps"), std::string::npos);
  EXPECT_NE(pikErrorOf(R"({"wrist": {"damping": "x"}})").find("wrist.damping"), std::string::npos);
  EXPECT_NE(pikErrorOf(R"({"joint_weights": {"elbow_leftt_flexion": 1}})").find("joint_weights.elbow_leftt"),
            std::string::npos);
  EXPECT_NE(pikErrorOf(R"({"extra_tasks": [{"joint": "nose"}]})").find("extra_tasks[0].joint"),
            std::string::npos);
  EXPECT_NE(pikErrorOf(R"({"body": {"mass": {"back": "heavy"}}})").find("body.mass.back"), std::string::npos);
  EXPECT_NE(pikErrorOf(R"({"body": {"neck_lean": 2}})").find("neck_lean"), std::string::npos);
  EXPECT_NE(pikErrorOf(R"({"cold_start_steps": 0})").find("cold_start_steps"), std::string::npos);
}

}  // namespace
}  // namespace reachlab::pipeline
