#include "reachlab/pipeline/frame/collision_stage.h"

#include <algorithm>
#include <chrono>
#include <stdexcept>

namespace reachlab::pipeline {
namespace {

double microsecondsSince(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - start).count();
}

}  // namespace

CollisionStage::CollisionStage(const ik::Scene& scene, const ik::Skeleton& skeleton,
                               const CollisionStageSettings& settings)
    : scene_(scene),
      settings_(settings),
      sizes_(ik::bodySizesFor(skeleton)),
      world_(scene, settings.collision),
      analytic_cloud_(settings.reach, settings.expected_samples),
      numeric_cloud_(settings.reach, settings.expected_samples) {}

void CollisionStage::setScene(const ik::Scene& scene) {
  world_ = ik::CollisionWorld(scene, settings_.collision);
  scene_ = scene;
}

void CollisionStage::setSkeleton(const ik::Skeleton& skeleton) {
  sizes_ = ik::bodySizesFor(skeleton);
}

void CollisionStage::setTruthSkeleton(const ik::Skeleton& truth) {
  truth_sizes_ = ik::bodySizesFor(truth);
}

void CollisionStage::setThresholds(const ik::CollisionSettings& collision, const ik::ReachSettings& reach) {
  if (collision.near_miss_distance != settings_.collision.near_miss_distance) {
    world_ = ik::CollisionWorld(scene_, collision);
    settings_.collision = collision;
  }
  const bool rebin = reach.voxel_size != settings_.reach.voxel_size;
  settings_.reach = reach;
  if (!rebin) return;
  for (ik::ReachCloud* cloud : {&analytic_cloud_, &numeric_cloud_}) {
    ik::ReachCloud rebinned(reach, std::max(settings_.expected_samples, cloud->samples().size()));
    for (const ik::ReachSample& sample : cloud->samples()) rebinned.add(sample);
    *cloud = std::move(rebinned);
  }
}

void CollisionStage::clearClouds() {
  analytic_cloud_.clear();
  numeric_cloud_.clear();
}

void CollisionStage::checkCollisions(FrameResult& result) noexcept {
  auto check = [&](const ik::Posture& posture, ik::CollisionReport& report) {
    report = ik::CollisionReport{};
    if (posture.valid) world_.query(ik::bodyGeometryOf(posture, sizes_), report);
  };
  check(result.analytic, result.collision_analytic);
  check(result.numeric, result.collision_numeric);
  result.collision_truth = ik::CollisionReport{};
  if (settings_.check_truth && result.truth)
    world_.query(ik::bodyGeometryOf(result.truth->p_W, truthBodySizes()), result.collision_truth);
}

void CollisionStage::tagReach(FrameResult& result) noexcept {
  for (ik::Side side : {ik::Side::Left, ik::Side::Right}) {
    const std::size_t s = static_cast<std::size_t>(side);
    result.reach.analytic[s] = ik::tagWrist(result.analytic, result.goals, side, result.collision_analytic,
                                            settings_.reach, result.index);
    result.reach.numeric[s] = ik::tagWrist(result.numeric, result.goals, side, result.collision_numeric,
                                           settings_.reach, result.index);
    // The clouds reserve their capacity up front; past it push_back may throw bad_alloc, which
    // here means the process is out of memory: drop the sample rather than throw per frame.
    try {
      analytic_cloud_.add(result.reach.analytic[s]);
      numeric_cloud_.add(result.reach.numeric[s]);
    } catch (...) {
    }
  }
}

void CollisionStage::process(FrameResult& result) noexcept {
  const auto start = std::chrono::steady_clock::now();
  checkCollisions(result);
  result.timings.collision_us = microsecondsSince(start);
  const auto reach_start = std::chrono::steady_clock::now();
  tagReach(result);
  result.timings.reach_us = microsecondsSince(reach_start);
}

namespace {

class CollisionCheckStage final : public PostureStage {
 public:
  explicit CollisionCheckStage(std::shared_ptr<CollisionStage> stage) : stage_(std::move(stage)) {}
  void process(FrameResult& result) override { stage_->checkCollisions(result); }
  double StageTimings::*timingField() const override { return &StageTimings::collision_us; }
  void applySettings(const PipelineSettings& settings) override {
    stage_->setThresholds(settings.collision, settings.reach);
  }

 private:
  std::shared_ptr<CollisionStage> stage_;
};

class ReachTagStage final : public PostureStage {
 public:
  explicit ReachTagStage(std::shared_ptr<CollisionStage> stage) : stage_(std::move(stage)) {}
  void process(FrameResult& result) override { stage_->tagReach(result); }
  double StageTimings::*timingField() const override { return &StageTimings::reach_us; }
  void applySettings(const PipelineSettings& settings) override {
    stage_->setThresholds(settings.collision, settings.reach);
  }

 private:
  std::shared_ptr<CollisionStage> stage_;
};

}  // namespace

std::pair<std::unique_ptr<PostureStage>, std::unique_ptr<PostureStage>> collisionPostureStages(
    std::shared_ptr<CollisionStage> stage) {
  if (!stage) throw std::invalid_argument("collisionPostureStages: null stage");
  return {std::make_unique<CollisionCheckStage>(stage), std::make_unique<ReachTagStage>(stage)};
}

std::shared_ptr<CollisionStage> addCollisionStages(FramePipeline& pipeline, const ik::Scene& scene,
                                                   const ik::Skeleton& skeleton,
                                                   const CollisionStageSettings& settings) {
  std::shared_ptr<CollisionStage> stage;
  try {
    stage = std::make_shared<CollisionStage>(scene, skeleton, settings);
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument("scene '" + scene.name + "': " + e.what());
  }
  auto stages = collisionPostureStages(stage);
  pipeline.addPostureStage(std::move(stages.first));  // applies the pipeline's thresholds
  pipeline.addPostureStage(std::move(stages.second));
  return stage;
}

}  // namespace reachlab::pipeline
