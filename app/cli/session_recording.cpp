#include "cli/session_recording.h"

#include <chrono>
#include <cstdio>
#include <iostream>
#include <thread>

#include "cli/command.h"
#include "reachlab/ik/analytic_solver.h"
#include "reachlab/ik/pik_solver.h"
#include "reachlab/pipeline/frame_pipeline.h"
#include "reachlab/pipeline/runner.h"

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

RecordingSummary recordSession(std::unique_ptr<pipeline::FrameSource> source, const ik::Skeleton& skeleton,
                               const std::string& path, const sessions::SessionWriterOptions& options,
                               bool real_time, bool progress) {
  const auto calibration = source->calibration();
  if (!calibration)
    throw InputError("the source '" + source->describe() + "' has no calibration to record with");
  pipeline::PipelineSettings settings;
  sessions::SessionMetadata meta;
  meta.source = source->describe();
  meta.frame_rate = source->frameRate();
  meta.calibration = *calibration;
  meta.skeleton = skeleton;
  meta.settings_json["pipeline"] = pipeline::settingsToJson(settings);
  meta.settings_json["pik"] = R"({"steps":5})";
  RecordingSummary summary;
  summary.source = meta.source;
  auto processor = std::make_unique<pipeline::FramePipeline>(*calibration, skeleton, settings,
                                                             std::make_unique<ik::AnalyticSolver>(skeleton),
                                                             std::make_unique<ik::PikSolver>(skeleton));
  sessions::SessionWriter writer(path, meta, options);
  pipeline::RunnerOptions runner_options;
  runner_options.real_time = real_time;
  pipeline::Runner runner(std::move(source), std::move(processor), runner_options);
  runner.setFrameSink(writer.sink());
  const auto t0 = std::chrono::steady_clock::now();
  runner.start();
  while (runner.waitUntilNotRunning(0.25) == pipeline::RunnerState::Running) {
    if (progress)
      std::fprintf(stderr, "\r  recording: %lld frames",
                   static_cast<long long>(runner.stats().frames_processed));
  }
  const pipeline::RunnerStats stats = runner.stats();
  runner.stop();
  summary.stats = writer.close();
  summary.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  summary.frames = stats.frames_processed;
  if (progress) std::fprintf(stderr, "\n");
  if (stats.state == pipeline::RunnerState::Failed)
    throw std::runtime_error("recording stopped: " + stats.last_message);
  if (summary.stats.failed) throw std::runtime_error(summary.stats.error);
  return summary;
}

}  // namespace reachlab::cli
