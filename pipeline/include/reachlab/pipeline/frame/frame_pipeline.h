// The per-frame chain the Runner drives: vision → IK solvers (analytic, numeric or both) →
// post-IK stages (collision, reach tagging), with each stage's time in FrameResult.timings.
#pragma once

#include <memory>
#include <optional>
#include <vector>

#include "reachlab/ik/posture_solver.h"
#include "reachlab/ik/skeleton.h"
#include "reachlab/pipeline/calibration/stereo_calibration.h"
#include "reachlab/pipeline/frame/frame_result.h"
#include "reachlab/pipeline/frame/runner.h"
#include "reachlab/pipeline/settings/pipeline_settings.h"
#include "reachlab/pipeline/vision/silhouette_centroid.h"
#include "reachlab/pipeline/vision/vision.h"

namespace reachlab::pipeline {

// A stage that runs after the solvers on the frame's postures and goals (collision checks,
// reach tagging). It writes its own fields of the result; the pipeline times it into the
// StageTimings field it names.
class PostureStage {
 public:
  virtual ~PostureStage() = default;
  virtual void process(FrameResult& result) = 0;  // never throws for per-frame outcomes
  virtual void reset() {}
  virtual double StageTimings::*timingField() const = 0;  // e.g. &StageTimings::collision_us
  virtual void applySettings(const PipelineSettings&) {}
};

class FramePipeline : public FrameProcessor {
 public:
  // Solvers may be null (that kind is then never run, whatever the mode says). Throws
  // SettingsError for settings out of range.
  FramePipeline(const StereoCalibration& calibration, const ik::Skeleton& skeleton,
                const PipelineSettings& settings = {}, std::unique_ptr<ik::PostureSolver> analytic = nullptr,
                std::unique_ptr<ik::PostureSolver> numeric = nullptr);

  void process(const StereoFrame& frame, FrameResult& result) override;
  void reset() override;

  // Throws SettingsError (keeping the old settings) when out of range.
  void applySettings(const PipelineSettings& settings);
  const PipelineSettings& settings() const { return m_settings; }
  // Stages run in the order added, after the solvers.
  void addPostureStage(std::unique_ptr<PostureStage> stage);

  Vision& vision() { return m_vision; }
  bool hasSolver(ik::SolverKind kind) const;

 private:
  PipelineSettings m_settings;
  Vision m_vision;
  std::unique_ptr<ik::PostureSolver> m_analytic, m_numeric;
  std::vector<std::unique_ptr<PostureStage>> m_stages;
  // The last posture's silhouette centroid minus its CoM, taken off the next frame's CoG goal.
  SilhouetteCentroidModel m_centroid_model;
  std::optional<Eigen::Vector3d> m_cog_bias;
};

// A Runner command that applies `settings` to the runner's FramePipeline at the next frame
// boundary. Validates here, on the caller's thread: throws SettingsError when out of range,
// so nothing can fail on the worker.
Runner::Command applySettingsCommand(const PipelineSettings& settings);
// A Runner command training the skin model from operator-selected pixels of `bgr`; the
// outcome is passed to `done` on the worker thread (may be empty).
Runner::Command trainSkinCommand(cv::Mat bgr, cv::Mat selection,
                                 std::function<void(const ModelFitResult&)> done = {});
// A Runner command starting an empty-scene capture of the next `frames` pairs (the subject out
// of view, Vision::startBackgroundCapture); `done` gets the outcome and a copy of the learned
// model on the worker thread when the last pair is in (or at once when the processor is not a
// FramePipeline).
Runner::Command captureBackgroundCommand(
    int frames, std::function<void(const ModelFitResult&, const StereoBackground&)> done);
// A Runner command replacing the empty scene (nullopt: forgets it); `done` gets "" or why it
// was refused (it does not fit the rig), on the worker thread.
Runner::Command setBackgroundCommand(std::optional<StereoBackground> background,
                                     std::function<void(const std::string&)> done = {});

}  // namespace reachlab::pipeline
