// `reachlab-cli collide`: plays built-in motions of the synthetic performer against a scene,
// runs the IK solvers (driven by the vision pipeline, or by ground-truth goals on request)
// and the collision + reach stage, and scores the detected collisions against the collisions
// of the same body geometry built from the performer's true joints (precision / recall).
#include <nlohmann/json.hpp>

#include <algorithm>
#include <iomanip>
#include <iostream>
#include <limits>
#include <memory>
#include <sstream>

#include "cli/cli_values.h"
#include "cli/command.h"
#include "reachlab/ik/analytic_solver.h"
#include "reachlab/ik/pik_solver.h"
#include "reachlab/pipeline/evaluation/collision_evaluation.h"
#include "reachlab/pipeline/evaluation/statistics.h"
#include "reachlab/pipeline/frame/collision_stage.h"
#include "reachlab/pipeline/frame/frame_pipeline.h"
#include "reachlab/pipeline/frame/pipeline_builder.h"
#include "reachlab/pipeline/performer/simulated_operator.h"
#include "reachlab/pipeline/performer/synthetic_source.h"
#include "reachlab/pipeline/scene/scene_file.h"

namespace reachlab::cli {
namespace {

using nlohmann::json;

struct CollideArgs {
  std::vector<std::string> motions;
  std::string scene = "behind-cube";
  std::string goals = "vision";
  double seconds = 0.0;
  double fps = 30.0;
  std::string resolution = "320x240";
  int pik_steps = 5;
  std::string write_scene;
  std::string analytic_trunk =
      ik::kAnalyticTrunkModelNames[static_cast<std::size_t>(ik::AnalyticSettings{}.trunk_model)];
  std::uint64_t seed = 1;                 // rendering noise and calibration clicks
  pipeline::OperatorOptions calibration;  // clicked on a frame of each clip
};

// Undefined ratios (nothing detected / nothing to detect) are reported as null in JSON.
json ratio(std::optional<double> r) {
  return r ? json(*r) : json(nullptr);
}

std::string percent(std::optional<double> r) {
  if (!r) return "n/a";
  std::ostringstream out;
  out << std::fixed << std::setprecision(1) << 100.0 * *r << " %";
  return out.str();
}

json summaryJson(const ik::ReachSummary& s, const ik::Scene& scene) {
  json j;
  j["samples"] = {{"reachable", s.sample_counts[ik::ReachTag::Reachable]},
                  {"unreachable", s.sample_counts[ik::ReachTag::Unreachable]},
                  {"collision", s.sample_counts[ik::ReachTag::Collision]}};
  j["voxel_size_m"] = s.voxel_size;
  j["voxels"] = s.voxel_count;
  j["voxels_with_tag"] = {{"reachable", s.voxels_with_tag[0]},
                          {"unreachable", s.voxels_with_tag[1]},
                          {"collision", s.voxels_with_tag[2]}};
  j["reachable_volume_l"] = s.reachable_volume_m3 * 1e3;
  j["targets"] = json::array();
  for (std::size_t i = 0; i < s.targets.size(); ++i) {
    const ik::TargetReach& t = s.targets[i];
    json tj = {
        {"name", t.name},
        {"position_W",
         {scene.targets[i].position_W.x(), scene.targets[i].position_W.y(), scene.targets[i].position_W.z()}},
        {"reached", t.reached},
        {"samples_in_zone", t.samples_in_zone},
        {"closest_distance_m", t.closest_distance}};
    if (t.samples_in_zone > 0) {
      tj["best"] = {{"hand", t.hand == ik::Side::Left ? "left" : "right"},
                    {"tag", std::string(ik::reachTagName(t.best_tag))},
                    {"ik_residual_m", t.best_residual},
                    {"collision_free", t.collision_free}};
      tj["reached_by"] = {{"left", t.reached_by[0]}, {"right", t.reached_by[1]}};
      tj["first_reached_frame"] = t.first_reached_frame;
    }
    j["targets"].push_back(tj);
  }
  return j;
}

void printSummary(const char* solver, const ik::ReachSummary& s) {
  std::cout << "  reach (" << solver << "): " << s.sample_counts.total() << " wrist samples ("
            << s.sample_counts[ik::ReachTag::Reachable] << " reachable, "
            << s.sample_counts[ik::ReachTag::Unreachable] << " unreachable, "
            << s.sample_counts[ik::ReachTag::Collision] << " collision), " << s.voxel_count << " voxels of "
            << s.voxel_size * 100 << " cm, reachable volume " << std::setprecision(4)
            << s.reachable_volume_m3 * 1e3 << " L\n";
  for (const ik::TargetReach& t : s.targets) {
    std::cout << "    target " << std::left << std::setw(16) << t.name << std::right;
    if (t.reached)
      std::cout << "REACHED by "
                << (t.reached_by[0] && t.reached_by[1] ? "both hands"
                    : t.reached_by[0]                  ? "left hand"
                                                       : "right hand")
                << ", best residual " << std::setprecision(3) << t.best_residual * 1000
                << " mm, collision-free, first at frame " << t.first_reached_frame << "\n";
    else if (t.samples_in_zone > 0)
      std::cout << "not reached: " << t.samples_in_zone << " samples in the zone, best tagged "
                << ik::reachTagName(t.best_tag) << " (residual " << std::setprecision(3)
                << t.best_residual * 1000 << " mm)\n";
    else
      std::cout << "not reached: closest wrist " << std::setprecision(3) << t.closest_distance * 100
                << " cm away\n";
  }
}

json collideJson(const pipeline::CollisionEvaluation& e, const ik::Scene& scene, bool vision) {
  json out;
  out["scene"] = scene.name;
  out["goals"] = vision ? "vision" : "ground_truth";
  out["clips"] = json::array();
  for (const pipeline::CollisionClip& c : e.clips)
    out["clips"].push_back({{"motion", c.motion},
                            {"frames", c.frames},
                            {"first_true_collision_frame", c.first_true_collision},
                            {"truth_min_distance_m", c.truth_min_distance},
                            {"first_detected_analytic", c.first_detected[0]},
                            {"first_detected_numeric", c.first_detected[1]}});
  out["frames"] = e.frames;
  out["true_collision_frames"] = e.true_collision_frames;
  for (std::size_t s = 0; s < 2; ++s) {
    const pipeline::CollisionSolverScore& sc = e.score[s];
    out[s == 0 ? "analytic" : "numeric"] = {{"tp", sc.frames.true_positive},
                                            {"fp", sc.frames.false_positive},
                                            {"fn", sc.frames.false_negative},
                                            {"tn", sc.frames.true_negative},
                                            {"precision", ratio(sc.frames.precision())},
                                            {"recall", ratio(sc.frames.recall())},
                                            {"onset_error_frames", sc.onset_error},
                                            {"mean_depth_m", ratio(sc.meanDepth())}};
  }
  out["stage_us_median"] = pipeline::medianOf(e.stage_us);
  out["reach"] = {{"analytic", summaryJson(e.reach[0], scene)}, {"numeric", summaryJson(e.reach[1], scene)}};
  return out;
}

void runCollide(const CollideArgs& a, const GlobalOptions& global) {
  ik::Scene scene;
  try {
    scene = pipeline::loadScene(a.scene);
  } catch (const pipeline::SceneError& e) {
    throw InputError(e.what());
  }
  if (!a.write_scene.empty()) {
    pipeline::writeSceneFile(scene, a.write_scene);
    if (!global.json) std::cout << "wrote scene '" << scene.name << "' to " << a.write_scene << "\n";
  }
  const bool vision = a.goals == "vision";
  pipeline::CollisionEvaluationOptions options;
  if (!a.motions.empty()) options.motions = a.motions;
  options.fps = a.fps;
  options.seconds = a.seconds;
  options.image_size = parseResolution(a.resolution);
  options.seed = a.seed;
  options.calibration = a.calibration;
  options.vision_goals = vision;
  options.numeric.steps = a.pik_steps;
  options.analytic.trunk_model =
      valueNamed<ik::AnalyticTrunkModel>(a.analytic_trunk, ik::kAnalyticTrunkModelNames);
  pipeline::CollisionEvaluation e;
  try {
    e = pipeline::evaluateCollisions(scene, options);
  } catch (const std::invalid_argument& error) {
    throw InputError(error.what());
  }
  const ik::ReachSummary& analytic_summary = e.reach[0];
  const ik::ReachSummary& numeric_summary = e.reach[1];
  const char* goal_source =
      vision ? "vision pipeline on the rendered stereo pair"
             : "GROUND-TRUTH wrist/head/CoM goals (vision bypassed, not the vision-driven result)";
  if (global.json) {
    std::cout << collideJson(e, scene, vision).dump() << '\n';
    return;
  }
  std::cout << "scene " << scene.name << " (" << scene.obstacles.size() << " obstacles, "
            << scene.targets.size() << " targets); goals: " << goal_source << "\n";
  for (const pipeline::CollisionClip& c : e.clips)
    std::cout << "  clip " << c.motion << ": " << c.frames << " frames, first true collision at frame "
              << c.first_true_collision << ", first detected: analytic " << c.first_detected[0]
              << ", numeric " << c.first_detected[1] << "; truth body's closest approach "
              << c.truth_min_distance * 100 << " cm (negative: depth)\n";
  std::cout << "  frames with a true collision (truth body): " << e.true_collision_frames << " / " << e.frames
            << "\n";
  for (std::size_t s = 0; s < 2; ++s) {
    const pipeline::CollisionConfusion& c = e.score[s].frames;
    std::cout << "  " << (s == 0 ? "analytic" : "numeric ") << ": TP " << c.true_positive << "  FP "
              << c.false_positive << "  FN " << c.false_negative << "  TN " << c.true_negative
              << "   precision " << percent(c.precision()) << "   recall " << percent(c.recall()) << "\n";
  }
  std::cout << "  collision + reach stage: median " << std::setprecision(3) << pipeline::medianOf(e.stage_us)
            << " us per frame\n";
  printSummary("analytic", analytic_summary);
  printSummary("numeric", numeric_summary);
}

const CommandRegistration registration(40, [](CLI::App& root, const GlobalOptions& options) {
  auto* cmd = root.add_subcommand(
      "collide",
      "Play synthetic-performer motions against a scene; score collision detection against ground truth");
  auto a = std::make_shared<CollideArgs>();
  cmd->add_option("--motion", a->motions,
                  "Built-in motion or .bvh file; repeat to chain clips (default forward-reach)");
  cmd->add_option("--scene", a->scene, "Built-in scene (behind-cube, side-box, workbench) or scene file")
      ->capture_default_str();
  cmd->add_option("--goals", a->goals, "Where the solvers' goals come from: vision (the pipeline) or truth")
      ->check(CLI::IsMember({"vision", "truth"}))
      ->capture_default_str();
  cmd->add_option("--seconds", a->seconds, "Clip length (0: the motion's own)")
      ->check(CLI::Range(0.0, 600.0));
  cmd->add_option("--fps", a->fps, "Frames per second")->check(CLI::Range(1.0, 240.0))->capture_default_str();
  cmd->add_option("--resolution", a->resolution, "Rendered image size WxH")->capture_default_str();
  cmd->add_option("--pik-steps", a->pik_steps, "Numeric IK steps per frame")
      ->check(CLI::Range(1, 100))
      ->capture_default_str();
  cmd->add_option("--analytic-trunk", a->analytic_trunk,
                  "Analytic trunk model: balanced (lower body, back and thorax) or paper (rigid trunk, 5.1)")
      ->check(namesOf(ik::kAnalyticTrunkModelNames))
      ->capture_default_str();
  cmd->add_option("--write-scene", a->write_scene, "Also write the scene as a JSON file");
  cmd->add_option("--seed", a->seed, "Seed of the rendering noise and of the calibration clicks")
      ->capture_default_str();
  addCalibrationOptions(*cmd, a->calibration);
  cmd->callback([&options, a] { runCollide(*a, options); });
});

}  // namespace
}  // namespace reachlab::cli
