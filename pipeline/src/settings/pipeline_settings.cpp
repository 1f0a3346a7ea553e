#include "reachlab/pipeline/settings/pipeline_settings.h"

#include <nlohmann/json.hpp>

#include <cmath>

#include "json_object_reader.h"

namespace reachlab::pipeline {
namespace {

using nlohmann::json;

using detail::ObjectReader;

constexpr std::array<const char*, 3> kMethodNames = {"chroma_key", "background_model", "empty_scene"};
constexpr std::array<const char*, 4> kSolverModeNames = {"none", "analytic", "numeric", "both"};

// The image stages: segmentation, skin model, blobs.
void readImageStages(ObjectReader& root, PipelineSettings& s) {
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
    r.number("scene_noise_sigmas", x.scene_noise_sigmas, 0.5, 50.0);
    r.number("scene_chroma_fraction", x.scene_chroma_fraction, 0.0, 1.0);
    r.number("scene_shadow_min", x.scene_shadow_min, 0.0, 1.0);
    r.number("scene_highlight_max", x.scene_highlight_max, 1.0, 10.0);
    r.number("scene_min_spread", x.scene_min_spread, 0.1, 50.0);
    r.number("scene_weak_fraction", x.scene_weak_fraction, 0.0, 1.0);
    r.number("scene_update_rate", x.scene_update_rate, 0.0, 0.25);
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
}

// The trackers: 2D labelling, 3D Kalman tracks, wrists, elbows.
void readTrackers(ObjectReader& root, PipelineSettings& s) {
  constexpr double kBig = 1e9;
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
    r.number("joint_inset_m", s.wrists.joint_inset_m, 0.0, 0.2);
    r.finish();
  }
  if (const json* o = root.object("elbows")) {
    ObjectReader r(*o, "elbows");
    r.boolean("enabled", s.elbows.enabled);
    r.number("probe_m", s.elbows.probe_m, 0.01, 0.5);
    r.number("min_confidence", s.elbows.min_confidence, 0.0, 1.0);
    r.number("smoothing", s.elbows.smoothing, 0.01, 1.0);
    r.finish();
  }
  if (const json* o = root.object("feet")) {
    ObjectReader r(*o, "feet");
    FootCueSettings& f = s.feet;
    r.boolean("enabled", f.enabled);
    r.number("search_half_width_m", f.search_half_width_m, 0.03, 0.5);
    r.number("toe_to_ankle", f.toe_to_ankle, 0.0, 0.3);
    r.number("planted_height_m", f.planted_height_m, 0.0, 0.3);
    r.number("max_ray_gap_m", f.max_ray_gap_m, 0.001, 0.5);
    r.number("smoothing", f.smoothing, 0.01, 1.0);
    r.number("step_dead_band_m", f.step_dead_band_m, 0.0, 0.3);
    r.integer("hold_frames", f.hold_frames, 0, 300);
    r.number("heel_rise_threshold_m", f.heel_rise_threshold_m, 0.0, 0.3);
    r.finish();
  }
  if (const json* o = root.object("hips")) {
    ObjectReader r(*o, "hips");
    HipBandSettings& h = s.hips;
    r.boolean("enabled", h.enabled);
    r.integer("rows", h.rows, 1, kMaxHipBandRows);
    r.number("band_height", h.band_height, 0.0, 0.2);
    r.number("width_tolerance", h.width_tolerance, 0.005, 0.5);
    r.integer("min_rows", h.min_rows, 1, kMaxHipBandRows);
    r.integer("learn_frames", h.learn_frames, 1, 64);
    r.number("arm_clearance_m", h.arm_clearance_m, 0.0, 0.3);
    r.integer("hold_frames", h.hold_frames, 0, 300);
    r.finish();
  }
}

// Reads every field of `s` from `j` (when present) and checks ranges; with j = the JSON of
// the defaults this doubles as the validator.
void read(const json& j, PipelineSettings& s) {
  ObjectReader root(j, "");
  readImageStages(root, s);
  readTrackers(root, s);
  if (const json* o = root.object("cog")) {
    ObjectReader r(*o, "cog");
    r.boolean("enabled", s.cog.enabled);
    r.boolean("area_correction", s.cog.area_correction);
    // Every writer has written "cog"; those before "depth_correction" (2026-12-25) corrected
    // only across the line of sight, so a "cog" without it is read as that.
    s.cog.depth_correction = false;
    r.boolean("depth_correction", s.cog.depth_correction);
    r.finish();
  }
  if (const json* o = root.object("solvers")) {
    ObjectReader r(*o, "solvers");
    r.choice("mode", s.solvers.mode, kSolverModeNames);
    r.finish();
  }
  if (const json* o = root.object("collision")) {
    ObjectReader r(*o, "collision");
    r.number("near_miss_distance", s.collision.near_miss_distance, 0.0, 1.0);
    r.finish();
  }
  if (const json* o = root.object("reach")) {
    ObjectReader r(*o, "reach");
    r.number("residual_threshold", s.reach.residual_threshold, 1e-5, 1.0);
    r.number("voxel_size", s.reach.voxel_size, 1e-3, 1.0);
    r.number("target_tolerance", s.reach.target_tolerance, 0.0, 1.0);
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
                       {"mog2_learning_rate", g.mog2_learning_rate},
                       {"scene_noise_sigmas", g.scene_noise_sigmas},
                       {"scene_chroma_fraction", g.scene_chroma_fraction},
                       {"scene_shadow_min", g.scene_shadow_min},
                       {"scene_highlight_max", g.scene_highlight_max},
                       {"scene_min_spread", g.scene_min_spread},
                       {"scene_weak_fraction", g.scene_weak_fraction},
                       {"scene_update_rate", g.scene_update_rate}};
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
                 {"min_elongation", s.wrists.min_elongation},
                 {"joint_inset_m", s.wrists.joint_inset_m}};
  j["elbows"] = {{"enabled", s.elbows.enabled},
                 {"probe_m", s.elbows.probe_m},
                 {"min_confidence", s.elbows.min_confidence},
                 {"smoothing", s.elbows.smoothing}};
  j["feet"] = {{"enabled", s.feet.enabled},
               {"search_half_width_m", s.feet.search_half_width_m},
               {"toe_to_ankle", s.feet.toe_to_ankle},
               {"planted_height_m", s.feet.planted_height_m},
               {"max_ray_gap_m", s.feet.max_ray_gap_m},
               {"smoothing", s.feet.smoothing},
               {"step_dead_band_m", s.feet.step_dead_band_m},
               {"hold_frames", s.feet.hold_frames},
               {"heel_rise_threshold_m", s.feet.heel_rise_threshold_m}};
  j["hips"] = {{"enabled", s.hips.enabled},
               {"rows", s.hips.rows},
               {"band_height", s.hips.band_height},
               {"width_tolerance", s.hips.width_tolerance},
               {"min_rows", s.hips.min_rows},
               {"learn_frames", s.hips.learn_frames},
               {"arm_clearance_m", s.hips.arm_clearance_m},
               {"hold_frames", s.hips.hold_frames}};
  j["cog"] = {{"enabled", s.cog.enabled},
              {"area_correction", s.cog.area_correction},
              {"depth_correction", s.cog.depth_correction}};
  j["solvers"] = {{"mode", kSolverModeNames[static_cast<std::size_t>(s.solvers.mode)]}};
  j["collision"] = {{"near_miss_distance", s.collision.near_miss_distance}};
  j["reach"] = {{"residual_threshold", s.reach.residual_threshold},
                {"voxel_size", s.reach.voxel_size},
                {"target_tolerance", s.reach.target_tolerance}};
  return j;
}

}  // namespace

std::string settingsToJson(const PipelineSettings& settings) {
  return write(settings).dump(2);
}

PipelineSettings settingsFromJson(const std::string& text) {
  json j;
  try {
    if (const auto problem = jsonNestingProblem(text, detail::kMaxSettingsNesting))
      throw SettingsError("settings: " + *problem);
    j = json::parse(text);
  } catch (const json::exception& e) {  // parse_error, and out_of_range for a number like 1e811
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
