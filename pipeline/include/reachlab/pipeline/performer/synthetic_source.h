// The synthetic performer as a FrameSource: a motion (built-in or BVH) played on the performer
// model, rendered by the virtual stereo rig, with ground truth in every frame.
#pragma once

#include <array>
#include <memory>
#include <string>

#include "reachlab/pipeline/performer/performer_model.h"
#include "reachlab/pipeline/performer/performer_motion.h"
#include "reachlab/pipeline/performer/performer_renderer.h"
#include "reachlab/pipeline/performer/stereo_rig.h"
#include "reachlab/pipeline/sources/frame_source.h"

namespace reachlab::pipeline {

// How long the synthetic room clips (evaluate --background room, track --room) start empty: the
// second an empty-scene capture learns from.
inline constexpr double kRoomEmptySeconds = 1.0;

struct SyntheticSourceOptions {
  std::string motion = "imaginary-box";  // a built-in motion name or a path to a .bvh file
  std::string skeleton_map;              // BVH joint mapping file (empty: skeletonMapBeside), see bvh.h
  double subject_height = 1.75;          // metres; BVH clips are scaled to it
  double frame_rate = 30.0;              // frames per second delivered
  bool loop = false;                     // start the motion again instead of ending
  double seconds = 0.0;  // stop after this long (0: the motion's length, or never when looping)
  // The clip starts with the empty scene for this long (the performer steps in afterwards): the
  // frames an empty-scene capture learns from. They carry no ground truth; `seconds` counts
  // the motion only.
  double empty_seconds = 0.0;
  StereoRigOptions rig;
  AppearanceOptions appearance;
};

class SyntheticSource final : public FrameSource {
 public:
  // Throws std::invalid_argument for bad options or an unknown motion, BvhError for a bad BVH.
  explicit SyntheticSource(const SyntheticSourceOptions& options);
  // Plays `motion` on a performer of the motion's subject height.
  SyntheticSource(const SyntheticSourceOptions& options, std::unique_ptr<PerformerMotion> motion);

  // Renders the next pair with ground truth (none in the empty frames at the start). Images are
  // reused when nobody holds the previous ones. Returns EndOfStream past the end (unless
  // looping: the motion starts again, the empty frames come once per start or restart()).
  // Never throws.
  SourceStatus next(StereoFrame& frame) override;
  SourceStatus restart() override;
  std::string describe() const override;
  std::optional<StereoCalibration> calibration() const override { return m_rig; }
  double frameRate() const override { return m_options.frame_rate; }

  const PerformerModel& model() const { return m_model; }
  const PerformerMotion& motion() const { return *m_motion; }
  const PerformerRenderer& renderer() const { return m_renderer; }
  const StereoCalibration& rig() const { return m_rig; }
  // The pose and per-view visibility of the last frame delivered.
  const PerformerPose& lastPose() const { return m_pose; }
  const std::array<ViewVisibility, 2>& lastVisibility() const { return m_visibility; }
  // Total frames this source delivers before EndOfStream (-1 when endless), the empty ones
  // included.
  std::int64_t frameCount() const;
  // The empty-scene frames at the start of the clip.
  std::int64_t emptyFrameCount() const;
  // Ground truth of frame `index` (the pose the source delivers as that frame, not rendered,
  // effector visibility left false), for calibrating on a frame of the clip. Throws
  // std::invalid_argument when the index is negative, in the empty-scene start or past the end.
  GroundTruth truthAtFrame(std::int64_t index) const;
  // The performer's true calibration in its synthetic calibration posture (straight arms along
  // the body, clicked exactly), for comparing a calibrated skeleton with the model.
  ik::CalibrationJoints trueCalibration() const { return trueCalibrationJoints(m_model); }
  ik::Skeleton trueSkeleton() const { return pipeline::trueSkeleton(m_model); }
  std::optional<ik::Skeleton> truthSkeleton() const override { return trueSkeleton(); }

 private:
  double motionTime(std::int64_t index) const;  // where in the motion frame `index` is

  SyntheticSourceOptions m_options;
  PerformerModel m_model;
  std::unique_ptr<PerformerMotion> m_motion;
  StereoCalibration m_rig;
  PerformerRenderer m_renderer;
  std::int64_t m_index = 0;
  PerformerPose m_pose;
  std::array<ViewVisibility, 2> m_visibility{};
};

// Ground truth of a pose as seen by a rig (joint centres, CoM, projections); visibility left false.
GroundTruth groundTruthOf(const PerformerModel& model, const PerformerPose& pose,
                          const StereoCalibration& rig);

// The motion an options' `motion` field names: a built-in one, or a BVH file (a name ending in
// .bvh, played with options.skeleton_map) scaled to options.subject_height unless the map
// gives the units. Throws std::invalid_argument (unknown name) or BvhError.
std::unique_ptr<PerformerMotion> makeMotion(const SyntheticSourceOptions& options);

// Registers the "synth:MOTION" kind with openFrameSource (MOTION: a built-in name or a .bvh
// path; defaults otherwise). Call once at start-up from the application.
void registerSyntheticFrameSource();

}  // namespace reachlab::pipeline
