#include "reachlab/pipeline/frame/frame_pipeline.h"

#include <stdexcept>

#include <chrono>

namespace reachlab::pipeline {
namespace {

using Clock = std::chrono::steady_clock;
double microseconds(Clock::time_point a, Clock::time_point b) {
  return std::chrono::duration<double, std::micro>(b - a).count();
}

}  // namespace

FramePipeline::FramePipeline(const StereoCalibration& calibration, const ik::Skeleton& skeleton,
                             const PipelineSettings& settings, std::unique_ptr<ik::PostureSolver> analytic,
                             std::unique_ptr<ik::PostureSolver> numeric)
    : m_settings(settings),
      m_vision(calibration, skeleton, settings),
      m_analytic(std::move(analytic)),
      m_numeric(std::move(numeric)),
      m_centroid_model(calibration, ik::bodySizesFor(skeleton)) {}

bool FramePipeline::hasSolver(ik::SolverKind kind) const {
  return kind == ik::SolverKind::Analytic ? m_analytic != nullptr : m_numeric != nullptr;
}

void FramePipeline::applySettings(const PipelineSettings& settings) {
  m_vision.applySettings(settings);  // validates first
  m_settings = settings;
  for (auto& s : m_stages) s->applySettings(settings);
}

void FramePipeline::addPostureStage(std::unique_ptr<PostureStage> stage) {
  if (!stage) throw std::invalid_argument("FramePipeline::addPostureStage: null stage");
  stage->applySettings(m_settings);
  m_stages.push_back(std::move(stage));
}

void FramePipeline::reset() {
  m_vision.reset();
  if (m_analytic) m_analytic->reset();
  if (m_numeric) m_numeric->reset();
  for (auto& s : m_stages) s->reset();
  m_cog_bias.reset();
}

void FramePipeline::process(const StereoFrame& frame, FrameResult& result) {
  const Clock::time_point t0 = Clock::now();
  m_vision.process(frame, result.vision, result.goals);
  const Clock::time_point t1 = Clock::now();
  result.timings.vision_us = microseconds(t0, t1);

  // The goals carry the CoG as a mass centre: the silhouette's area-weighting and depth bias,
  // predicted from the last posture, comes off (the raw centroid stays in result.vision.cog_W).
  if (result.goals.cog_W && m_cog_bias && m_settings.cog.area_correction) *result.goals.cog_W -= *m_cog_bias;

  const SolverMode mode = m_settings.solvers.mode;
  const bool run_analytic = m_analytic && (mode == SolverMode::Analytic || mode == SolverMode::Both);
  const bool run_numeric = m_numeric && (mode == SolverMode::Numeric || mode == SolverMode::Both);
  // A solver's stage time is its own measurement of the solve (SolverStats::solve_time_us): one
  // clock, not a second one around the call.
  if (run_analytic) {
    result.analytic = m_analytic->solve(result.goals);
    result.timings.analytic_us = result.analytic.stats.solve_time_us;
  }
  if (run_numeric) {
    result.numeric = m_numeric->solve(result.goals);
    result.timings.numeric_us = result.numeric.stats.solve_time_us;
  }
  // The next frame's wrist lines go through this frame's elbows (analytic first: it is the
  // paper's primary solver; either is a valid estimate of the same elbow).
  const ik::Posture* elbows = result.analytic.valid  ? &result.analytic
                              : result.numeric.valid ? &result.numeric
                                                     : nullptr;
  // The posture's silhouette bias for the next frame's CoG goal (the posture the elbows come
  // from; drawn only while vision measures a CoG at all).
  m_cog_bias.reset();
  if (elbows && m_settings.cog.enabled && m_settings.cog.area_correction)
    m_cog_bias = m_centroid_model.centroidBias(*elbows, m_settings.cog.depth_correction
                                                            ? CentroidBiasParts::ArmsAcrossAndBodyDepth
                                                            : CentroidBiasParts::ArmsAcrossSight);
  if (elbows) {
    m_vision.setElbows({elbows->position(ik::Joint::ElbowLeft), elbows->position(ik::Joint::ElbowRight)});
    // The hip band's rows follow the analytic hips: their height comes from the head goal and the
    // legs' closed-form chain, where the numeric body can sink on a fast lean (overhead-tiptoe,
    // seed 1: its pelvis 24 cm low for a few frames, the band then read on the thighs).
    m_vision.setHips({elbows->position(ik::Joint::HipLeft), elbows->position(ik::Joint::HipRight)});
  }
  // The elbow cue's circles hang from these shoulders: PIK first, its shoulders were measured
  // 2-46 mm from the truth on elbow-sweep where the analytic trunk put them 50-160 mm off.
  const ik::Posture* shoulders = result.numeric.valid ? &result.numeric : elbows;
  if (shoulders) {
    m_vision.setShoulders(
        {shoulders->position(ik::Joint::ShoulderLeft), shoulders->position(ik::Joint::ShoulderRight)});
    m_vision.setAnkles(
        {shoulders->position(ik::Joint::AnkleLeft), shoulders->position(ik::Joint::AnkleRight)});
  }

  for (auto& stage : m_stages) {
    const Clock::time_point a = Clock::now();
    stage->process(result);
    result.timings.*(stage->timingField()) += microseconds(a, Clock::now());
  }
}

Runner::Command applySettingsCommand(const PipelineSettings& settings) {
  validateSettings(settings);
  return [settings](FrameSource&, FrameProcessor& processor) {
    if (auto* pipeline = dynamic_cast<FramePipeline*>(&processor)) pipeline->applySettings(settings);
  };
}

Runner::Command trainSkinCommand(cv::Mat bgr, cv::Mat selection,
                                 std::function<void(const ModelFitResult&)> done) {
  return [bgr, selection, done](FrameSource&, FrameProcessor& processor) {
    ModelFitResult r;
    if (auto* pipeline = dynamic_cast<FramePipeline*>(&processor)) {
      r = pipeline->vision().trainSkin(bgr, selection);
      if (r.ok) {
        PipelineSettings s = pipeline->settings();
        s.skin = pipeline->vision().settings().skin;
        pipeline->applySettings(s);
      }
    } else {
      r.error = "skin training: the runner's processor is not a FramePipeline";
    }
    if (done) done(r);
  };
}

Runner::Command captureBackgroundCommand(
    int frames, std::function<void(const ModelFitResult&, const StereoBackground&)> done) {
  if (frames < 1) throw std::invalid_argument("empty-scene capture: at least one frame is needed");
  return [frames, done](FrameSource&, FrameProcessor& processor) {
    auto* pipeline = dynamic_cast<FramePipeline*>(&processor);
    if (!pipeline) {
      if (done) done({false, "empty-scene capture: the runner's processor is not a FramePipeline", 0}, {});
      return;
    }
    pipeline->vision().startBackgroundCapture(
        frames, [done](const ModelFitResult& fit, const StereoBackground& background) {
          if (!done) return;
          StereoBackground copy;  // the caller's own pixels: the vision keeps its model
          copy.frames = background.frames;
          for (std::size_t v = 0; v < 2 && !background.empty(); ++v)
            copy.views[v] = {background.views[v].mean.clone(), background.views[v].spread.clone()};
          done(fit, copy);
        });
  };
}

Runner::Command setBackgroundCommand(std::optional<StereoBackground> background,
                                     std::function<void(const std::string&)> done) {
  return [background = std::move(background), done](FrameSource&, FrameProcessor& processor) {
    std::string problem;
    if (auto* pipeline = dynamic_cast<FramePipeline*>(&processor)) {
      try {
        if (background)
          pipeline->vision().setBackground(*background);
        else
          pipeline->vision().clearBackground();
      } catch (const std::invalid_argument& e) {
        problem = e.what();
      }
    } else {
      problem = "empty scene: the runner's processor is not a FramePipeline";
    }
    if (done) done(problem);
  };
}

}  // namespace reachlab::pipeline
