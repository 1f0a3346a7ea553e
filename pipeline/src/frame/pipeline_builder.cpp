#include "reachlab/pipeline/frame/pipeline_builder.h"

#include <stdexcept>

namespace reachlab::pipeline {

BuiltPipeline buildFramePipeline(const PipelineSpec& spec, std::unique_ptr<ik::PostureSolver> analytic,
                                 std::unique_ptr<ik::PostureSolver> numeric) {
  if (!analytic) analytic = std::make_unique<ik::AnalyticSolver>(spec.skeleton, spec.analytic);
  if (!numeric) numeric = std::make_unique<ik::PikSolver>(spec.skeleton, spec.numeric);
  BuiltPipeline built;
  built.pipeline = std::make_unique<FramePipeline>(spec.calibration, spec.skeleton, spec.settings,
                                                   std::move(analytic), std::move(numeric));
  if (spec.background) {
    try {
      built.pipeline->vision().setBackground(*spec.background);
    } catch (const std::invalid_argument& e) {
      // Captured for another rig or image size: this source needs its own.
      built.background_problem = e.what();
    }
  }
  if (spec.shared_stage) {
    auto stages = collisionPostureStages(spec.shared_stage);
    built.pipeline->addPostureStage(std::move(stages.first));
    built.pipeline->addPostureStage(std::move(stages.second));
    built.collision = spec.shared_stage;
  } else if (spec.scene) {
    built.collision = addCollisionStages(*built.pipeline, *spec.scene, spec.skeleton, spec.collision);
  }
  if (built.collision && spec.truth_skeleton) built.collision->setTruthSkeleton(*spec.truth_skeleton);
  return built;
}

}  // namespace reachlab::pipeline
