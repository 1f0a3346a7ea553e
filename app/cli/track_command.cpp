// `reachlab-cli track`: runs the per-frame pipeline (vision, and the IK solvers present) headless
// on a frame source and prints a per-effector summary; on synthetic clips, the 3D error.
#include <nlohmann/json.hpp>

#include <fstream>
#include <iostream>
#include <mutex>
#include <sstream>

#include "cli/command.h"
#include "reachlab/pipeline/frame_pipeline.h"
#include "reachlab/pipeline/frame_source_spec.h"
#include "reachlab/pipeline/runner.h"
#include "reachlab/pipeline/synthetic_source.h"
#include "reachlab/pipeline/tracking_evaluation.h"

namespace reachlab::cli {
namespace {

using namespace reachlab::pipeline;

struct TrackOptions {
  std::string source;
  std::string calib;
  std::string settings;
  std::int64_t frames = 0;
  double height = 1.75;
};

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

void runTrack(const TrackOptions& o, const GlobalOptions& global) {
  std::unique_ptr<FrameSource> source;
  StereoCalibration calib;
  ik::Skeleton skeleton = ik::defaultSkeleton(o.height);
  if (o.source.rfind("synth:", 0) == 0) {
    SyntheticSourceOptions options;
    options.motion = o.source.substr(6);
    options.subject_height = o.height;
    std::unique_ptr<SyntheticSource> synth;
    try {
      synth = std::make_unique<SyntheticSource>(options);
    } catch (const std::exception& e) {
      throw InputError(std::string("--source ") + o.source + ": " + e.what());
    }
    // The synthetic rig is the calibration; the skeleton is the one a perfect operator's
    // calibration clicks would give.
    calib = synth->rig();
    skeleton = synth->trueSkeleton();
    if (!o.calib.empty()) calib = loadCalibration(o.calib);
    source = std::move(synth);
  } else {
    if (o.calib.empty()) throw InputError("--calib is required for --source " + o.source);
    calib = loadCalibration(o.calib);
    try {
      source = openFrameSource(o.source);
    } catch (const FrameSourceError& e) {
      throw InputError(std::string("--source: ") + e.what());
    }
  }
  PipelineSettings settings;
  if (!o.settings.empty()) {
    std::ifstream in(o.settings);
    if (!in) throw InputError("--settings " + o.settings + ": cannot open the file");
    std::stringstream text;
    text << in.rdbuf();
    try {
      settings = settingsFromJson(text.str());
    } catch (const SettingsError& e) {
      throw InputError(o.settings + ": " + e.what());
    }
  }
  const std::string description = source->describe();
  auto pipeline = makeFramePipeline(calib, skeleton, settings);
  RunnerOptions options;
  options.real_time = false;
  options.max_frames = o.frames;
  Runner runner(std::move(source), std::move(pipeline), options);
  std::mutex mutex;
  TrackingEvaluation evaluation;
  runner.setFrameSink([&](const Runner::ResultPtr& r) {
    std::lock_guard lock(mutex);
    evaluation.add(*r);
  });
  runner.start();
  RunnerState state = RunnerState::Running;
  while ((state = runner.waitUntilNotRunning(1.0)) == RunnerState::Running) {
  }
  const RunnerStats stats = runner.stats();
  runner.stop();
  if (state == RunnerState::Failed) throw std::runtime_error("track: " + stats.last_message);
  std::lock_guard lock(mutex);
  const TrackingEvaluation::Report r = evaluation.report();
  if (global.json) {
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
    std::cout << out.dump() << '\n';
  } else {
    printText(description, r);
  }
}

const CommandRegistration registration(30, [](CLI::App& root, const GlobalOptions& options) {
  auto* cmd = root.add_subcommand("track",
                                  "Run vision (and IK) headless on a source; per-effector summary and "
                                  "3D error on synthetic clips");
  auto o = std::make_shared<TrackOptions>();
  cmd->add_option("--source", o->source, "synth:NAME | video:L,R | images:L,R | camera:I,J")->required();
  cmd->add_option("--calib", o->calib, "Stereo calibration YAML (not needed for synth:)");
  cmd->add_option("--frames", o->frames, "Stop after this many frames (0: the whole source)")
      ->check(CLI::NonNegativeNumber);
  cmd->add_option("--settings", o->settings, "Pipeline settings JSON (fields absent keep their defaults)");
  cmd->add_option("--height", o->height, "Subject height, metres")->check(CLI::Range(1.0, 2.5));
  cmd->callback([&options, o] { runTrack(*o, options); });
});

}  // namespace
}  // namespace reachlab::cli
