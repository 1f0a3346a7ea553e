// Builds a frame source and the per-frame processor from what the user chose in the panel
// (or on the command line), the same way for the window and for the headless rate run, so
// both measure the same clip through the same stages.
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "reachlab/ik/scene.h"
#include "reachlab/ik/skeleton.h"
#include "reachlab/pipeline/calibration/stereo_calibration.h"
#include "reachlab/pipeline/frame/runner.h"
#include "reachlab/pipeline/settings/pipeline_settings.h"
#include "reachlab/pipeline/vision/scene_background.h"
#include "reachlab/widgets/control_panel.h"

namespace reachlab::pipeline {
class CollisionStage;
}  // namespace reachlab::pipeline

namespace reachlab::app {
class RetunableSolver;
}  // namespace reachlab::app

namespace reachlab::app {

struct OpenedPipeline {
  std::unique_ptr<pipeline::FrameSource> source;
  std::unique_ptr<pipeline::FrameProcessor> processor;
  std::optional<pipeline::StereoCalibration> calibration;  // for overlays and the 3D frusta
  ik::Skeleton skeleton;                                   // what the solvers use
  std::optional<ik::Skeleton> truth_skeleton;              // the synthetic performer's own
  pipeline::PipelineSettings settings;                     // the vision stages' settings
  std::string description;                                 // the source's describe()
  // The solvers inside `processor`, owned by it: touch them only from Runner commands (they
  // live on the worker). Null when that solver is not in the chain.
  RetunableSolver* analytic = nullptr;
  RetunableSolver* numeric = nullptr;
  // The pipeline's collision + reach stage (shared by its two posture stages inside
  // `processor`), same rule as the solvers.
  pipeline::CollisionStage* collision = nullptr;
  widgets::SolverTuning tuning;  // the values the solvers started with
  // The empty scene the vision segments against (the calibrated one), and the pairs the app
  // should capture as the empty scene when the runner starts (the synthetic room's empty
  // start when no empty scene is known yet; 0: none).
  std::optional<pipeline::StereoBackground> background;
  int capture_background_frames = 0;
  std::string background_problem;  // why the calibrated empty scene was not used ("" when it was)
};

// Source kinds this build can open, and the built-in motion names (default first).
std::vector<widgets::SourceKind> availableSourceKinds();
std::vector<std::string> builtinMotions();

// What a calibration replaces in the chain; each empty member keeps the source's own value
// (the skeleton: the synthetic performer's true one, else the default skeleton; the rig: the
// source's or the request's calibration file; the vision settings: the defaults).
struct PipelineCalibration {
  std::optional<ik::Skeleton> skeleton;
  std::optional<pipeline::StereoCalibration> calibration;
  std::optional<pipeline::PipelineSettings> settings;
  std::optional<pipeline::StereoBackground> background;  // the empty scene (calibration flow or a capture)
};

// Throws std::exception (invalid_argument, BvhError, ...) whose message names the problem:
// an unknown motion, a missing or malformed file, a camera that cannot be opened.
// The solvers start with `tuning`, when given.
OpenedPipeline openPipeline(const widgets::SourceRequest& request,
                            const std::optional<widgets::SolverTuning>& tuning = std::nullopt,
                            const ik::Scene& scene = {}, const PipelineCalibration& calibrated = {});

// The solvers' settings for a tuning: their defaults with the panel's values. What the worker's
// solvers start with (openPipeline) and what a recording stores for its reanalysis.
ik::AnalyticSettings analyticSettingsFor(const widgets::SolverTuning& tuning);
ik::PikSettings pikSettingsFor(const widgets::SolverTuning& tuning);

// Runner commands applying a tuning change to the solvers of an opened pipeline. They run on
// the worker; a value a solver rejects is reported through `on_error` (worker thread).
pipeline::Runner::Command tuningCommand(const OpenedPipeline& opened, const widgets::SolverTuning& tuning,
                                        std::function<void(const std::string&)> on_error);

// real_time and loop from the request; max_frames as given (0: no limit).
pipeline::RunnerOptions runnerOptionsFor(const widgets::SourceRequest& request, std::int64_t max_frames);

}  // namespace reachlab::app
