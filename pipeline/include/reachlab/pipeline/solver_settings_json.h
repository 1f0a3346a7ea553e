// The IK solvers' settings as JSON, for session files and the settings dialog. Lives here,
// not in ik/, because ik may not depend on a JSON library; JSON crosses this API as text.
#pragma once

#include <string>

#include "reachlab/ik/analytic_solver.h"
#include "reachlab/pipeline/pipeline_settings.h"  // SettingsError

namespace reachlab::pipeline {

// Pretty-printed JSON object with every field of AnalyticSettings (radians, metres). Never throws.
std::string analyticSettingsToJson(const ik::AnalyticSettings& settings);

// Fields absent from the JSON keep their defaults. Malformed JSON, unknown fields, wrong types
// and values ik::validateAnalyticSettings rejects throw SettingsError naming the field
// (e.g. "shoulder_limits.min[1]").
ik::AnalyticSettings analyticSettingsFromJson(const std::string& json);

}  // namespace reachlab::pipeline
