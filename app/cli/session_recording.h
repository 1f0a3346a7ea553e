// Recording a frame source into a session file from the CLI (`synth --out x.h5`, `track --out`):
// the full FramePipeline (vision, both solvers, collision + reach with a scene) on the Runner,
// every result to a SessionWriter.
#pragma once

#include <nlohmann/json.hpp>

#include <memory>
#include <optional>
#include <string>

#include "reachlab/ik/pik_solver.h"
#include "reachlab/ik/scene.h"
#include "reachlab/ik/skeleton.h"
#include "reachlab/pipeline/calibration/stereo_calibration.h"
#include "reachlab/pipeline/frame/runner.h"
#include "reachlab/pipeline/settings/pipeline_settings.h"
#include "reachlab/pipeline/sources/frame_source.h"
#include "reachlab/pipeline/vision/scene_background.h"
#include "reachlab/sessions/session_writer.h"

namespace reachlab::cli {

struct RecordingRequest {
  std::unique_ptr<pipeline::FrameSource> source;
  std::optional<pipeline::StereoCalibration> calibration;  // default: the source's own
  ik::Skeleton skeleton;
  pipeline::PipelineSettings settings;                   // recorded in /settings "pipeline"
  ik::PikSettings pik;                                   // the numeric solver's, recorded in /settings "pik"
  std::optional<ik::Scene> scene;                        // collision + reach stage, recorded in /scene
  std::optional<pipeline::StereoBackground> background;  // the empty scene, recorded in /background
  std::string path;
  sessions::SessionWriterOptions writer;
  bool real_time = false;
  bool progress = false;                 // "recording: N frames" on stderr
  std::int64_t max_frames = 0;           // 0: the whole source
  pipeline::Runner::FrameSink observer;  // also gets every result (on the worker; must not block)
};

struct RecordingSummary {
  sessions::SessionWriterStats stats;
  double wall_s = 0;
  std::int64_t frames = 0;
  std::string source;
};

// Runs the request's source through a FramePipeline (vision + analytic + PIK 5 steps, and the
// collision + reach stage with a scene) as fast as the machine allows (or paced to real time)
// and records it to request.path with every setting, the calibration, skeleton and scene.
// Throws InputError when there is no calibration or the scene is unusable, std::runtime_error
// when recording fails.
RecordingSummary recordSession(RecordingRequest request);

// What `synth --out` and `track --out` print about a recording: frames, drops, bytes, rates.
nlohmann::json recordingJson(const std::string& path, const RecordingSummary& summary);

// `--scene NAME|FILE` (track, evaluate, synth --out): a built-in scene or a scene file; an
// InputError (exit 3) naming the file/field or listing the built-in names otherwise.
ik::Scene sceneArgument(const std::string& name_or_file);

// Text progress bar on stderr: "\r  label [#####.....]  45 %".
void printProgress(const std::string& label, double fraction);

}  // namespace reachlab::cli
