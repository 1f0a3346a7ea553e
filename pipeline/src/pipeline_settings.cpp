#include "reachlab/pipeline/pipeline_settings.h"

#include <nlohmann/json.hpp>

#include <cmath>
#include <set>

namespace reachlab::pipeline {
namespace {

using nlohmann::json;

// One JSON object being read: remembers its path for messages and which keys were used, so
// that a misspelt field is reported instead of silently ignored.
class ObjectReader {
 public:
  ObjectReader(const json& object, std::string path) : m_object(object), m_path(std::move(path)) {
    if (!m_object.is_object()) fail(m_path, "expected a JSON object");
  }

  [[noreturn]] static void fail(const std::string& field, const std::string& what) {
    throw SettingsError("settings field '" + field + "': " + what);
  }

  std::string field(const std::string& key) const { return m_path.empty() ? key : m_path + "." + key; }

  void number(const char* key, double& value, double lo, double hi) {
    const json* v = find(key);
    if (!v) return;
    if (!v->is_number()) fail(field(key), "expected a number, got " + v->dump());
    const double x = v->get<double>();
    if (!std::isfinite(x) || x < lo || x > hi)
      fail(field(key), "expected a number in [" + num(lo) + ", " + num(hi) + "], got " + v->dump());
    value = x;
  }
  void integer(const char* key, int& value, int lo, int hi) {
    const json* v = find(key);
    if (!v) return;
    if (!v->is_number_integer()) fail(field(key), "expected an integer, got " + v->dump());
    const long long x = v->get<long long>();
    if (x < lo || x > hi)
      fail(field(key), "expected an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) +
                           "], got " + v->dump());
    value = static_cast<int>(x);
  }
  void boolean(const char* key, bool& value) {
    const json* v = find(key);
    if (!v) return;
    if (!v->is_boolean()) fail(field(key), "expected true or false, got " + v->dump());
    value = v->get<bool>();
  }
  template <std::size_t N>
  void numbers(const char* key, std::array<double, N>& value) {
    const json* v = find(key);
    if (!v) return;
    if (!v->is_array() || v->size() != N)
      fail(field(key), "expected an array of " + std::to_string(N) + " numbers, got " + v->dump());
    for (std::size_t i = 0; i < N; ++i) {
      if (!(*v)[i].is_number() || !std::isfinite((*v)[i].get<double>()))
        fail(field(key) + "[" + std::to_string(i) + "]", "expected a number, got " + (*v)[i].dump());
      value[i] = (*v)[i].get<double>();
    }
  }
  template <typename Enum, std::size_t N>
  void choice(const char* key, Enum& value, const std::array<const char*, N>& names) {
    const json* v = find(key);
    if (!v) return;
    std::string list;
    for (const char* n : names) list += std::string(list.empty() ? "" : ", ") + "\"" + n + "\"";
    if (!v->is_string()) fail(field(key), "expected one of " + list + ", got " + v->dump());
    const std::string s = v->get<std::string>();
    for (std::size_t i = 0; i < N; ++i)
      if (s == names[i]) {
        value = static_cast<Enum>(i);
        return;
      }
    fail(field(key), "expected one of " + list + ", got " + v->dump());
  }
  const json* object(const char* key) { return find(key); }
  void finish() const {
    for (auto it = m_object.begin(); it != m_object.end(); ++it)
      if (!m_used.count(it.key())) fail(field(it.key()), "unknown field");
  }

 private:
  static std::string num(double x) {
    json j = x;
    return j.dump();
  }
  const json* find(const char* key) {
    m_used.insert(key);
    auto it = m_object.find(key);
    return it == m_object.end() ? nullptr : &*it;
  }
  const json& m_object;
  std::string m_path;
  std::set<std::string> m_used;
};

constexpr std::array<const char*, 2> kMethodNames = {"chroma_key", "background_model"};
constexpr std::array<const char*, 4> kSolverModeNames = {"none", "analytic", "numeric", "both"};

// Reads every field of `s` from `j` (when present) and checks ranges; with j = the JSON of
// the defaults this doubles as the validator.
void read(const json& j, PipelineSettings& s) {
  ObjectReader root(j, "");
  constexpr double kBig = 1e9;
  if (const json* o = root.object("segmentation")) {
    ObjectReader r(*o, "segmentation");
    auto& x = s.segmentation;
    r.choice("method", x.method, kMethodNames);
    r.number("key_hue_deg", x.key_hue_deg, 0.0, 360.0);
    r.number("key_hue_tolerance_deg", x.key_hue_tolerance_deg, 1.0, 90.0);
    r.number("key_min_saturation", x.key_min_saturation, 0.0, 1.0);
    r.number("key_min_value", x.key_min_value, 0.0, 1.0);
    r.integer("open_radius_px", x.open_radius_px, 0, 10);
    r.integer("close_radius_px", x.close_radius_px, 0, 10);
    r.number("min_part_fraction", x.min_part_fraction, 0.0, 1.0);
    r.integer("mog2_history", x.mog2_history, 1, 100000);
    r.number("mog2_var_threshold", x.mog2_var_threshold, 1e-3, kBig);
    r.number("mog2_learning_rate", x.mog2_learning_rate, -1.0, 1.0);
    r.finish();
  }
  if (const json* o = root.object("skin")) {
    ObjectReader r(*o, "skin");
    auto& x = s.skin;
    r.numbers("mean_rg", x.mean_rg);
    r.numbers("cov_rg", x.cov_rg);
    r.number("max_mahalanobis", x.max_mahalanobis, 0.1, 100.0);
    r.integer("min_intensity", x.min_intensity, 0, 255);
    r.finish();
    const double det = x.cov_rg[0] * x.cov_rg[2] - x.cov_rg[1] * x.cov_rg[1];
    if (!(x.cov_rg[0] > 0.0 && x.cov_rg[2] > 0.0 && det > 0.0))
      ObjectReader::fail("skin.cov_rg", "expected a positive-definite covariance [rr, rg, gg]");
  }
  if (const json* o = root.object("blobs")) {
    ObjectReader r(*o, "blobs");
    r.number("min_area_fraction", s.blobs.min_area_fraction, 0.0, 0.5);
    r.integer("max_blobs", s.blobs.max_blobs, 3, 16);
    r.finish();
  }
  if (const json* o = root.object("tracking2d")) {
    ObjectReader r(*o, "tracking2d");
    r.number("gate_px_fraction", s.tracking2d.gate_px_fraction, 0.01, 1.0);
    r.number("merge_area_ratio", s.tracking2d.merge_area_ratio, 1.0, 10.0);
    r.number("size_weight", s.tracking2d.size_weight, 0.0, 100.0);
    r.finish();
  }
  if (const json* o = root.object("tracking3d")) {
    ObjectReader r(*o, "tracking3d");
    auto& x = s.tracking3d;
    r.number("process_noise_accel", x.process_noise_accel, 1e-6, kBig);
    r.number("measurement_noise_m", x.measurement_noise_m, 1e-5, 1.0);
    r.number("gate_mahalanobis", x.gate_mahalanobis, 0.5, 100.0);
    r.number("max_ray_gap_m", x.max_ray_gap_m, 1e-4, 1.0);
    r.integer("lost_after_frames", x.lost_after_frames, 0, 10000);
    r.number("reacquire_radius_m", x.reacquire_radius_m, 0.01, 10.0);
    r.finish();
  }
  if (const json* o = root.object("wrists")) {
    ObjectReader r(*o, "wrists");
    r.boolean("enabled", s.wrists.enabled);
    r.boolean("use_major_axis", s.wrists.use_major_axis);
    r.number("min_elongation", s.wrists.min_elongation, 1.0, 100.0);
    r.finish();
  }
  if (const json* o = root.object("cog")) {
    ObjectReader r(*o, "cog");
    r.boolean("enabled", s.cog.enabled);
    r.finish();
  }
  if (const json* o = root.object("solvers")) {
    ObjectReader r(*o, "solvers");
    r.choice("mode", s.solvers.mode, kSolverModeNames);
    r.finish();
  }
  root.finish();
}

json write(const PipelineSettings& s) {
  json j;
  const auto& g = s.segmentation;
  j["segmentation"] = {{"method", kMethodNames[static_cast<std::size_t>(g.method)]},
                       {"key_hue_deg", g.key_hue_deg},
                       {"key_hue_tolerance_deg", g.key_hue_tolerance_deg},
                       {"key_min_saturation", g.key_min_saturation},
                       {"key_min_value", g.key_min_value},
                       {"open_radius_px", g.open_radius_px},
                       {"close_radius_px", g.close_radius_px},
                       {"min_part_fraction", g.min_part_fraction},
                       {"mog2_history", g.mog2_history},
                       {"mog2_var_threshold", g.mog2_var_threshold},
                       {"mog2_learning_rate", g.mog2_learning_rate}};
  j["skin"] = {{"mean_rg", s.skin.mean_rg},
               {"cov_rg", s.skin.cov_rg},
               {"max_mahalanobis", s.skin.max_mahalanobis},
               {"min_intensity", s.skin.min_intensity}};
  j["blobs"] = {{"min_area_fraction", s.blobs.min_area_fraction}, {"max_blobs", s.blobs.max_blobs}};
  j["tracking2d"] = {{"gate_px_fraction", s.tracking2d.gate_px_fraction},
                     {"merge_area_ratio", s.tracking2d.merge_area_ratio},
                     {"size_weight", s.tracking2d.size_weight}};
  const auto& t = s.tracking3d;
  j["tracking3d"] = {
      {"process_noise_accel", t.process_noise_accel}, {"measurement_noise_m", t.measurement_noise_m},
      {"gate_mahalanobis", t.gate_mahalanobis},       {"max_ray_gap_m", t.max_ray_gap_m},
      {"lost_after_frames", t.lost_after_frames},     {"reacquire_radius_m", t.reacquire_radius_m}};
  j["wrists"] = {{"enabled", s.wrists.enabled},
                 {"use_major_axis", s.wrists.use_major_axis},
                 {"min_elongation", s.wrists.min_elongation}};
  j["cog"] = {{"enabled", s.cog.enabled}};
  j["solvers"] = {{"mode", kSolverModeNames[static_cast<std::size_t>(s.solvers.mode)]}};
  return j;
}

}  // namespace

std::string settingsToJson(const PipelineSettings& settings) {
  return write(settings).dump(2);
}

PipelineSettings settingsFromJson(const std::string& text) {
  json j;
  try {
    j = json::parse(text);
  } catch (const json::parse_error& e) {
    throw SettingsError(std::string("settings: not valid JSON: ") + e.what());
  }
  PipelineSettings s;
  read(j, s);
  return s;
}

void validateSettings(const PipelineSettings& settings) {
  PipelineSettings copy;
  read(write(settings), copy);
}

}  // namespace reachlab::pipeline
