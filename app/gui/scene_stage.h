// The collision and reach stage of the workstation's chain: checks both solvers' postures
// against the scene's obstacles, tags both wrists (reachable / unreachable / collision) and
// accumulates one reach cloud per solver. Runs on the worker; the GUI edits the scene by
// sending a whole new ik::Scene as a Runner command.
#pragma once

#include <memory>

#include "reachlab/ik/body_geometry.h"
#include "reachlab/ik/collision.h"
#include "reachlab/ik/reach.h"
#include "reachlab/ik/scene.h"
#include "reachlab/ik/skeleton.h"
#include "reachlab/pipeline/frame_pipeline.h"

namespace reachlab::app {

class SceneStage final : public pipeline::PostureStage {
 public:
  // Throws std::invalid_argument for an unusable obstacle (see ik::CollisionWorld).
  SceneStage(const ik::Scene& scene, const ik::Skeleton& skeleton);

  // Fills collision_analytic / collision_numeric / collision_truth and reach; adds the valid
  // wrist samples to the clouds. Never throws.
  void process(pipeline::FrameResult& result) override;
  double pipeline::StageTimings::*timingField() const override {
    return &pipeline::StageTimings::collision_us;
  }

  // Worker thread, between frames (a Runner command). Throws like the constructor and then
  // keeps the previous scene.
  void setScene(const ik::Scene& scene);
  void clearClouds();
  const ik::Scene& scene() const { return m_scene; }
  const ik::ReachCloud& cloud(ik::SolverKind solver) const {
    return solver == ik::SolverKind::Analytic ? m_analytic_cloud : m_numeric_cloud;
  }

 private:
  ik::Scene m_scene;
  ik::BodySizes m_sizes;
  std::unique_ptr<ik::CollisionWorld> m_world;
  ik::ReachSettings m_reach;
  ik::ReachCloud m_analytic_cloud;
  ik::ReachCloud m_numeric_cloud;
};

}  // namespace reachlab::app
