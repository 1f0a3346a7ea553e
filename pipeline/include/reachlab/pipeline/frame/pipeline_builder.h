// One place that assembles a FramePipeline from what a site knows (the workstation, the
// recorder, `track`, `evaluate`, reanalysis, `collide`, the benchmark): the rig and skeleton,
// the settings, the two solvers, the empty scene and the scene's collision + reach stages.
#pragma once

#include <memory>
#include <optional>
#include <string>

#include "reachlab/ik/analytic_solver.h"
#include "reachlab/ik/pik_solver.h"
#include "reachlab/ik/scene.h"
#include "reachlab/ik/skeleton.h"
#include "reachlab/pipeline/calibration/stereo_calibration.h"
#include "reachlab/pipeline/frame/collision_stage.h"
#include "reachlab/pipeline/frame/frame_pipeline.h"
#include "reachlab/pipeline/settings/pipeline_settings.h"
#include "reachlab/pipeline/vision/scene_background.h"

namespace reachlab::pipeline {

struct PipelineSpec {
  StereoCalibration calibration;
  ik::Skeleton skeleton;
  PipelineSettings settings;
  // The solvers are ik::AnalyticSolver and ik::PikSolver with these settings, unless
  // buildFramePipeline is handed solvers of its own (the workstation's retunable ones).
  ik::AnalyticSettings analytic;
  ik::PikSettings numeric;
  // The empty scene vision segments against; one that does not fit the rig is left out and
  // BuiltPipeline::background_problem says why.
  std::optional<StereoBackground> background;
  // Collision + reach stages after the solvers: a stage built for `scene` with `collision`'s
  // settings, or `shared_stage` (a stage the caller keeps across clips, e.g. `collide`).
  std::optional<ik::Scene> scene;
  CollisionStageSettings collision;
  std::shared_ptr<CollisionStage> shared_stage;
  // The skeleton of the body the frames' truth belongs to (FrameSource::truthSkeleton): the
  // collision stage's true body takes its segment sizes, not `skeleton`'s clicked ones.
  std::optional<ik::Skeleton> truth_skeleton;
};

struct BuiltPipeline {
  std::unique_ptr<FramePipeline> pipeline;
  std::shared_ptr<CollisionStage> collision;  // null without a scene
  std::string background_problem;             // "" when the background was used or none given
};

// Throws SettingsError for settings out of range and std::invalid_argument naming the scene
// when it is unusable. Solvers passed here replace the ones `spec` would build (null: build it).
BuiltPipeline buildFramePipeline(const PipelineSpec& spec,
                                 std::unique_ptr<ik::PostureSolver> analytic = nullptr,
                                 std::unique_ptr<ik::PostureSolver> numeric = nullptr);

}  // namespace reachlab::pipeline
