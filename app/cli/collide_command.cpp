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
#include "reachlab/pipeline/evaluation/evaluation.h"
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

struct SolverScore {
  pipeline::CollisionConfusion frames;  // frame by frame, the solver's collision flag against the truth's
  std::vector<int> onset_error;         // frames between the true and the detected first contact, per clip
  double depth_sum = 0.0;
  int depth_frames = 0;
};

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
  const std::vector<std::string> motions =
      a.motions.empty() ? std::vector<std::string>{"forward-reach"} : a.motions;

  std::shared_ptr<pipeline::CollisionStage> stage;
  std::array<SolverScore, 2> score;
  std::vector<double> stage_us;
  int frames_total = 0, truth_frames = 0;
  json clips = json::array();
  for (const std::string& motion : motions) {
    pipeline::SyntheticSourceOptions o;
    o.motion = motion;
    o.frame_rate = a.fps;
    o.seconds = a.seconds;
    o.rig.image_size = parseResolution(a.resolution);
    o.appearance.seed = a.seed;
    std::unique_ptr<pipeline::SyntheticSource> source;
    pipeline::OperatorOptions clicking = a.calibration;
    clicking.seed = a.seed;
    try {
      source = std::make_unique<pipeline::SyntheticSource>(o);
      source->truthAtFrame(source->emptyFrameCount() +
                           clicking.frame);  // the calibration frame is in the clip
    } catch (const std::invalid_argument& e) {
      throw InputError(e.what());
    }
    // The skeleton an operator clicks on a frame of the clip, as on a person.
    const ik::Skeleton skeleton = pipeline::clickCalibration(*source, clicking).skeleton;
    if (!stage) stage = std::make_shared<pipeline::CollisionStage>(scene, skeleton);
    stage->setSkeleton(skeleton);
    ik::PikSettings pik;
    pik.steps = a.pik_steps;
    ik::AnalyticSettings analytic_settings;
    analytic_settings.trunk_model =
        valueNamed<ik::AnalyticTrunkModel>(a.analytic_trunk, ik::kAnalyticTrunkModelNames);
    // With vision the live chain runs (the one stage shared across the clips); with truth goals
    // the two solvers and the stage are called directly.
    ik::AnalyticSolver analytic(skeleton, analytic_settings);
    ik::PikSolver numeric(skeleton, pik);
    pipeline::BuiltPipeline built;
    if (vision) {
      pipeline::PipelineSpec spec;
      spec.calibration = source->rig();
      spec.skeleton = skeleton;
      spec.analytic = analytic_settings;
      spec.numeric = pik;
      spec.shared_stage = stage;
      built = pipeline::buildFramePipeline(spec);
    }
    std::array<int, 2> first_detected{-1, -1};
    int first_true = -1, frame_no = 0;
    double truth_closest = std::numeric_limits<double>::infinity();
    pipeline::StereoFrame frame;
    for (;; ++frame_no) {
      const pipeline::SourceStatus status = source->next(frame);
      if (status.state == pipeline::SourceState::EndOfStream) break;
      if (status.state != pipeline::SourceState::Ok) throw std::runtime_error(status.message);
      pipeline::FrameResult result;
      result.index = frame.index;
      result.t_s = frame.t_s;
      result.left = frame.left;
      result.right = frame.right;
      result.truth = frame.truth;
      if (vision) {
        built.pipeline->process(frame, result);
      } else {
        // Goals straight from the truth: isolates IK + collision from the vision errors.
        const auto& p = frame.truth->p_W;
        result.goals.head_W = p[ik::index(ik::Joint::Head)];
        result.goals.wrist_left_W = p[ik::index(ik::Joint::WristLeft)];
        result.goals.wrist_right_W = p[ik::index(ik::Joint::WristRight)];
        result.goals.cog_W = frame.truth->com_W;
        result.analytic = analytic.solve(result.goals);
        result.numeric = numeric.solve(result.goals);
        stage->process(result);
      }
      stage_us.push_back(result.timings.collision_us + result.timings.reach_us);
      const bool truth = result.collision_truth.colliding();
      truth_closest = std::min(truth_closest, result.collision_truth.min_distance);
      if (truth && first_true < 0) first_true = frame_no;
      truth_frames += truth;
      const std::array<const ik::CollisionReport*, 2> reports = {&result.collision_analytic,
                                                                 &result.collision_numeric};
      for (std::size_t s = 0; s < 2; ++s) {
        if (!reports[s]->evaluated) continue;
        score[s].frames.add(reports[s]->colliding(), truth);
        if (reports[s]->colliding() && first_detected[s] < 0) first_detected[s] = frame_no;
        if (reports[s]->colliding() && truth) {
          score[s].depth_sum += -reports[s]->min_distance;
          ++score[s].depth_frames;
        }
      }
      ++frames_total;
    }
    json clip = {{"motion", motion},
                 {"frames", frame_no},
                 {"first_true_collision_frame", first_true},
                 {"truth_min_distance_m", truth_closest}};
    for (std::size_t s = 0; s < 2; ++s) {
      clip[s == 0 ? "first_detected_analytic" : "first_detected_numeric"] = first_detected[s];
      if (first_true >= 0 && first_detected[s] >= 0)
        score[s].onset_error.push_back(first_detected[s] - first_true);
    }
    clips.push_back(clip);
  }

  const ik::ReachSummary analytic_summary = stage->summary(ik::SolverKind::Analytic);
  const ik::ReachSummary numeric_summary = stage->summary(ik::SolverKind::Numeric);
  const char* goal_source =
      vision ? "vision pipeline on the rendered stereo pair"
             : "GROUND-TRUTH wrist/head/CoM goals (vision bypassed, not the vision-driven result)";
  if (global.json) {
    json out;
    out["scene"] = scene.name;
    out["goals"] = vision ? "vision" : "ground_truth";
    out["clips"] = clips;
    out["frames"] = frames_total;
    out["true_collision_frames"] = truth_frames;
    for (std::size_t s = 0; s < 2; ++s) {
      const SolverScore& sc = score[s];
      out[s == 0 ? "analytic" : "numeric"] = {
          {"tp", sc.frames.true_positive},
          {"fp", sc.frames.false_positive},
          {"fn", sc.frames.false_negative},
          {"tn", sc.frames.true_negative},
          {"precision", ratio(sc.frames.precision())},
          {"recall", ratio(sc.frames.recall())},
          {"onset_error_frames", sc.onset_error},
          {"mean_depth_m", sc.depth_frames ? json(sc.depth_sum / sc.depth_frames) : json(nullptr)}};
    }
    out["stage_us_median"] = pipeline::medianOf(stage_us);
    out["reach"] = {{"analytic", summaryJson(analytic_summary, scene)},
                    {"numeric", summaryJson(numeric_summary, scene)}};
    std::cout << out.dump() << '\n';
    return;
  }
  std::cout << "scene " << scene.name << " (" << scene.obstacles.size() << " obstacles, "
            << scene.targets.size() << " targets); goals: " << goal_source << "\n";
  for (const auto& c : clips)
    std::cout << "  clip " << c["motion"].get<std::string>() << ": " << c["frames"]
              << " frames, first true collision at frame " << c["first_true_collision_frame"]
              << ", first detected: analytic " << c["first_detected_analytic"] << ", numeric "
              << c["first_detected_numeric"] << "; truth body's closest approach "
              << c["truth_min_distance_m"].get<double>() * 100 << " cm (negative: depth)\n";
  std::cout << "  frames with a true collision (truth body): " << truth_frames << " / " << frames_total
            << "\n";
  for (std::size_t s = 0; s < 2; ++s) {
    const pipeline::CollisionConfusion& c = score[s].frames;
    std::cout << "  " << (s == 0 ? "analytic" : "numeric ") << ": TP " << c.true_positive << "  FP "
              << c.false_positive << "  FN " << c.false_negative << "  TN " << c.true_negative
              << "   precision " << percent(c.precision()) << "   recall " << percent(c.recall()) << "\n";
  }
  std::cout << "  collision + reach stage: median " << std::setprecision(3) << pipeline::medianOf(stage_us)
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
