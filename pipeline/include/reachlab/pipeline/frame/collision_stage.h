// The per-frame collision and reach-tagging stage: checks each solver's posture (and the
// ground-truth body when known) against the scene, tags both wrists and accumulates the cloud.
#pragma once

#include <cstddef>
#include <memory>
#include <optional>
#include <utility>

#include "reachlab/ik/body_geometry.h"
#include "reachlab/ik/collision.h"
#include "reachlab/ik/reach.h"
#include "reachlab/ik/scene.h"
#include "reachlab/ik/skeleton.h"
#include "reachlab/pipeline/frame/frame_pipeline.h"
#include "reachlab/pipeline/frame/frame_result.h"

namespace reachlab::pipeline {

struct CollisionStageSettings {
  ik::CollisionSettings collision;
  ik::ReachSettings reach;
  bool check_truth = true;  // also check the body built from GroundTruth joints
  // Reach-cloud capacity reserved per solver: 2^20 samples, both hands at 30 fps for 4.8 h. Reserved
  // memory becomes resident only as the cloud fills (88 bytes a sample); 2^17 made the vector
  // double, copying ~11 MB on the pipeline thread, 36 minutes into a recording.
  std::size_t expected_samples = std::size_t{1} << 20;
};

class CollisionStage {
 public:
  // Throws std::invalid_argument for an unusable scene (see ik::CollisionWorld).
  CollisionStage(const ik::Scene& scene, const ik::Skeleton& skeleton,
                 const CollisionStageSettings& settings = {});

  // Reads result.analytic, result.numeric, result.goals and result.truth; writes
  // collision_analytic, collision_numeric, collision_truth, reach, timings.collision_us and
  // timings.reach_us, and adds the valid wrist samples to the clouds. Never throws; allocates
  // only when a cloud outgrows its reserved capacity.
  void process(FrameResult& result) noexcept;
  // The two halves of process(), for FramePipeline, which times each into its own field.
  void checkCollisions(FrameResult& result) noexcept;
  void tagReach(FrameResult& result) noexcept;

  // The scene and subject changed (scene edit, new calibration): rebuilds the world, keeps
  // the clouds. Throws like the constructor; call between frames.
  void setScene(const ik::Scene& scene);
  void setSkeleton(const ik::Skeleton& skeleton);
  // The ground-truth body's own segment sizes (a synthetic performer's true skeleton). Without
  // one the truth body takes the solvers' (clicked) sizes, and a change of the clicked stature
  // moved the "true" collisions (behind-cube 71 -> 73 frames for 2.5 cm of stature).
  void setTruthSkeleton(const ik::Skeleton& truth);
  void clearClouds();
  // New thresholds (PipelineSettings::collision / ::reach): rebuilds the world when the near-miss
  // distance changed and re-bins the clouds' samples when the voxel size did; call between frames.
  void setThresholds(const ik::CollisionSettings& collision, const ik::ReachSettings& reach);
  const CollisionStageSettings& settings() const { return settings_; }

  const ik::Scene& scene() const { return scene_; }
  const ik::BodySizes& bodySizes() const { return sizes_; }
  const ik::BodySizes& truthBodySizes() const { return truth_sizes_ ? *truth_sizes_ : sizes_; }
  const ik::ReachCloud& cloud(ik::SolverKind solver) const {
    return solver == ik::SolverKind::Analytic ? analytic_cloud_ : numeric_cloud_;
  }
  ik::ReachSummary summary(ik::SolverKind solver) const {
    return ik::summarizeReach(cloud(solver), scene_.targets);
  }

 private:
  ik::Scene scene_;
  CollisionStageSettings settings_;
  ik::BodySizes sizes_;
  std::optional<ik::BodySizes> truth_sizes_;
  ik::CollisionWorld world_;
  ik::ReachCloud analytic_cloud_;
  ik::ReachCloud numeric_cloud_;
};

// The stage as FramePipeline posture stages: collision checks (timed into collision_us), then
// reach tagging (reach_us), both working on the one shared CollisionStage. The pipeline's
// settings (collision and reach thresholds) reach the stage through PostureStage::applySettings.
std::pair<std::unique_ptr<PostureStage>, std::unique_ptr<PostureStage>> collisionPostureStages(
    std::shared_ptr<CollisionStage> stage);

// `--scene` wherever the pipeline runs (CLI track/evaluate/synth, the workstation's --demo,
// vision reanalysis): a CollisionStage for `scene` appended to `pipeline` as its two posture
// stages, with the pipeline's collision and reach thresholds. Returns the stage (for its
// clouds and summaries). Throws std::invalid_argument naming the scene when it is unusable.
std::shared_ptr<CollisionStage> addCollisionStages(FramePipeline& pipeline, const ik::Scene& scene,
                                                   const ik::Skeleton& skeleton,
                                                   const CollisionStageSettings& settings = {});

}  // namespace reachlab::pipeline
