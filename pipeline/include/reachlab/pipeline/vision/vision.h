// The vision stage (paper §4, ALGORITHMS.md §2): a stereo pair in, the 3D goals for IK out
// (head, wrists, silhouette CoG) with per-effector track state and all 2D overlays.
#pragma once

#include <array>
#include <memory>
#include <vector>

#include "reachlab/ik/goals.h"
#include "reachlab/ik/skeleton.h"
#include "reachlab/pipeline/calibration/stereo_calibration.h"
#include "reachlab/pipeline/settings/pipeline_settings.h"
#include "reachlab/pipeline/sources/stereo_frame.h"
#include "reachlab/pipeline/vision/camouflage.h"
#include "reachlab/pipeline/vision/elbow_cue.h"
#include "reachlab/pipeline/vision/foot_cue.h"
#include "reachlab/pipeline/vision/hip_band_cue.h"
#include "reachlab/pipeline/vision/segmentation.h"
#include "reachlab/pipeline/vision/tracking.h"
#include "reachlab/pipeline/vision/vision_result.h"

namespace reachlab::pipeline {

class EffectorTracker;
class WristLocator;

class Vision {
 public:
  // The skeleton gives the calibration posture: where the effectors are first looked for and
  // the elbows used for the wrists until IK feeds back its own. Throws SettingsError for
  // settings out of range.
  Vision(const StereoCalibration& calibration, const ik::Skeleton& skeleton,
         const PipelineSettings& settings = {});
  // The segmenters point at this object's scene models, its tracker and wrist locator at its
  // calibration and skeleton.
  Vision(const Vision&) = delete;
  Vision& operator=(const Vision&) = delete;
  ~Vision();

  // Throws SettingsError (and keeps the old settings) when `settings` is out of range.
  void applySettings(const PipelineSettings& settings);
  const PipelineSettings& settings() const { return m_settings; }

  // Elbow positions (world, metres, indexed by ik::Side) of the last IK posture; the wrist
  // line of the next frame goes through them.
  void setElbows(const std::array<Eigen::Vector3d, 2>& elbow_W);
  // Shoulder positions (world, by ik::Side) of the last IK posture: the elbow cue's circles
  // are about the next frame's shoulder–wrist lines from them.
  void setShoulders(const std::array<Eigen::Vector3d, 2>& shoulder_W);
  // Ankle positions (world, by ik::Side) of the last IK posture: where the foot cue looks for
  // a foot it has not found yet (after that it follows the foot it measured).
  void setAnkles(const std::array<Eigen::Vector3d, 2>& ankle_W) { m_prior_ankles = ankle_W; }
  // Hip positions (world, by ik::Side) of the last IK posture: where the hip band is read.
  void setHips(const std::array<Eigen::Vector3d, 2>& hip_W) { m_prior_hips = hip_W; }

  // One stereo pair (BGR, both of the calibration's image size). Fills `out` and `goals`
  // (absent goals: effector lost, wrist not found, CoG off). Never throws for image content;
  // with publish_images false the silhouettes are not copied into `out` (benchmarks, batch).
  // No heap allocation after the first frames when `out` is reused.
  void process(const StereoFrame& frame, VisionResult& out, ik::EffectorGoals& goals,
               bool publish_images = true);

  // Forget every track (start of a clip, source restarted); the elbows go back to the
  // calibration elbows.
  void reset();

  // Skin model from operator-selected pixels (see trainSkinModel); on success the settings'
  // skin model is replaced and used from the next frame.
  ModelFitResult trainSkin(const cv::Mat& bgr, const cv::Mat& selection);
  // Chroma key colour from background frames (see learnChromaKey).
  ModelFitResult learnChromaKey(const std::vector<cv::Mat>& background_frames);

  // The empty scene the EmptyScene segmentation compares each frame with (scene_background.h),
  // used from the next frame. Throws std::invalid_argument naming the problem when it does not
  // fit the calibration's image size.
  void setBackground(const StereoBackground& background) { m_scene.set(background, m_calib.image_size); }
  void clearBackground() { m_scene.clear(); }
  bool hasBackground() const { return m_scene.ready(); }
  const StereoBackground& background() const { return m_scene.background(); }
  // Learns the empty scene from the next `frames` pairs (the subject out of view), while the
  // frames are processed as usual; then the model replaces the current one and `done` is called
  // (on the processing thread) with the outcome and the model. Allocates here, once.
  void startBackgroundCapture(int frames, StereoSceneModel::CaptureDone done = {}) {
    m_scene.startCapture(m_calib.image_size, frames, std::move(done));
  }
  bool capturingBackground() const { return m_scene.capturing(); }

 private:
  StereoCalibration m_calib;
  ik::Skeleton m_skeleton;
  PipelineSettings m_settings;
  ColourClassifier m_classifier;
  std::array<ImageSegmenter, 2> m_segmenters;
  StereoSceneModel m_scene;  // the segmenters' empty-scene models
  std::array<std::vector<SkinBlob>, 2> m_blobs;
  // The two stages after segmentation (src/vision/effector_tracker.h, wrist_locator.h), behind
  // pointers so that this header needs neither; both reference m_calib and m_skeleton.
  std::unique_ptr<EffectorTracker> m_tracker;
  std::unique_ptr<WristLocator> m_wrists;
  ElbowCue m_elbow_cue;
  FootCue m_foot_cue;
  HipBandCue m_hip_band;
  std::array<Eigen::Vector3d, 2> m_prior_ankles{};
  std::array<Eigen::Vector3d, 2> m_prior_hips{};
};

}  // namespace reachlab::pipeline
