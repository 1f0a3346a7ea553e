#include "cli/session_recording.h"

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <thread>

#include "cli/command.h"
#include "reachlab/ik/analytic_solver.h"
#include "reachlab/ik/pik_solver.h"
#include "reachlab/pipeline/frame/collision_stage.h"
#include "reachlab/pipeline/frame/frame_pipeline.h"
#include "reachlab/pipeline/frame/pipeline_builder.h"
#include "reachlab/pipeline/scene/scene_file.h"
#include "reachlab/pipeline/settings/solver_settings_json.h"

namespace reachlab::cli {

void printProgress(const std::string& label, double fraction) {
  const int width = 40;
  const int filled = static_cast<int>(fraction * width + 0.5);
  std::fprintf(stderr, "\r  %s [%s%s] %3d %%", label.c_str(),
               std::string(static_cast<std::size_t>(filled), '#').c_str(),
               std::string(static_cast<std::size_t>(width - filled), '.').c_str(),
               static_cast<int>(fraction * 100 + 0.5));
  if (fraction >= 1.0) std::fprintf(stderr, "\n");
  std::fflush(stderr);
}

nlohmann::json recordingJson(const std::string& path, const RecordingSummary& r) {
  std::error_code ec;
  const auto bytes = std::filesystem::file_size(path, ec);
  const double file_bytes = ec ? 0.0 : static_cast<double>(bytes);
  return {{"out", path},
          {"frames", r.frames},
          {"frames_written", r.stats.frames_written},
          {"frames_dropped", r.stats.frames_dropped},
          {"images_dropped", r.stats.images_dropped},
          {"flushes", r.stats.flushes},
          {"image_bytes", r.stats.image_bytes},
          {"file_bytes", file_bytes},
          {"wall_s", r.wall_s},
          {"frames_per_second", r.wall_s > 0 ? r.stats.frames_written / r.wall_s : 0.0},
          {"write_mb_per_second", r.wall_s > 0 ? file_bytes / r.wall_s / 1e6 : 0.0}};
}

ik::Scene sceneArgument(const std::string& name_or_file) {
  try {
    return pipeline::loadScene(name_or_file);
  } catch (const pipeline::SceneError& e) {
    throw InputError("--scene: " + std::string(e.what()));
  }
}

RecordingSummary recordSession(RecordingRequest request) {
  auto& source = request.source;
  const auto calibration = request.calibration ? request.calibration : source->calibration();
  if (!calibration)
    throw InputError("the source '" + source->describe() + "' has no calibration to record with");
  const ik::Skeleton& skeleton = request.skeleton;
  const ik::AnalyticSettings analytic;
  const ik::PikSettings& pik = request.pik;  // 5 steps, the live budget, by default
  sessions::SessionMetadata meta;
  meta.source = source->describe();
  meta.frame_rate = source->frameRate();
  meta.calibration = *calibration;
  meta.skeleton = skeleton;
  meta.truth_skeleton = source->truthSkeleton();
  meta.settings_json["pipeline"] = pipeline::settingsToJson(request.settings);
  meta.settings_json["analytic"] = pipeline::analyticSettingsToJson(analytic);
  meta.settings_json["pik"] = pipeline::pikSettingsToJson(pik);
  meta.background = request.background;
  if (request.scene) sessions::setScene(meta, *request.scene);  // JSON and a copy of every mesh
  RecordingSummary summary;
  summary.source = meta.source;
  pipeline::PipelineSpec spec;
  spec.calibration = *calibration;
  spec.skeleton = skeleton;
  spec.settings = request.settings;
  spec.analytic = analytic;
  spec.numeric = pik;
  spec.background = request.background;
  spec.scene = request.scene;
  spec.truth_skeleton = source->truthSkeleton();
  pipeline::BuiltPipeline built;
  try {
    built = pipeline::buildFramePipeline(spec);
  } catch (const std::invalid_argument& e) {
    throw InputError(e.what());
  }
  if (!built.background_problem.empty()) throw InputError(built.background_problem);
  std::unique_ptr<pipeline::FramePipeline> processor = std::move(built.pipeline);
  sessions::SessionWriterOptions writer_options = request.writer;
  // As fast as possible: the pipeline may wait for the disk, so no frame or image is dropped.
  writer_options.wait_when_full = !request.real_time;
  sessions::SessionWriter writer(request.path, meta, writer_options);
  pipeline::RunnerOptions runner_options;
  runner_options.real_time = request.real_time;
  runner_options.max_frames = request.max_frames;
  pipeline::Runner runner(std::move(source), std::move(processor), runner_options);
  pipeline::Runner::FrameSink to_disk = writer.sink();
  if (request.observer)
    runner.setFrameSink([&to_disk, observer = request.observer](const pipeline::Runner::ResultPtr& r) {
      to_disk(r);
      observer(r);
    });
  else
    runner.setFrameSink(to_disk);
  const auto t0 = std::chrono::steady_clock::now();
  runner.start();
  while (runner.waitUntilNotRunning(0.25) == pipeline::RunnerState::Running) {
    if (request.progress)
      std::fprintf(stderr, "\r  recording: %lld frames",
                   static_cast<long long>(runner.stats().frames_processed));
  }
  const pipeline::RunnerStats stats = runner.stats();
  runner.stop();
  summary.stats = writer.close();
  summary.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  summary.frames = stats.frames_processed;
  if (request.progress) std::fprintf(stderr, "\n");
  if (stats.state == pipeline::RunnerState::Failed)
    throw std::runtime_error("recording stopped: " + stats.last_message);
  if (summary.stats.failed) throw std::runtime_error(summary.stats.error);
  return summary;
}

}  // namespace reachlab::cli
