#include "gui/pipeline_factory.h"

#include <stdexcept>

#include "gui/retunable_solver.h"
#include "reachlab/pipeline/frame/collision_stage.h"
#include "reachlab/pipeline/frame/frame_pipeline.h"
#include "reachlab/pipeline/frame/pipeline_builder.h"
#include "reachlab/pipeline/performer/performer_motion.h"
#include "reachlab/pipeline/performer/simulated_operator.h"
#include "reachlab/pipeline/performer/synthetic_source.h"
#include "reachlab/pipeline/sources/frame_source_spec.h"

namespace reachlab::app {
namespace {

// Sources with no calibration of their own still get images on screen; without a rig there
// is nothing to triangulate, so the chain after the source stays empty.
class ImagesOnlyProcessor final : public pipeline::FrameProcessor {
 public:
  void process(const pipeline::StereoFrame&, pipeline::FrameResult&) override {}
};

std::string specOf(const widgets::SourceRequest& r) {
  switch (r.kind) {
    case widgets::SourceKind::VideoPair:
      return "video:" + r.path_a + "," + r.path_b;
    case widgets::SourceKind::ImageFolders:
      return "images:" + r.path_a + "," + r.path_b;
    case widgets::SourceKind::Cameras:
      return "camera:" + std::to_string(r.camera_a) + "," + std::to_string(r.camera_b);
    default:
      return {};
  }
}

}  // namespace

std::vector<widgets::SourceKind> availableSourceKinds() {
  return {widgets::SourceKind::Synthetic, widgets::SourceKind::Bvh, widgets::SourceKind::VideoPair,
          widgets::SourceKind::ImageFolders, widgets::SourceKind::Cameras};
}

std::vector<std::string> builtinMotions() {
  std::vector<std::string> names = pipeline::builtinMotionNames();
  // The motions of standing work play too (pending: not under the acceptance tests yet).
  names.insert(names.end(), pipeline::pendingMotionNames().begin(), pipeline::pendingMotionNames().end());
  for (std::size_t i = 0; i < names.size(); ++i)
    if (names[i] == "imaginary-box") std::swap(names[0], names[i]);  // the default demo first
  return names;
}

OpenedPipeline openPipeline(const widgets::SourceRequest& request,
                            const std::optional<widgets::SolverTuning>& tuning, const ik::Scene& scene,
                            const PipelineCalibration& calibrated) {
  OpenedPipeline opened;
  ik::Skeleton skeleton = ik::defaultSkeleton();
  std::optional<ik::Skeleton> truth_skeleton;  // synthetic sources: the performer's own
  if (request.kind == widgets::SourceKind::Synthetic || request.kind == widgets::SourceKind::Bvh) {
    pipeline::SyntheticSourceOptions options;
    options.motion = request.kind == widgets::SourceKind::Bvh ? request.path_a : request.motion;
    if (request.kind == widgets::SourceKind::Bvh) options.skeleton_map = request.skeleton_map;
    if (options.motion.empty())
      throw std::invalid_argument(request.kind == widgets::SourceKind::Bvh ? "no BVH file chosen"
                                                                           : "no motion chosen");
    options.loop = false;           // the Runner loops (RunnerOptions::loop) and resets tracking at the seam
    if (request.room_style >= 0) {  // an ordinary room that starts empty for the empty-scene capture
      options.appearance.chroma_key = false;
      options.appearance.room_style = request.room_style;
      options.empty_seconds = pipeline::kRoomEmptySeconds;
    }
    auto source = std::make_unique<pipeline::SyntheticSource>(options);
    if (request.room_style >= 0) {
      opened.settings.segmentation.method = pipeline::SegmentationMethod::EmptyScene;
      opened.capture_background_frames = static_cast<int>(source->emptyFrameCount());
    }
    // What an operator clicks on a frame of the clip (the calibration flow redoes it by hand).
    skeleton = pipeline::clickCalibration(*source, request.calibration).skeleton;
    truth_skeleton = source->truthSkeleton();
    opened.calibration = source->calibration();
    opened.source = std::move(source);
  } else {
    if ((request.kind == widgets::SourceKind::VideoPair ||
         request.kind == widgets::SourceKind::ImageFolders) &&
        (request.path_a.empty() || request.path_b.empty()))
      throw std::invalid_argument("choose both the left and the right input");
    opened.source = pipeline::openFrameSource(specOf(request));
    opened.calibration = opened.source->calibration();
    if (!request.calibration_path.empty())
      opened.calibration = pipeline::loadStereoCalibration(request.calibration_path);
  }
  if (calibrated.skeleton) skeleton = *calibrated.skeleton;
  if (calibrated.calibration) opened.calibration = calibrated.calibration;
  if (calibrated.settings) {
    const pipeline::SegmentationMethod room = opened.settings.segmentation.method;
    opened.settings = *calibrated.settings;
    if (request.room_style >= 0) opened.settings.segmentation.method = room;  // no green screen in a room
  }
  if (calibrated.background) {
    opened.background = calibrated.background;
    opened.capture_background_frames = 0;
  }
  opened.skeleton = skeleton;
  opened.truth_skeleton = truth_skeleton;
  opened.description = opened.source->describe();
  if (!opened.calibration) {
    opened.processor = std::make_unique<ImagesOnlyProcessor>();
    return opened;
  }
  const ik::AnalyticSettings analytic_settings =
      tuning ? analyticSettingsFor(*tuning) : ik::AnalyticSettings{};
  const ik::PikSettings pik_settings = tuning ? pikSettingsFor(*tuning) : ik::PikSettings{};
  auto analytic = std::make_unique<RetunableSolver>(skeleton, analytic_settings);
  auto numeric = std::make_unique<RetunableSolver>(skeleton, pik_settings);
  opened.analytic = analytic.get();
  opened.numeric = numeric.get();
  opened.tuning.pik_steps = numeric->pikSettings().steps;
  opened.tuning.pik_damping = numeric->pikSettings().wrist.damping;
  opened.tuning.trunk_weight = analytic->analyticSettings().trunk_hand_weight;
  opened.tuning.pik_hierarchy = numeric->pikSettings().hierarchy;
  opened.tuning.pik_body = numeric->pikSettings().body.layout;
  opened.tuning.trunk_model = analytic->analyticSettings().trunk_model;
  pipeline::PipelineSpec spec;
  spec.calibration = *opened.calibration;
  spec.skeleton = skeleton;
  spec.settings = opened.settings;
  spec.background = opened.background;
  // The same collision and reach stages as the CLI's --scene (checks timed into collision_us,
  // tagging into reach_us), with the pipeline settings' thresholds. The chain keeps it alive.
  spec.scene = scene;
  spec.truth_skeleton = truth_skeleton;
  pipeline::BuiltPipeline built = pipeline::buildFramePipeline(spec, std::move(analytic), std::move(numeric));
  if (!built.background_problem.empty()) {
    opened.background_problem = built.background_problem;
    opened.background.reset();
  }
  opened.collision = built.collision.get();
  opened.processor = std::move(built.pipeline);
  return opened;
}

ik::AnalyticSettings analyticSettingsFor(const widgets::SolverTuning& tuning) {
  ik::AnalyticSettings settings;
  settings.trunk_hand_weight = tuning.trunk_weight;
  settings.trunk_model = tuning.trunk_model;
  return settings;
}

ik::PikSettings pikSettingsFor(const widgets::SolverTuning& tuning) {
  ik::PikSettings settings;
  settings.steps = tuning.pik_steps;
  settings.wrist.damping = tuning.pik_damping;
  settings.hierarchy = tuning.pik_hierarchy;
  settings.body.layout = tuning.pik_body;
  return settings;
}

pipeline::Runner::Command tuningCommand(const OpenedPipeline& opened, const widgets::SolverTuning& tuning,
                                        std::function<void(const std::string&)> on_error) {
  RetunableSolver* analytic = opened.analytic;
  RetunableSolver* numeric = opened.numeric;
  return [analytic, numeric, tuning, on_error](pipeline::FrameSource&, pipeline::FrameProcessor&) {
    try {
      if (numeric) {
        numeric->setPikSteps(tuning.pik_steps);
        numeric->setPikWristDamping(tuning.pik_damping);
        numeric->setPikHierarchy(tuning.pik_hierarchy);
        numeric->setPikBody(tuning.pik_body);
      }
      if (analytic) {
        analytic->setTrunkHandWeight(tuning.trunk_weight);
        analytic->setAnalyticTrunkModel(tuning.trunk_model);
      }
    } catch (const std::exception& e) {
      if (on_error) on_error(e.what());
    }
  };
}

pipeline::RunnerOptions runnerOptionsFor(const widgets::SourceRequest& request, std::int64_t max_frames) {
  pipeline::RunnerOptions options;
  options.real_time = request.real_time;
  options.loop = request.loop;
  options.max_frames = max_frames;
  return options;
}

}  // namespace reachlab::app
