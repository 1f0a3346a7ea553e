// `reachlab-cli evaluate`: the synthetic performer through the whole live pipeline, scored like
// the paper's Table 2 (wrist error to the vision goal) and against the performer's ground truth.
#include <nlohmann/json.hpp>

#include <unistd.h>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <optional>
#include <sstream>
#include <string>

#include "cli/cli_values.h"
#include "cli/command.h"
#include "cli/evaluation_report.h"
#include "cli/paper_tables.h"
#include "cli/session_recording.h"
#include "reachlab/ik/pik_solver.h"
#include "reachlab/ik/skeleton.h"
#include "reachlab/pipeline/evaluation/evaluation.h"
#include "reachlab/pipeline/performer/performer_motion.h"
#include "reachlab/pipeline/settings/solver_settings_json.h"

namespace reachlab::cli {
namespace {

using nlohmann::json;

struct EvaluateArgs {
  std::string motion = "imaginary-box";
  std::string skeleton_map;
  std::string resolution = "640x480";
  std::uint64_t seed = 1;
  double seconds = 0.0;
  double fps = 30.0;
  double noise = 2.0;
  bool analytic_no_cog = false;
  std::string analytic_settings;  // AnalyticSettings JSON file
  std::string pik_settings;       // PikSettings JSON file
  std::string pik_hierarchy = std::string(ik::hierarchyName(ik::PikSettings{}.hierarchy));
  std::string pik_body = std::string(ik::layoutName(ik::PikSettings{}.body.layout));
  std::string analytic_trunk =
      ik::kAnalyticTrunkModelNames[static_cast<std::size_t>(ik::AnalyticSettings{}.trunk_model)];
  bool truth_goals = false;
  int pik_cold_start = ik::PikSettings{}.cold_start_steps;
  pipeline::OperatorOptions calibration;  // its seed is --seed
  bool suite = false;                     // every built-in motion (and --bvh-dir's files): one table
  std::string bvh_dir;
  bool room_column = false;  // --suite: also each clip's vision in the textured room
  std::string scene;         // built-in scene or scene file: collision precision/recall and reach tags
  std::string settings;      // pipeline settings JSON (vision, collision and reach thresholds)
  std::string background = "chroma";  // chroma: the green studio; room: a textured room
  int room_style = 0;
  std::string light_step;  // "SECONDS:GAIN"
};

json errorJson(const ik::ErrorStatistics& e) {
  return {{"rmse", 1e3 * e.rmse()},
          {"std", 1e3 * e.stddev()},
          {"mean", 1e3 * e.mean()},
          {"max", 1e3 * e.max()},
          {"count", e.count()}};
}

json optionalJson(const std::optional<double>& v) {
  return v ? json(*v) : json(nullptr);
}

// One solver's errors (to the goals, to the truth), statuses and, with a scene, collisions and reach.
json solverJson(const pipeline::SolverEvaluation& s, bool has_scene) {
  json solver;
  solver["goal"] = {{"wrist_left_mm", errorJson(s.goal[0])}, {"wrist_right_mm", errorJson(s.goal[1])}};
  solver["goal_reachable"] = {{"wrist_left_mm", errorJson(s.goal_reachable[0])},
                              {"wrist_right_mm", errorJson(s.goal_reachable[1])}};
  for (std::size_t p = 0; p < ik::kComparedPointCount; ++p) {
    const auto point = static_cast<ik::ComparedPoint>(p);
    solver["truth"][std::string(ik::comparedPointName(point)) + "_mm"] = errorJson(s.truth.of(point));
  }
  for (std::size_t k = 0; k < s.status_counts.size(); ++k)
    if (s.status_counts[k])
      solver["status"][std::string(ik::statusName(static_cast<ik::SolveStatus>(k)))] = s.status_counts[k];
  if (s.steps) solver["steps"] = s.steps;
  if (has_scene) {
    solver["collision"] = {{"frames_colliding", s.collision.predicted_colliding()},
                           {"true_positive", s.collision.true_positive},
                           {"false_positive", s.collision.false_positive},
                           {"false_negative", s.collision.false_negative},
                           {"precision", optionalJson(s.collision.precision())},
                           {"recall", optionalJson(s.collision.recall())}};
    solver["reach"] = {{"reachable", s.reach[ik::ReachTag::Reachable]},
                       {"unreachable", s.reach[ik::ReachTag::Unreachable]},
                       {"collision", s.reach[ik::ReachTag::Collision]}};
  }
  return solver;
}

}  // namespace

json evaluationJson(const pipeline::EvaluationResult& r) {
  json j;
  j["frames"] = r.frames;
  j["motion"] = r.motion;
  j["image_size"] = {r.image_width, r.image_height};
  j["seed"] = r.seed;
  j["background"] =
      r.chroma_key ? json{{"scene", "chroma"}}
                   : json{{"scene", "room"}, {"room_style", r.room_style}, {"empty_frames", r.empty_frames}};
  j["skeleton"] = r.skeleton_source;
  j["performer_height_m"] = r.performer_height;
  j["pelvis_travel_m"] = r.pelvis_travel;
  if (!r.motion_note.empty()) j["motion_note"] = r.motion_note;
  j["head_below_shoulders"] = {{"frames", r.head_below_shoulders_frames},
                               {"head_lost_frames", r.head_lost_below_shoulders_frames}};
  const ik::Skeleton& k = r.calibration.skeleton;
  j["calibration"] = {
      {"frame", r.calibration.options.frame},
      {"click_noise_px", r.calibration.click_noise_px},
      {"seed", r.calibration.options.seed},
      {"clicks", r.calibration.clicks_made},
      {"clicks_refused", r.calibration.clicks_refused},
      {"skeletons_clicked_again", r.calibration.sessions_redone},
      {"click_error_rms_px", r.calibration.click_error_rms_px},
      {"subject_height_m", k.subject_height},
      {"upper_arm_m", k.upper_arm_length[0]},
      {"forearm_m", k.forearm_length[0]},
      {"shoulder_width_m", k.shoulder_width},
      {"upper_arm_error_mm", 1e3 * r.upper_arm_error},
      {"forearm_error_mm", 1e3 * r.forearm_error},
      {"shoulder_width_error_mm", 1e3 * r.shoulder_width_error},
      {"thigh_m", k.thigh_length[0]},
      {"shank_m", k.shank_length[0]},
      {"thigh_error_mm", 1e3 * r.thigh_error},
      {"shank_error_mm", 1e3 * r.shank_error},
      {"subject_height_error_mm", 1e3 * r.height_error},
      {"typed_height_m",
       r.calibration.options.typed_height_m ? json(*r.calibration.options.typed_height_m) : json(nullptr)}};
  j["variant"] = {
      {"analytic_use_cog", r.analytic_use_cog},
      {"analytic_trunk", ik::kAnalyticTrunkModelNames[static_cast<std::size_t>(r.analytic_trunk)]},
      {"pik_hierarchy", std::string(ik::hierarchyName(r.pik_hierarchy))},
      {"pik_body", std::string(ik::layoutName(r.pik_layout))},
      {"pik_cold_start_steps", r.pik_cold_start_steps},  // 0: each PIK's own budget
      {"goals_from_truth", r.goals_from_truth}};
  j["vision"] = {
      {"head_mm", errorJson(r.vision_head)},
      {"wrist_left_mm", errorJson(r.vision_wrist[0])},
      {"wrist_right_mm", errorJson(r.vision_wrist[1])},
      {"lost_frames",
       {{"head", r.lost_frames[0]}, {"wrist_left", r.lost_frames[1]}, {"wrist_right", r.lost_frames[2]}}},
      {"frames_with_a_lost_goal", r.frames_with_a_lost_goal},
      {"swap_frames", r.swap_frames},
      // Hands crossing or at the face, reported apart (also in the totals above).
      {"merged_frames",
       {{"frames", r.merged_frames},
        {"head_mm", errorJson(r.vision_head_merged)},
        {"wrist_left_mm", errorJson(r.vision_wrist_merged[0])},
        {"wrist_right_mm", errorJson(r.vision_wrist_merged[1])}}}};
  for (const pipeline::SolverEvaluation& s : r.solvers) j["solvers"][s.name] = solverJson(s, r.has_scene);
  if (r.has_scene) {
    // Top level: the live numeric solver (PIK 5 steps); every solver under solvers.<name>.
    const pipeline::SolverEvaluation* live = r.solver("pik5");
    if (!live) live = &r.solvers.front();
    j["collision"] = {{"solver", live->name},
                      {"scene", r.scene_name},
                      {"obstacles", r.obstacles},
                      {"frames_colliding", live->collision.predicted_colliding()},
                      {"frames_colliding_truth", r.truth_colliding_frames},
                      {"precision", optionalJson(live->collision.precision())},
                      {"recall", optionalJson(live->collision.recall())}};
    j["reach"] = {{"solver", live->name},
                  {"reachable", live->reach[ik::ReachTag::Reachable]},
                  {"unreachable", live->reach[ik::ReachTag::Unreachable]},
                  {"collision", live->reach[ik::ReachTag::Collision]}};
  }
  j["timing_median_us"] = {
      {"vision", r.vision_median_us}, {"analytic", r.analytic_median_us}, {"pik5", r.numeric_median_us}};
  return j;
}

namespace {

std::string label(const pipeline::SolverEvaluation& s) {
  return s.steps ? "PIK + " + std::to_string(s.steps) : "Analytic IK";
}

// (c): each solver's collisions with the scene against the true body's, and its reach tags.
void printCollisionTable(const pipeline::EvaluationResult& r) {
  std::printf("\n(c) collision with scene '%s' (%zu obstacles): true body colliding in %zu frames\n",
              r.scene_name.c_str(), r.obstacles, r.truth_colliding_frames);
  std::printf("  %-12s %9s %9s %7s %10s %10s %10s\n", "solver", "colliding", "precision", "recall",
              "reachable", "unreachable", "collision");
  for (const pipeline::SolverEvaluation& s : r.solvers) {
    const auto fmt = [](const std::optional<double>& v) {
      char b[16];
      if (v)
        std::snprintf(b, sizeof b, "%.3f", *v);
      else
        std::snprintf(b, sizeof b, "n/a");
      return std::string(b);
    };
    std::printf("  %-12s %9zu %9s %7s %10u %10u %10u\n", s.name.c_str(), s.collision.predicted_colliding(),
                fmt(s.collision.precision()).c_str(), fmt(s.collision.recall()).c_str(),
                s.reach[ik::ReachTag::Reachable], s.reach[ik::ReachTag::Unreachable],
                s.reach[ik::ReachTag::Collision]);
  }
}

void printText(const pipeline::EvaluationResult& r) {
  std::printf("evaluate '%s': %lld frames at %dx%d, seed %llu\n", r.motion.c_str(),
              static_cast<long long>(r.frames), r.image_width, r.image_height,
              static_cast<unsigned long long>(r.seed));
  if (r.chroma_key)
    std::printf("scene: chroma-key studio\n");
  else
    std::printf("scene: room style %d, the empty room learned from the first %lld frames (not scored)\n",
                r.room_style, static_cast<long long>(r.empty_frames));
  std::printf("solvers' skeleton: %s\n", r.skeleton_source.c_str());
  std::printf(
      "  clicked - true lengths: upper arm %+.1f mm, forearm %+.1f mm, shoulder width %+.1f mm, "
      "thigh %+.1f mm, shank %+.1f mm; height %.3f m (%+.1f mm)\n",
      1e3 * r.upper_arm_error, 1e3 * r.forearm_error, 1e3 * r.shoulder_width_error, 1e3 * r.thigh_error,
      1e3 * r.shank_error, r.calibration.skeleton.subject_height, 1e3 * r.height_error);
  const std::string cold_start = r.pik_cold_start_steps == 0
                                     ? std::string("its own budget (the paper's protocol)")
                                     : std::to_string(r.pik_cold_start_steps) + " steps";
  std::printf(
      "variant: analytic %s trunk %s CoG, PIK %s task hierarchy on the %s body, PIK first frame %s, solver "
      "goals from %s\n\n",
      ik::kAnalyticTrunkModelNames[static_cast<std::size_t>(r.analytic_trunk)],
      r.analytic_use_cog ? "with" : "without", std::string(ik::hierarchyName(r.pik_hierarchy)).c_str(),
      std::string(ik::layoutName(r.pik_layout)).c_str(), cold_start.c_str(),
      r.goals_from_truth ? "GROUND TRUTH (diagnosis)" : "vision");
  std::printf(
      "(a) Table 2 layout: wrist error to the vision goal, mm (ours: mean = the paper's \"RMSE\" column)\n");
  std::printf("  %-26s %8s %8s %8s %9s | %12s %8s\n", "case", "mean", "rmse", "std", "reach.rmse",
              "paper RMSE", "std");
  for (const PaperRow& row : kPaperTable2) {
    const pipeline::SolverEvaluation* s = r.solver(row.solver);
    if (!s) continue;
    const auto side = static_cast<std::size_t>(row.side);
    const ik::ErrorStatistics& e = s->goal[side];
    const std::string name = label(*s) + (row.side == 0 ? " left wrist" : " right wrist");
    std::printf("  %-26s %8.2f %8.2f %8.2f %9.2f | %12.1f %8.1f\n", name.c_str(), 1e3 * e.mean(),
                1e3 * e.rmse(), 1e3 * e.stddev(), 1e3 * s->goal_reachable[side].rmse(), row.mean, row.stddev);
  }
  std::printf("\n(b) against ground truth, RMS error mm (the paper had no ground truth)\n");
  std::printf("  %-12s %7s %7s %7s %7s %7s %7s %7s %7s %7s %7s %7s\n", "", "head", "wristL", "wristR",
              "elbowL", "elbowR", "shldrL", "shldrR", "CoM", "pelvis", "kneeL", "kneeR");
  std::printf("  %-12s %7.1f %7.1f %7.1f %7s %7s %7s %7s %7s %7s %7s %7s\n", "vision",
              1e3 * r.vision_head.rmse(), 1e3 * r.vision_wrist[0].rmse(), 1e3 * r.vision_wrist[1].rmse(), "-",
              "-", "-", "-", "-", "-", "-", "-");
  using P = ik::ComparedPoint;
  for (const pipeline::SolverEvaluation& s : r.solvers) {
    const auto rms = [&](P p) { return 1e3 * s.truth.of(p).rmse(); };
    std::printf("  %-12s %7.1f %7.1f %7.1f %7.1f %7.1f %7.1f %7.1f %7.1f %7.1f %7.1f %7.1f\n", s.name.c_str(),
                rms(P::Head), rms(P::WristLeft), rms(P::WristRight), rms(P::ElbowLeft), rms(P::ElbowRight),
                rms(P::ShoulderLeft), rms(P::ShoulderRight), rms(P::Com), rms(P::Pelvis), rms(P::KneeLeft),
                rms(P::KneeRight));
  }
  std::printf(
      "  lost goals (frames): head %zu, left wrist %zu, right wrist %zu; frames with a lost goal %zu; "
      "left/right swapped %zu\n",
      r.lost_frames[0], r.lost_frames[1], r.lost_frames[2], r.frames_with_a_lost_goal, r.swap_frames);
  // An RMS over no frames is not 0 mm: say there were none.
  if (r.merged_frames == 0)
    std::printf("  vision over merged frames (hands crossing / at the face): none in this clip\n");
  else
    std::printf(
        "  vision over the %zu merged frames (hands crossing / at the face), RMS mm: head %.1f, left wrist "
        "%.1f, right wrist %.1f\n",
        r.merged_frames, 1e3 * r.vision_head_merged.rmse(), 1e3 * r.vision_wrist_merged[0].rmse(),
        1e3 * r.vision_wrist_merged[1].rmse());
  if (r.has_scene) printCollisionTable(r);
  std::printf("\nper-frame medians: vision %.0f us, analytic %.1f us, PIK5 %.1f us\n", r.vision_median_us,
              r.analytic_median_us, r.numeric_median_us);
}

void runEvaluate(const EvaluateArgs& a, const GlobalOptions& global) {
  pipeline::EvaluationOptions o;
  o.source.motion = a.motion;
  o.source.skeleton_map = a.skeleton_map;
  o.source.frame_rate = a.fps;
  o.source.seconds = a.seconds;
  o.source.rig.image_size = parseResolution(a.resolution);
  o.source.appearance.seed = a.seed;
  o.source.appearance.noise_sigma = a.noise;
  if (!a.analytic_settings.empty()) {
    try {
      o.analytic = pipeline::analyticSettingsFromJson(settingsFileText(a.analytic_settings));
    } catch (const pipeline::SettingsError& e) {
      throw InputError(a.analytic_settings + ": " + e.what());
    }
  }
  o.analytic.use_cog = !a.analytic_no_cog;
  o.pik_hierarchy = valueNamed<ik::PikHierarchy>(a.pik_hierarchy, ik::kPikHierarchyNames);
  o.pik_layout = valueNamed<ik::BodyLayout>(a.pik_body, ik::kBodyLayoutNames);
  if (!a.pik_settings.empty()) {
    try {
      o.pik = pipeline::pikSettingsFromJson(settingsFileText(a.pik_settings));
      // The file's body options checked on the body the evaluation runs (a file without
      // "layout" reads as the virtual foot, whose model ignores the legged body's options).
      ik::PikSettings used = o.pik;
      used.hierarchy = o.pik_hierarchy;
      used.body.layout = o.pik_layout;
      const ik::PikSolver check(ik::defaultSkeleton(), used);
    } catch (const pipeline::SettingsError& e) {
      throw InputError(a.pik_settings + ": " + e.what());
    } catch (const std::invalid_argument& e) {
      throw InputError(a.pik_settings + ": " + e.what());
    }
  }
  o.analytic.trunk_model = valueNamed<ik::AnalyticTrunkModel>(a.analytic_trunk, ik::kAnalyticTrunkModelNames);
  o.goals_from_truth = a.truth_goals;
  o.pik_cold_start_steps = a.pik_cold_start;
  o.calibration = a.calibration;
  o.calibration.seed = a.seed;
  if (!a.scene.empty()) o.scene = sceneArgument(a.scene);
  if (!a.settings.empty()) {
    try {
      o.settings = pipeline::settingsFromJson(settingsFileText(a.settings));
    } catch (const pipeline::SettingsError& e) {
      throw InputError(a.settings + ": " + e.what());
    }
  }
  // After --settings: the scene decides the segmentation method.
  o.source.appearance.room_style = a.room_style;
  if (!a.light_step.empty()) {
    const LightStep step = parseLightStep(a.light_step);
    o.source.appearance.light_step_frame = static_cast<std::int64_t>(std::lround(step.seconds * a.fps));
    o.source.appearance.light_step_gain = step.gain;
  }
  pipeline::applyBackdrop(o, a.background == "room" ? pipeline::Backdrop::Room : pipeline::Backdrop::Studio);
  if (a.suite) {
    std::optional<pipeline::EvaluationOptions> room;
    if (a.room_column) {
      if (a.background == "room")
        throw CLI::ValidationError(
            "--room-column", "runs each clip in the room beside the studio: leave out --background room");
      room = o;
      pipeline::applyBackdrop(*room, pipeline::Backdrop::Room);
    }
    runEvaluateSuite(o, a.bvh_dir, global, room);
    return;
  }
  if (!pipeline::isBuiltinMotion(a.motion) && !std::filesystem::is_regular_file(a.motion))
    throw InputError("evaluate: '" + a.motion +
                     "' is neither a built-in motion nor a readable .bvh file (built-in motions: " +
                     pipeline::motionNamesText() + ")");
  std::int64_t frames = 0;
  try {
    pipeline::SyntheticSource check(o.source);              // bad motion, BVH or skeleton map: exit 3
    frames = check.frameCount() - check.emptyFrameCount();  // frames with the performer
  } catch (const std::exception& e) {
    throw InputError("evaluate: motion '" + a.motion + "': " + e.what() +
                     " (built-in motions: " + pipeline::motionNamesText() + ")");
  }
  if (a.calibration.frame >= frames)
    throw CLI::ValidationError(
        "--calibration-frame",
        std::to_string(a.calibration.frame) + " is past the clip's " + std::to_string(frames) + " frames");
  const bool progress = !global.json && isatty(STDERR_FILENO);
  const pipeline::EvaluationResult r = pipeline::runEvaluation(o, [&](std::int64_t done, std::int64_t total) {
    if (progress && (done % 10 == 0 || done == total))
      std::cerr << "\revaluate: frame " << done << " / " << total << std::flush;
  });
  if (progress) std::cerr << '\n';
  if (global.json)
    std::cout << evaluationJson(r).dump() << '\n';
  else
    printText(r);
}

// The solver variants evaluate can run (diagnoses and the paper's protocol).
void addSolverVariantOptions(CLI::App& cmd, EvaluateArgs& a) {
  cmd.add_flag("--analytic-no-cog", a.analytic_no_cog,
               "Diagnosis: analytic trunk without the silhouette CoG (paper's hand-attraction-only variant)");
  cmd.add_option("--pik-hierarchy", a.pik_hierarchy,
                 "PIK task hierarchy: paper (Table 1, to reproduce Table 2) or reachlab (adds the vision "
                 "head goal and the thorax facing two-handed work)")
      ->check(namesOf(ik::kPikHierarchyNames))
      ->capture_default_str();
  cmd.add_option(
         "--pik-body", a.pik_body,
         "Body of the reachlab PIKs: pelvis (the default: a floating pelvis on two-bone legs standing on "
         "vision's foot goals: knee bends, weight shifts, steps; head height goal; balance over the feet "
         "toward the measured CoG) or virtual_foot (rigid lower body on a virtual foot, paper 6.1). The "
         "paper hierarchy always uses virtual_foot")
      ->check(namesOf(ik::kBodyLayoutNames))
      ->capture_default_str();
  cmd.add_option("--analytic-trunk", a.analytic_trunk,
                 "Analytic trunk model: balanced (lower body, back and thorax balance head and CoG) or paper "
                 "(one rigid trunk along head - CoG, paper 5.1)")
      ->check(namesOf(ik::kAnalyticTrunkModelNames))
      ->capture_default_str();
  cmd.add_option("--pik-cold-start", a.pik_cold_start,
                 "Steps every PIK may take on the first frame, from the calibration posture; 0 = each PIK's "
                 "own budget (the paper's protocol, to reproduce Table 2's PIK + 1 lag)")
      ->check(CLI::Range(0, 1000))
      ->capture_default_str();
}

const CommandRegistration registration(61, [](CLI::App& root, const GlobalOptions& options) {
  auto* cmd = root.add_subcommand(
      "evaluate", "Synthetic performer through the live pipeline: Table 2 and errors against ground truth");
  auto a = std::make_shared<EvaluateArgs>();
  cmd->add_option("--motion", a->motion,
                  "Built-in motion (" + pipeline::motionNamesText() + ") or a .bvh file")
      ->capture_default_str();
  // Checked by the map reader (exit 3 naming the file: missing, a directory, malformed), not
  // by CLI11's ExistingFile (exit 2, a usage error, for a directory).
  cmd->add_option("--skeleton-map", a->skeleton_map, "BVH joint mapping file for non-CMU skeletons");
  cmd->add_option("--resolution", a->resolution, "Image size WxH")->capture_default_str();
  cmd->add_option(
      "--scene", a->scene,
      "Built-in scene (behind-cube, side-box, workbench) or scene file: collision precision/recall "
      "against the performer's true body and reach tags");
  cmd->add_option(
      "--settings", a->settings,
      "Pipeline settings JSON (vision; collision.near_miss_distance, reach.residual_threshold, ...)");
  cmd->add_option(
         "--analytic-settings", a->analytic_settings,
         "Analytic solver settings JSON (the keys of a session's analytic settings, e.g. "
         "pelvis_flexion_share, support_weight), for choosing model parameters on the tuning subset; "
         "trunk_model and use_cog come from --analytic-trunk and --analytic-no-cog")
      ->check(CLI::ExistingFile);
  cmd->add_option("--pik-settings", a->pik_settings,
                  "Numeric IK settings JSON (the keys of a session's numeric settings, e.g. "
                  "body.pelvis_rhythm, balance_target.cog_weight), for choosing model parameters on the "
                  "tuning subset; steps, hierarchy, body layout and first-frame steps come from the "
                  "options above")
      ->check(CLI::ExistingFile);
  cmd->add_option("--background", a->background,
                  "chroma: the green chroma-key studio; room: a textured room, segmented against the empty "
                  "room learned from the clip's first second")
      ->check(CLI::IsMember({"chroma", "room"}))
      ->capture_default_str();
  cmd->add_option("--room-style", a->room_style, "With --background room: 0 office, 1 workshop, 2 lab")
      ->check(CLI::Range(0, 2))
      ->capture_default_str();
  cmd->add_option(
      "--light-step", a->light_step,
      "SECONDS:GAIN: from then on (counted from the clip's start) the light is GAIN times as bright");
  cmd->add_option("--seed", a->seed, "Seed of the rendering noise")->capture_default_str();
  cmd->add_option("--seconds", a->seconds, "Evaluate only the first seconds (default: the whole motion)")
      ->check(CLI::NonNegativeNumber);
  cmd->add_option("--fps", a->fps, "Frames per second")->check(CLI::Range(1.0, 240.0))->capture_default_str();
  cmd->add_option("--noise", a->noise, "Sensor noise sigma, grey levels")
      ->check(CLI::Range(0.0, 50.0))
      ->capture_default_str();
  addSolverVariantOptions(*cmd, *a);
  addCalibrationOptions(*cmd, a->calibration);
  auto* suite = cmd->add_flag("--suite", a->suite,
                              "Every built-in motion (and every .bvh of --bvh-dir, each with NAME.map or "
                              "skeleton.map beside it): one table, tuning subset and held-out motions apart");
  cmd->add_option("--bvh-dir", a->bvh_dir, "With --suite: also every BVH file of this folder")
      ->check(CLI::ExistingDirectory)
      ->needs(suite);
  suite->excludes(cmd->get_option("--motion"));
  cmd->add_flag("--room-column", a->room_column,
                "With --suite: also run every clip in the textured room (--room-style) and show its vision "
                "beside the studio's (issue 21's targets judged on it)")
      ->needs(suite);
  cmd->add_flag("--truth-goals", a->truth_goals,
                "Diagnosis: solvers get the true head, wrists, CoM (as the CoG) and ankles (as planted foot "
                "goals) instead of the vision goals");
  cmd->callback([a, &options] { runEvaluate(*a, options); });
});

}  // namespace
}  // namespace reachlab::cli
