#include "reachlab/pipeline/settings/solver_settings_json.h"

#include <limits>

#include "json_object_reader.h"

namespace reachlab::pipeline {
namespace {

using detail::json;
using detail::kMaxSettingsNesting;
using detail::ObjectReader;

constexpr double kInf = std::numeric_limits<double>::infinity();

json taskJson(const ik::PikTaskSettings& t) {
  return {{"damping", t.damping}, {"max_error_norm", t.max_error_norm}};
}

void readTask(ObjectReader& parent, const char* key, ik::PikTaskSettings& t) {
  if (const json* o = parent.object(key)) {
    ObjectReader r(*o, parent.field(key));
    r.number("damping", t.damping, -kInf, kInf);
    r.number("max_error_norm", t.max_error_norm, -kInf, kInf);
    r.finish();
  }
}

// Index order of ik::BodyMassModel (ik::massModelName).
constexpr std::array<const char*, 3> kMassModelNames = {"follow_hierarchy", "paper", "full_body"};

json perDof(const ik::BodyVector& v) {
  json j = json::object();
  for (int d = 0; d < ik::kBodyDofs; ++d) j[std::string(ik::dofName(static_cast<ik::BodyDof>(d)))] = v[d];
  return j;
}

void readPerDof(ObjectReader& parent, const char* key, ik::BodyVector& v) {
  if (const json* o = parent.object(key)) {
    ObjectReader r(*o, parent.field(key));
    for (int d = 0; d < ik::kBodyDofs; ++d) {
      const std::string name(ik::dofName(static_cast<ik::BodyDof>(d)));
      r.number(name.c_str(), v[d], -kInf, kInf);
    }
    r.finish();
  }
}

// The whole-body mass model, shared by the analytic balanced trunk and the PIK's full body.
json balanceMassesJson(const ik::BalanceMasses& b) {
  return {{"lower_body", b.lower_body},
          {"lower_body_fraction", b.lower_body_fraction},
          {"lower_body_forward", b.lower_body_forward},
          {"back", b.back},
          {"back_fraction", b.back_fraction},
          {"thorax", b.thorax},
          {"thorax_fraction", b.thorax_fraction},
          {"head", b.head},
          {"arm", b.arm}};
}

// The paper's three-body mass split (the analytic solver's "masses", the PIK body's "mass").
void readMassDistribution(ObjectReader& parent, const char* key, ik::MassDistribution& d) {
  if (const json* masses = parent.object(key)) {
    ObjectReader m(*masses, parent.field(key));
    m.number("lower_body", d.lower_body, -kInf, kInf);
    m.number("back", d.back, -kInf, kInf);
    m.number("thorax", d.thorax, -kInf, kInf);
    m.number("lower_body_fraction", d.lower_body_fraction, -kInf, kInf);
    m.number("back_fraction", d.back_fraction, -kInf, kInf);
    m.number("thorax_fraction", d.thorax_fraction, -kInf, kInf);
    m.finish();
  }
}

void readBalanceMasses(ObjectReader& parent, const char* key, ik::BalanceMasses& b) {
  if (const json* masses = parent.object(key)) {
    ObjectReader m(*masses, parent.field(key));
    m.number("lower_body", b.lower_body, -kInf, kInf);
    m.number("lower_body_fraction", b.lower_body_fraction, -kInf, kInf);
    m.number("lower_body_forward", b.lower_body_forward, -kInf, kInf);
    m.number("back", b.back, -kInf, kInf);
    m.number("back_fraction", b.back_fraction, -kInf, kInf);
    m.number("thorax", b.thorax, -kInf, kInf);
    m.number("thorax_fraction", b.thorax_fraction, -kInf, kInf);
    m.number("head", b.head, -kInf, kInf);
    m.number("arm", b.arm, -kInf, kInf);
    m.finish();
  }
}

// The body segment by segment (Winter's table), the analytic balanced trunk's mass model.
json segmentMassesJson(const ik::SegmentMasses& m) {
  return {{"pelvis", m.pelvis},
          {"pelvis_fraction", m.pelvis_fraction},
          {"abdomen", m.abdomen},
          {"thorax", m.thorax},
          {"head", m.head},
          {"arm", m.arm},
          {"thigh", m.thigh},
          {"shank", m.shank},
          {"foot", m.foot},
          {"thigh_fraction", m.thigh_fraction},
          {"shank_fraction", m.shank_fraction},
          {"foot_forward", m.foot_forward}};
}

void readSegmentMasses(ObjectReader& parent, const char* key, ik::SegmentMasses& m) {
  if (const json* masses = parent.object(key)) {
    ObjectReader r(*masses, parent.field(key));
    r.number("pelvis", m.pelvis, -kInf, kInf);
    r.number("pelvis_fraction", m.pelvis_fraction, -kInf, kInf);
    r.number("abdomen", m.abdomen, -kInf, kInf);
    r.number("thorax", m.thorax, -kInf, kInf);
    r.number("head", m.head, -kInf, kInf);
    r.number("arm", m.arm, -kInf, kInf);
    r.number("thigh", m.thigh, -kInf, kInf);
    r.number("shank", m.shank, -kInf, kInf);
    r.number("foot", m.foot, -kInf, kInf);
    r.number("thigh_fraction", m.thigh_fraction, -kInf, kInf);
    r.number("shank_fraction", m.shank_fraction, -kInf, kInf);
    r.number("foot_forward", m.foot_forward, -kInf, kInf);
    r.finish();
  }
}

std::array<const char*, ik::kJointCount> jointNames() {
  std::array<const char*, ik::kJointCount> names{};
  for (std::size_t j = 0; j < ik::kJointCount; ++j)
    names[j] = ik::jointName(static_cast<ik::Joint>(j)).data();
  return names;
}

}  // namespace

std::string analyticSettingsToJson(const ik::AnalyticSettings& s) {
  json j;
  j["use_cog"] = s.use_cog;
  j["trunk_model"] = ik::kAnalyticTrunkModelNames[static_cast<std::size_t>(s.trunk_model)];
  j["trunk_hand_weight"] = s.trunk_hand_weight;
  j["hand_symmetry_scale"] = s.hand_symmetry_scale;
  j["neck_lean"] = s.neck_lean;
  j["support_weight"] = s.support_weight;
  j["lateral_support_weight"] = s.lateral_support_weight;
  j["leg_lead_gain"] = s.leg_lead_gain;
  j["leg_lead_leak"] = s.leg_lead_leak;
  j["pelvis_weight"] = s.pelvis_weight;
  j["max_trunk_tilt"] = s.max_trunk_tilt;
  j["max_trunk_flexion"] = s.max_trunk_flexion;
  j["pelvis_flexion_share"] = s.pelvis_flexion_share;
  j["segment_masses"] = segmentMassesJson(s.segment_masses);
  j["swivel_coarse_step"] = s.swivel_coarse_step;
  j["swivel_fine_step"] = s.swivel_fine_step;
  j["swivel_fine_half_range"] = s.swivel_fine_half_range;
  j["swivel_refined_minima"] = s.swivel_refined_minima;
  j["shoulder_limits"] = {{"min", s.shoulder_limits.min}, {"max", s.shoulder_limits.max}};
  j["elbow_min"] = s.elbow_min;
  j["elbow_max"] = s.elbow_max;
  j["limit_penalty"] = s.limit_penalty;
  j["reach_tolerance"] = s.reach_tolerance;
  j["masses"] = {{"lower_body", s.masses.lower_body},
                 {"back", s.masses.back},
                 {"thorax", s.masses.thorax},
                 {"lower_body_fraction", s.masses.lower_body_fraction},
                 {"back_fraction", s.masses.back_fraction},
                 {"thorax_fraction", s.masses.thorax_fraction}};
  j["elbow_goal_sigma"] = s.elbow_goal_sigma;
  j["clavicle_elevation_ratio"] = s.clavicle_elevation_ratio;
  j["clavicle_onset"] = s.clavicle_onset;
  return j.dump(2);
}

ik::AnalyticSettings analyticSettingsFromJson(const std::string& text) {
  json root;
  try {
    if (const auto problem = jsonNestingProblem(text, kMaxSettingsNesting))
      throw SettingsError("analytic settings: " + *problem);
    root = json::parse(text);
  } catch (const json::exception& e) {  // parse_error, and out_of_range for a number like 1e811
    throw SettingsError(std::string("analytic settings: not valid JSON: ") + e.what());
  }
  ik::AnalyticSettings s;
  ObjectReader r(root, "");
  r.boolean("use_cog", s.use_cog);
  // Ranges are left to validateAnalyticSettings, the one place that knows them.
  r.choice("trunk_model", s.trunk_model, ik::kAnalyticTrunkModelNames);
  r.number("trunk_hand_weight", s.trunk_hand_weight, -kInf, kInf);
  r.number("hand_symmetry_scale", s.hand_symmetry_scale, -kInf, kInf);
  r.number("neck_lean", s.neck_lean, -kInf, kInf);
  r.number("support_weight", s.support_weight, -kInf, kInf);
  r.number("lateral_support_weight", s.lateral_support_weight, -kInf, kInf);
  r.number("leg_lead_gain", s.leg_lead_gain, -kInf, kInf);
  r.number("leg_lead_leak", s.leg_lead_leak, -kInf, kInf);
  r.number("pelvis_weight", s.pelvis_weight, -kInf, kInf);
  r.number("max_trunk_tilt", s.max_trunk_tilt, -kInf, kInf);
  r.number("max_trunk_flexion", s.max_trunk_flexion, -kInf, kInf);
  r.number("pelvis_flexion_share", s.pelvis_flexion_share, -kInf, kInf);
  readSegmentMasses(r, "segment_masses", s.segment_masses);
  // Sessions recorded before the balanced trunk weighed the body by segments (2026-12-24) carry
  // its earlier lower-body-point model: still checked as written, no longer used.
  ik::BalanceMasses earlier_model;
  readBalanceMasses(r, "balance_masses", earlier_model);
  if (const std::string error = ik::validateBalanceMasses(earlier_model); !error.empty())
    throw SettingsError("analytic settings: " + error);
  r.number("swivel_coarse_step", s.swivel_coarse_step, -kInf, kInf);
  r.number("swivel_fine_step", s.swivel_fine_step, -kInf, kInf);
  r.number("swivel_fine_half_range", s.swivel_fine_half_range, -kInf, kInf);
  r.integer("swivel_refined_minima", s.swivel_refined_minima, std::numeric_limits<int>::min(),
            std::numeric_limits<int>::max());
  if (const json* limits = r.object("shoulder_limits")) {
    ObjectReader l(*limits, "shoulder_limits");
    l.numbers("min", s.shoulder_limits.min);
    l.numbers("max", s.shoulder_limits.max);
    l.finish();
  }
  r.number("elbow_min", s.elbow_min, -kInf, kInf);
  r.number("elbow_max", s.elbow_max, -kInf, kInf);
  r.number("limit_penalty", s.limit_penalty, -kInf, kInf);
  r.number("reach_tolerance", s.reach_tolerance, -kInf, kInf);
  readMassDistribution(r, "masses", s.masses);
  r.number("elbow_goal_sigma", s.elbow_goal_sigma, -kInf, kInf);
  r.number("clavicle_elevation_ratio", s.clavicle_elevation_ratio, -kInf, kInf);
  r.number("clavicle_onset", s.clavicle_onset, -kInf, kInf);
  r.finish();
  if (const std::string error = ik::validateAnalyticSettings(s); !error.empty()) throw SettingsError(error);
  return s;
}

std::string pikSettingsToJson(const ik::PikSettings& s) {
  json j;
  j["hierarchy"] = std::string(ik::hierarchyName(s.hierarchy));
  j["head"] = taskJson(s.head);
  j["head_height_noise"] = s.head_height_noise;
  j["facing"] = {{"min_forward", s.facing.min_forward},       {"full_forward", s.facing.full_forward},
                 {"min_separation", s.facing.min_separation}, {"damping", s.facing.damping},
                 {"max_error", s.facing.max_error},           {"symmetry_scale", s.facing.symmetry_scale}};
  j["steps"] = s.steps;
  j["cold_start_steps"] = s.cold_start_steps;
  j["tolerance"] = s.tolerance;
  j["stall_threshold"] = s.stall_threshold;
  j["balance_correction_threshold"] = s.balance_correction_threshold;
  j["balance_lateral_tolerance"] = s.balance_lateral_tolerance;
  j["com"] = taskJson(s.com);
  j["wrist"] = taskJson(s.wrist);
  j["shoulder"] = taskJson(s.shoulder);
  j["rest_gain"] = s.rest_gain;
  j["max_optimisation_norm"] = s.max_optimisation_norm;
  j["joint_weights"] = perDof(s.joint_weights);
  j["rank_tolerance"] = s.rank_tolerance;
  j["max_joint_step"] = s.max_joint_step;
  j["backtrack_increase"] = s.backtrack_increase;
  j["observer"] = {{"enabled", s.observer.enabled},
                   {"extension_threshold", s.observer.extension_threshold},
                   {"direction_threshold", s.observer.direction_threshold},
                   {"flexion_increment", s.observer.flexion_increment}};
  j["elbow_goals"] = s.elbow_goals;
  j["elbow_level"] = s.elbow_level;
  j["elbow"] = taskJson(s.elbow);
  j["elbow_tolerance"] = s.elbow_tolerance;
  json extras = json::array();
  for (const ik::PikExtraTask& e : s.extra_tasks)
    extras.push_back({{"joint", std::string(ik::jointName(e.joint))},
                      {"level", e.level},
                      {"task", taskJson(e.task)},
                      {"counts_for_convergence", e.counts_for_convergence}});
  j["extra_tasks"] = extras;
  const ik::MassDistribution& m = s.body.mass;
  j["wrist_within_reach"] = s.wrist_within_reach;
  j["leg"] = taskJson(s.leg);
  j["balance_target"] = {{"cog_weight", {s.balance_target.cog_weight.x(), s.balance_target.cog_weight.y()}},
                         {"margin", s.balance_target.margin},
                         {"head_lead_gain", s.balance_target.head_lead_gain},
                         {"head_lead_leak", s.balance_target.head_lead_leak},
                         {"pelvis_weight", s.balance_target.pelvis_weight}};
  j["pelvis_joint_weights"] = perDof(s.pelvis_joint_weights);
  j["body"] = {
      {"layout", std::string(ik::layoutName(s.body.layout))},
      {"limits", {{"lower", perDof(s.body.limits.lower)}, {"upper", perDof(s.body.limits.upper)}}},
      {"pelvis_limits",
       {{"lower", perDof(s.body.pelvis_limits.lower)}, {"upper", perDof(s.body.pelvis_limits.upper)}}},
      {"pelvis_rhythm", s.body.pelvis_rhythm},
      {"lumbar_lateral_share", s.body.lumbar_lateral_share},
      {"max_leg_extension", s.body.max_leg_extension},
      {"min_leg_extension", s.body.min_leg_extension},
      {"mass_model", kMassModelNames[static_cast<std::size_t>(s.body.mass_model)]},
      {"full_body", balanceMassesJson(s.body.full_body)},
      {"mass",
       {{"lower_body", m.lower_body},
        {"back", m.back},
        {"thorax", m.thorax},
        {"lower_body_fraction", m.lower_body_fraction},
        {"back_fraction", m.back_fraction},
        {"thorax_fraction", m.thorax_fraction}}},
      {"neck_lean", s.body.neck_lean},
      {"clavicle_elevation_ratio", s.body.clavicle_elevation_ratio},
      {"clavicle_onset", s.body.clavicle_onset}};
  return j.dump(2);
}

namespace {

// "body": the PIK body model's limits, masses and shoulder girdle.
void readBodyModel(const json& body_json, ik::BodyModelOptions& body) {
  ObjectReader b(body_json, "body");
  // Every writer has written "body"; those before its "layout" (2026-12-24) ran the virtual foot,
  // so a "body" without it is read as that (a reanalysis repeats what was recorded).
  body.layout = ik::BodyLayout::VirtualFoot;
  b.choice("layout", body.layout, ik::kBodyLayoutNames);
  for (auto [key, limits] :
       {std::pair{"limits", &body.limits}, std::pair{"pelvis_limits", &body.pelvis_limits}})
    if (const json* l = b.object(key)) {
      ObjectReader lr(*l, std::string("body.") + key);
      readPerDof(lr, "lower", limits->lower);
      readPerDof(lr, "upper", limits->upper);
      lr.finish();
    }
  b.number("pelvis_rhythm", body.pelvis_rhythm, -kInf, kInf);
  b.number("lumbar_lateral_share", body.lumbar_lateral_share, -kInf, kInf);
  b.number("max_leg_extension", body.max_leg_extension, -kInf, kInf);
  b.number("min_leg_extension", body.min_leg_extension, -kInf, kInf);
  b.choice("mass_model", body.mass_model, kMassModelNames);
  readBalanceMasses(b, "full_body", body.full_body);
  readMassDistribution(b, "mass", body.mass);
  b.number("neck_lean", body.neck_lean, -kInf, kInf);
  b.number("clavicle_elevation_ratio", body.clavicle_elevation_ratio, -kInf, kInf);
  b.number("clavicle_onset", body.clavicle_onset, -kInf, kInf);
  b.finish();
}

void readFacing(ObjectReader& r, ik::PikFacingSettings& facing) {
  if (const json* o = r.object("facing")) {
    ObjectReader f(*o, "facing");
    f.number("min_forward", facing.min_forward, -kInf, kInf);
    f.number("full_forward", facing.full_forward, -kInf, kInf);
    f.number("min_separation", facing.min_separation, -kInf, kInf);
    f.number("damping", facing.damping, -kInf, kInf);
    f.number("max_error", facing.max_error, -kInf, kInf);
    f.number("symmetry_scale", facing.symmetry_scale, -kInf, kInf);
    f.finish();
  }
}

void readBalanceTarget(ObjectReader& r, ik::BalanceTargetSettings& target) {
  if (const json* o = r.object("balance_target")) {
    ObjectReader t(*o, "balance_target");
    std::array<double, 2> cog_weight{target.cog_weight.x(), target.cog_weight.y()};
    t.numbers("cog_weight", cog_weight);
    target.cog_weight = Eigen::Vector2d(cog_weight[0], cog_weight[1]);
    t.number("margin", target.margin, -kInf, kInf);
    t.number("head_lead_gain", target.head_lead_gain, -kInf, kInf);
    t.number("head_lead_leak", target.head_lead_leak, -kInf, kInf);
    t.number("pelvis_weight", target.pelvis_weight, -kInf, kInf);
    t.finish();
  }
}

void readObserver(ObjectReader& r, ik::PikObserverSettings& observer) {
  if (const json* o = r.object("observer")) {
    ObjectReader ob(*o, "observer");
    ob.boolean("enabled", observer.enabled);
    ob.number("extension_threshold", observer.extension_threshold, -kInf, kInf);
    ob.number("direction_threshold", observer.direction_threshold, -kInf, kInf);
    ob.number("flexion_increment", observer.flexion_increment, -kInf, kInf);
    ob.finish();
  }
}

void readExtraTasks(ObjectReader& r, std::vector<ik::PikExtraTask>& tasks) {
  if (const json* list = r.object("extra_tasks")) {
    if (!list->is_array())
      ObjectReader::fail("extra_tasks", "expected an array, got " + detail::shortText(*list));
    tasks.clear();
    for (std::size_t i = 0; i < list->size(); ++i) {
      ObjectReader e((*list)[i], "extra_tasks[" + std::to_string(i) + "]");
      ik::PikExtraTask task;
      e.choice("joint", task.joint, jointNames());
      e.integer("level", task.level, std::numeric_limits<int>::min(), std::numeric_limits<int>::max());
      readTask(e, "task", task.task);
      e.boolean("counts_for_convergence", task.counts_for_convergence);
      e.finish();
      tasks.push_back(task);
    }
  }
}

}  // namespace

ik::PikSettings pikSettingsFromJson(const std::string& text) {
  json root;
  try {
    if (const auto problem = jsonNestingProblem(text, kMaxSettingsNesting))
      throw SettingsError("PIK settings: " + *problem);
    root = json::parse(text);
  } catch (const json::exception& e) {  // parse_error, and out_of_range for a number like 1e811
    throw SettingsError(std::string("PIK settings: not valid JSON: ") + e.what());
  }
  ik::PikSettings s;
  ObjectReader r(root, "");
  // Index order of ik::PikHierarchy. A file without the key gets the current default.
  r.choice("hierarchy", s.hierarchy, ik::kPikHierarchyNames);
  readTask(r, "head", s.head);
  r.number("head_height_noise", s.head_height_noise, -kInf, kInf);
  readFacing(r, s.facing);
  // Bounded here, not only by the solver: a crafted 2147483647 with tolerance 0 would spin.
  r.integer("steps", s.steps, 1, ik::kMaxPikSteps);
  r.integer("cold_start_steps", s.cold_start_steps, 1, ik::kMaxPikColdStartSteps);
  r.number("tolerance", s.tolerance, -kInf, kInf);
  r.number("stall_threshold", s.stall_threshold, -kInf, kInf);
  r.number("balance_correction_threshold", s.balance_correction_threshold, -kInf, kInf);
  r.number("balance_lateral_tolerance", s.balance_lateral_tolerance, -kInf, kInf);
  readTask(r, "com", s.com);
  readTask(r, "wrist", s.wrist);
  r.boolean("wrist_within_reach", s.wrist_within_reach);
  readTask(r, "leg", s.leg);
  readBalanceTarget(r, s.balance_target);
  readPerDof(r, "pelvis_joint_weights", s.pelvis_joint_weights);
  readTask(r, "shoulder", s.shoulder);
  r.number("rest_gain", s.rest_gain, -kInf, kInf);
  r.number("max_optimisation_norm", s.max_optimisation_norm, -kInf, kInf);
  readPerDof(r, "joint_weights", s.joint_weights);
  r.number("rank_tolerance", s.rank_tolerance, -kInf, kInf);
  r.number("max_joint_step", s.max_joint_step, -kInf, kInf);
  r.number("backtrack_increase", s.backtrack_increase, -kInf, kInf);
  readObserver(r, s.observer);
  r.boolean("elbow_goals", s.elbow_goals);
  r.integer("elbow_level", s.elbow_level, std::numeric_limits<int>::min(), std::numeric_limits<int>::max());
  readTask(r, "elbow", s.elbow);
  r.number("elbow_tolerance", s.elbow_tolerance, -kInf, kInf);
  readExtraTasks(r, s.extra_tasks);
  if (const json* o = r.object("body")) readBodyModel(*o, s.body);
  r.finish();
  try {
    const ik::PikSolver check(ik::defaultSkeleton(), s);
  } catch (const std::invalid_argument& e) {
    throw SettingsError(e.what());
  }
  return s;
}

}  // namespace reachlab::pipeline
