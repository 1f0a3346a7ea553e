#include "reachlab/pipeline/solver_settings_json.h"

#include <limits>

#include "json_object_reader.h"

namespace reachlab::pipeline {
namespace {

using detail::json;
using detail::ObjectReader;

constexpr double kInf = std::numeric_limits<double>::infinity();

}  // namespace

std::string analyticSettingsToJson(const ik::AnalyticSettings& s) {
  json j;
  j["use_cog"] = s.use_cog;
  j["trunk_hand_weight"] = s.trunk_hand_weight;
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
  return j.dump(2);
}

ik::AnalyticSettings analyticSettingsFromJson(const std::string& text) {
  json root;
  try {
    root = json::parse(text);
  } catch (const json::parse_error& e) {
    throw SettingsError(std::string("analytic settings: not valid JSON: ") + e.what());
  }
  ik::AnalyticSettings s;
  ObjectReader r(root, "");
  r.boolean("use_cog", s.use_cog);
  // Ranges are left to validateAnalyticSettings, the one place that knows them.
  r.number("trunk_hand_weight", s.trunk_hand_weight, -kInf, kInf);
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
  if (const json* masses = r.object("masses")) {
    ObjectReader m(*masses, "masses");
    m.number("lower_body", s.masses.lower_body, -kInf, kInf);
    m.number("back", s.masses.back, -kInf, kInf);
    m.number("thorax", s.masses.thorax, -kInf, kInf);
    m.number("lower_body_fraction", s.masses.lower_body_fraction, -kInf, kInf);
    m.number("back_fraction", s.masses.back_fraction, -kInf, kInf);
    m.number("thorax_fraction", s.masses.thorax_fraction, -kInf, kInf);
    m.finish();
  }
  r.finish();
  if (const std::string error = ik::validateAnalyticSettings(s); !error.empty()) throw SettingsError(error);
  return s;
}

}  // namespace reachlab::pipeline
