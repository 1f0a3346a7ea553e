// `reachlab-cli track`: runs the per-frame pipeline (vision, and the IK solvers present) headless
// on a frame source and prints a per-effector summary; on synthetic clips, the 3D error. With
// --scene the collision + reach stage runs too; with --out session.h5 everything is recorded
// (the same writer as `synth --out`, images as the user chooses).
#include <nlohmann/json.hpp>

#include <unistd.h>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <mutex>
#include <sstream>

#include "cli/cli_values.h"
#include "cli/command.h"
#include "cli/session_recording.h"
#include "reachlab/pipeline/evaluation/collision_evaluation.h"
#include "reachlab/pipeline/evaluation/tracking_evaluation.h"
#include "reachlab/pipeline/frame/collision_stage.h"
#include "reachlab/pipeline/frame/frame_pipeline.h"
#include "reachlab/pipeline/frame/pipeline_builder.h"
#include "reachlab/pipeline/frame/runner.h"
#include "reachlab/pipeline/performer/simulated_operator.h"
#include "reachlab/pipeline/performer/synthetic_source.h"
#include "reachlab/pipeline/sources/frame_source_spec.h"
#include "reachlab/pipeline/vision/empty_scene.h"

namespace reachlab::cli {
namespace {

using namespace reachlab::pipeline;

struct TrackOptions {
  std::string source;
  std::string calib;
  std::string settings;
  std::int64_t frames = 0;
  double height = 1.75;
  std::string scene;  // built-in scene name or scene file
  std::string out;    // session file (.h5)
  std::string images = "none";
  bool real_time = false;
  std::string background;                 // DIR | LEFT,RIGHT | first:SECONDS
  int room = -1;                          // synth: a textured room of this style (-1: the green studio)
  std::uint64_t seed = 1;                 // synthetic sources: rendering noise and calibration clicks
  pipeline::OperatorOptions calibration;  // synthetic sources: clicked on a frame of the clip
  std::string pik_body = std::string(ik::layoutName(ik::PikSettings{}.body.layout));
};

// The numeric solver's settings: the defaults on the chosen body.
ik::PikSettings pikSettingsOf(const TrackOptions& o) {
  ik::PikSettings pik;
  pik.body.layout = valueNamed<ik::BodyLayout>(o.pik_body, ik::kBodyLayoutNames);
  return pik;
}

nlohmann::json summaryJson(const ErrorSummary& s) {
  return {{"count", s.count},     {"rmse_m", s.rmse}, {"mean_m", s.mean},
          {"median_m", s.median}, {"p95_m", s.p95},   {"max_m", s.max}};
}

std::string mm(double m) {
  std::ostringstream out;
  out.setf(std::ios::fixed);
  out.precision(1);
  out << m * 1000.0;
  return out.str();
}

StereoCalibration loadCalibration(const std::string& path) {
  try {
    return loadStereoCalibration(path);
  } catch (const CalibrationError& e) {
    throw InputError(std::string("--calib ") + path + ": " + e.what());
  }
}

void printText(const std::string& source, const TrackingEvaluation::Report& r) {
  std::cout << "source " << source << ": " << r.frames << " frames, vision median " << r.vision_us_median
            << " us/frame\n";
  std::cout << "effector     tracked occluded predicted lost\n";
  for (std::size_t e = 0; e < kEffectorCount; ++e) {
    std::string name(effectorName(static_cast<Effector>(e)));
    name.resize(12, ' ');
    std::cout << name;
    for (int s = 0; s < 4; ++s) std::cout << " " << r.state_frames[e][s];
    std::cout << "\n";
  }
  if (r.frames_with_truth == 0) return;
  std::cout
      << "3D error vs truth (mm): rmse / median / p95 / max  [n]; close = hands crossing or near the face ("
      << r.close_frames << " frames)\n";
  const char* names[3] = {"head        ", "wrist_left  ", "wrist_right "};
  for (int k = 0; k < 3; ++k) {
    auto line = [](const ErrorSummary& s) {
      return mm(s.rmse) + " / " + mm(s.median) + " / " + mm(s.p95) + " / " + mm(s.max) + " [" +
             std::to_string(s.count) + "]";
    };
    std::cout << names[k] << " all " << line(r.all[k]) << "   clear " << line(r.clear[k]) << "   close "
              << line(r.close[k]) << "   no goal " << r.missing_goal[k] << "\n";
  }
  std::cout << "swap frames (left, right): " << r.swap_frames[0] << ", " << r.swap_frames[1] << "\n";
  std::cout << "silhouette CoG vs true CoM (mm): rmse " << mm(r.cog_to_com.rmse) << "\n";
}

// The --json report of a run: tracker states, errors against the truth, collisions and reach tags.
nlohmann::json trackJson(const std::string& description, const TrackingEvaluation::Report& r,
                         const std::optional<ik::Scene>& scene, const CollisionTally& collisions) {
  nlohmann::json out;
  out["source"] = description;
  out["frames"] = r.frames;
  out["vision_us_median"] = r.vision_us_median;
  for (std::size_t e = 0; e < kEffectorCount; ++e) {
    nlohmann::json states;
    for (int s = 0; s < 4; ++s)
      states[std::string(trackStateName(static_cast<TrackState>(s)))] = r.state_frames[e][s];
    out["states"][std::string(effectorName(static_cast<Effector>(e)))] = states;
  }
  if (r.frames_with_truth > 0) {
    const char* names[3] = {"head", "wrist_left", "wrist_right"};
    for (int k = 0; k < 3; ++k)
      out["error"][names[k]] = {{"all", summaryJson(r.all[k])},
                                {"clear", summaryJson(r.clear[k])},
                                {"close", summaryJson(r.close[k])},
                                {"no_goal_frames", r.missing_goal[k]}};
    out["close_frames"] = r.close_frames;
    out["swap_frames"] = {r.swap_frames[0], r.swap_frames[1]};
    out["cog_to_com"] = summaryJson(r.cog_to_com);
  }
  if (scene) {
    const auto tags = [&](std::size_t solver) {
      return nlohmann::json{{"reachable", collisions.tags[solver][0]},
                            {"unreachable", collisions.tags[solver][1]},
                            {"collision", collisions.tags[solver][2]}};
    };
    out["scene"] = scene->name;
    out["collision"] = {
        {"frames_colliding",
         {{"analytic", collisions.analytic}, {"numeric", collisions.numeric}, {"truth", collisions.truth}}}};
    out["reach"] = {{"analytic", tags(0)}, {"numeric", tags(1)}};
  }
  return out;
}

// The source `--source` names, its calibration and the skeleton the solvers use: on a synthetic
// source the rig and what an operator clicks on a frame of the clip.
struct TrackSource {
  std::unique_ptr<FrameSource> source;
  StereoCalibration calib;
  ik::Skeleton skeleton;
};

TrackSource openTrackSource(const TrackOptions& o) {
  TrackSource t;
  t.skeleton = ik::defaultSkeleton(o.height);
  if (o.source.rfind("synth:", 0) == 0) {
    SyntheticSourceOptions options;
    options.motion = o.source.substr(6);
    options.subject_height = o.height;
    if (o.room >= 0) {  // the room starts empty: what --background first:SECONDS learns
      options.appearance.chroma_key = false;
      options.appearance.room_style = o.room;
      options.empty_seconds = kRoomEmptySeconds;
    }
    options.appearance.seed = o.seed;
    OperatorOptions clicking = o.calibration;
    clicking.seed = o.seed;
    std::unique_ptr<SyntheticSource> synth;
    try {
      synth = std::make_unique<SyntheticSource>(options);
      synth->truthAtFrame(synth->emptyFrameCount() + clicking.frame);  // the calibration frame is in the clip
    } catch (const std::exception& e) {
      throw InputError(std::string("--source ") + o.source + ": " + e.what());
    }
    // The synthetic rig is the calibration; the skeleton is what an operator clicks on a frame
    // of the clip, as on a person.
    t.calib = synth->rig();
    t.skeleton = clickCalibration(*synth, clicking).skeleton;
    if (!o.calib.empty()) t.calib = loadCalibration(o.calib);
    t.source = std::move(synth);
  } else {
    // The source first: a misspelt source is the problem to report, not the missing --calib.
    try {
      t.source = openFrameSource(o.source);
    } catch (const FrameSourceError& e) {
      throw InputError(std::string("--source: ") + e.what());
    }
    if (o.calib.empty()) throw InputError("--calib is required for --source " + o.source);
    t.calib = loadCalibration(o.calib);
  }
  return t;
}

// The pipeline run without recording, every result handed to `observe`.
void runLive(const TrackOptions& o, std::unique_ptr<FrameSource> source, const StereoCalibration& calib,
             const ik::Skeleton& skeleton, const PipelineSettings& settings,
             const std::optional<StereoBackground>& background, const std::optional<ik::Scene>& scene,
             const Runner::FrameSink& observe) {
  PipelineSpec spec;
  spec.calibration = calib;
  spec.skeleton = skeleton;
  spec.settings = settings;
  spec.background = background;
  spec.scene = scene;
  spec.truth_skeleton = source->truthSkeleton();
  spec.numeric = pikSettingsOf(o);
  BuiltPipeline built;
  try {
    built = buildFramePipeline(spec);
  } catch (const std::invalid_argument& e) {
    throw InputError(e.what());
  }
  if (!built.background_problem.empty()) throw InputError("--background: " + built.background_problem);
  std::unique_ptr<FramePipeline> pipeline = std::move(built.pipeline);
  RunnerOptions options;
  options.real_time = o.real_time;
  options.max_frames = o.frames;
  Runner runner(std::move(source), std::move(pipeline), options);
  runner.setFrameSink(observe);
  runner.start();
  RunnerState state = RunnerState::Running;
  while ((state = runner.waitUntilNotRunning(1.0)) == RunnerState::Running) {
  }
  const RunnerStats stats = runner.stats();
  runner.stop();
  if (state == RunnerState::Failed) throw std::runtime_error("track: " + stats.last_message);
}

// The pipeline settings of --settings, and the empty scene of --background (learned from the
// source's first frames or a folder) with the segmentation that needs it.
PipelineSettings trackSettings(const TrackOptions& o, FrameSource& source, const StereoCalibration& calib,
                               std::optional<StereoBackground>& background) {
  PipelineSettings settings;
  if (!o.settings.empty()) {
    try {
      settings = settingsFromJson(settingsFileText(o.settings));
    } catch (const SettingsError& e) {
      throw InputError(o.settings + ": " + e.what());
    }
  }
  if (!o.background.empty()) {
    EmptySceneSpec spec;
    try {
      spec = parseEmptySceneSpec(o.background);
    } catch (const std::invalid_argument& e) {
      throw CLI::ValidationError("--background", e.what());
    }
    try {
      background = learnEmptyScene(spec, source, calib.image_size);
    } catch (const std::exception& e) {
      throw InputError(std::string("--background: ") + e.what());
    }
    settings.segmentation.method = SegmentationMethod::EmptyScene;
  } else if (settings.segmentation.method == SegmentationMethod::EmptyScene) {
    throw CLI::ValidationError(
        "--background",
        "the settings segment against the empty scene (empty_scene): say where it comes "
        "from with --background DIR|LEFT,RIGHT|first:SECONDS");
  }
  return settings;
}

void runTrack(const TrackOptions& o, const GlobalOptions& global) {
  TrackSource opened = openTrackSource(o);
  std::unique_ptr<FrameSource>& source = opened.source;
  const StereoCalibration& calib = opened.calib;
  const ik::Skeleton& skeleton = opened.skeleton;
  std::optional<StereoBackground> background;
  const PipelineSettings settings = trackSettings(o, *source, calib, background);
  const std::string description = source->describe();
  std::optional<ik::Scene> scene;
  if (!o.scene.empty()) scene = sceneArgument(o.scene);
  std::mutex mutex;
  TrackingEvaluation evaluation;
  CollisionTally collisions;
  const auto observe = [&](const Runner::ResultPtr& r) {
    std::lock_guard lock(mutex);
    evaluation.add(*r);
    collisions.add(*r);
  };
  std::optional<RecordingSummary> recorded;
  if (!o.out.empty()) {
    if (std::filesystem::path(o.out).extension() != ".h5")
      throw InputError("--out " + o.out + ": a session file must end in .h5");
    RecordingRequest request;
    request.source = std::move(source);
    request.calibration = calib;
    request.skeleton = skeleton;
    request.settings = settings;
    request.scene = scene;
    request.background = background;
    request.pik = pikSettingsOf(o);
    request.path = o.out;
    request.writer.images = sessions::parseImageStorage(o.images);
    request.real_time = o.real_time;
    request.max_frames = o.frames;
    request.observer = observe;
    request.progress = !global.json && isatty(STDERR_FILENO);
    recorded = recordSession(std::move(request));
  } else {
    runLive(o, std::move(source), calib, skeleton, settings, background, scene, observe);
  }
  std::lock_guard lock(mutex);
  const TrackingEvaluation::Report r = evaluation.report();
  if (global.json) {
    nlohmann::json out = trackJson(description, r, scene, collisions);
    if (recorded) out["session"] = recordingJson(o.out, *recorded);
    std::cout << out.dump() << '\n';
  } else {
    printText(description, r);
    if (scene)
      std::cout << "scene " << scene->name << ": colliding frames analytic " << collisions.analytic
                << ", numeric " << collisions.numeric << ", true body " << collisions.truth << " (of "
                << collisions.frames << ")\n";
    if (recorded) std::cout << "recorded " << recordingJson(o.out, *recorded).dump() << "\n";
  }
}

const CommandRegistration registration(30, [](CLI::App& root, const GlobalOptions& options) {
  auto* cmd = root.add_subcommand("track",
                                  "Run vision (and IK) headless on a source; per-effector summary and "
                                  "3D error on synthetic clips");
  auto o = std::make_shared<TrackOptions>();
  cmd->add_option(
         "--source", o->source,
         "synth:NAME (a built-in motion) | synth:FILE.bvh (a BVH clip on the performer, its map beside it "
         "or the CMU names) | video:L,R | images:L,R | camera:I,J")
      ->required();
  cmd->add_option("--calib", o->calib, "Stereo calibration YAML (not needed for synth:)");
  cmd->add_option("--frames", o->frames, "Stop after this many frames (0: the whole source)")
      ->check(CLI::NonNegativeNumber);
  cmd->add_option("--settings", o->settings, "Pipeline settings JSON (fields absent keep their defaults)");
  cmd->add_option("--height", o->height, "Subject height, metres")->check(CLI::Range(1.0, 2.5));
  cmd->add_option("--scene", o->scene,
                  "Collision + reach stage with a built-in scene (behind-cube, side-box, workbench) or a "
                  "scene file");
  cmd->add_option("--out", o->out, "Record everything to this session file (.h5)");
  cmd->add_option("--images", o->images, "Stereo frames in the session: none, raw, jpeg, png")
      ->check(CLI::IsMember({"none", "raw", "jpeg", "png"}))
      ->capture_default_str();
  cmd->add_flag("--real-time", o->real_time, "Pace file and synthetic sources at their frame rate");
  cmd->add_option(
      "--background", o->background,
      "Segment against the empty scene (no green screen): DIR (its left*/right* images), LEFT,RIGHT "
      "(folders or globs) or first:SECONDS (the source's first seconds, the subject out of view)");
  cmd->add_option(
         "--room", o->room,
         "synth: only: the performer in a textured room (0 office, 1 workshop, 2 lab) that starts empty "
         "for 1 s (use with --background first:1)")
      ->check(CLI::Range(0, 2));
  cmd->add_option("--seed", o->seed, "synth: only: seed of the rendering noise and of the calibration clicks")
      ->capture_default_str();
  cmd->add_option(
         "--pik-body", o->pik_body,
         "Body of the numeric IK: pelvis (the default, on legs: knee bends, weight shifts, steps, bows "
         "from the hips) or virtual_foot (the paper's rigid lower body), recorded with the session")
      ->check(namesOf(ik::kBodyLayoutNames))
      ->capture_default_str();
  addCalibrationOptions(*cmd, o->calibration);
  cmd->callback([&options, o] { runTrack(*o, options); });
});

}  // namespace
}  // namespace reachlab::cli
