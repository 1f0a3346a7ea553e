// The vision stage (paper §4, ALGORITHMS.md §2): a stereo pair in, the 3D goals for IK out
// (head, wrists, silhouette CoG) with per-effector track state and all 2D overlays.
#pragma once

#include <array>
#include <vector>

#include "reachlab/ik/goals.h"
#include "reachlab/ik/skeleton.h"
#include "reachlab/pipeline/calibration/stereo_calibration.h"
#include "reachlab/pipeline/settings/pipeline_settings.h"
#include "reachlab/pipeline/sources/stereo_frame.h"
#include "reachlab/pipeline/vision/camouflage.h"
#include "reachlab/pipeline/vision/elbow_cue.h"
#include "reachlab/pipeline/vision/segmentation.h"
#include "reachlab/pipeline/vision/tracking.h"
#include "reachlab/pipeline/vision/vision_result.h"

namespace reachlab::pipeline {

class Vision {
 public:
  // The skeleton gives the calibration posture: where the effectors are first looked for and
  // the elbows used for the wrists until IK feeds back its own. Throws SettingsError for
  // settings out of range.
  Vision(const StereoCalibration& calibration, const ik::Skeleton& skeleton,
         const PipelineSettings& settings = {});
  // The segmenters point at this object's scene models.
  Vision(const Vision&) = delete;
  Vision& operator=(const Vision&) = delete;

  // Throws SettingsError (and keeps the old settings) when `settings` is out of range.
  void applySettings(const PipelineSettings& settings);
  const PipelineSettings& settings() const { return m_settings; }

  // Elbow positions (world, metres, indexed by ik::Side) of the last IK posture; the wrist
  // line of the next frame goes through them.
  void setElbows(const std::array<Eigen::Vector3d, 2>& elbow_W);
  // Shoulder positions (world, by ik::Side) of the last IK posture: the elbow cue's circles
  // are about the next frame's shoulder–wrist lines from them.
  void setShoulders(const std::array<Eigen::Vector3d, 2>& shoulder_W);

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
  static constexpr int kMaxBlobs = 16;                               // per view, as labelBlobs
  static constexpr int kMaxItems = kMaxBlobs + int(kEffectorCount);  // blobs, then split parts
  // What one view offers as a 2D measurement: a whole blob, or the part of a merged blob that
  // the split gave to one effector (part_of: that effector; -1 for a whole blob). A camouflaged
  // item is a whole blob that ends short in front of skin-coloured room and could not be put
  // back: its disparity is not trusted (as a shared one's).
  struct Item {
    cv::Point2d px;
    int blob = -1;
    int part_of = -1;
    bool camouflaged = false;
  };
  struct Candidate {
    Eigen::Vector3d p_W;
    int left, right;  // item indices
    int only = -1;    // a candidate made from a split part is that part's effector's alone
    double ray_gap = 0.0;
  };
  struct Track {
    EffectorKalman kalman;
    bool active = false;
    bool ever_seen = false;
    Eigen::Vector3d last_W = Eigen::Vector3d::Zero();
    int unmeasured = 0;
    TrackState state = TrackState::Lost;
    std::array<double, 2> area_px{};  // expected blob area per view
    int measured_left = -1, measured_right = -1, measured_candidate = -1;
    int lost_frames = 0;                  // frames since the track was lost
    double innovation_mahalanobis = 0.0;  // of this frame's accepted measurement, 0 when none
    std::array<BlobReach, 2> reach;       // the head blob's reach per view, while clear (camouflage.h)
  };

  void splitMerged(const std::array<Labelling2D, 2>& labels,
                   const std::array<std::array<Hypothesis2D, kEffectorCount>, 2>& hyp);
  Item wholeBlobItem(int view, int blob, const std::array<Labelling2D, 2>& labels) const;
  double depthInView(int view, const Eigen::Vector3d& p_W) const;
  // A head whose skin no view shows, measured from the silhouette's outline (head_outline.h):
  // false when the outline does not give it inside the track's gate.
  bool measureHeadOutline(Track& head);
  void buildCandidates();
  void associate();
  const SkinBlob& itemBlob(int view, int item) const;
  bool sharedItem(int view, int item) const;
  bool sharedCandidate(const Candidate& c) const { return sharedItem(0, c.left) || sharedItem(1, c.right); }
  Eigen::Matrix3d sharedCovariance(const Eigen::Vector3d& p_W) const;
  void acquire();
  void locateWrists(VisionResult& out);
  Eigen::Vector3d axisPlaneNormal(int view, const Eigen::Vector3d& p_W, const cv::Point2d& axis) const;
  double imageLengthMetres(int view, const Eigen::Vector3d& p_W, const cv::Point2d& segment_px) const;
  Eigen::Vector3d restPosition(Effector e) const;
  cv::Point2d project(int view, const Eigen::Vector3d& p_W) const;

  StereoCalibration m_calib;
  ik::Skeleton m_skeleton;
  PipelineSettings m_settings;
  ColourClassifier m_classifier;
  std::array<ImageSegmenter, 2> m_segmenters;
  StereoSceneModel m_scene;  // the segmenters' empty-scene models
  std::array<std::vector<SkinBlob>, 2> m_blobs;
  std::array<Track, kEffectorCount> m_tracks;
  std::array<Eigen::Vector3d, 2> m_elbow_W;
  std::array<Eigen::Vector3d, 2> m_shoulder_W;
  ElbowCue m_elbow_cue;
  std::array<Eigen::Vector3d, 2> m_wrist_offset_W;  // wrist - hand centre, last measured
  std::array<bool, 2> m_wrist_offset_valid{};
  std::array<double, 2> m_hand_length{};         // longest hand major axis seen, across the ray, metres
  std::array<double, 2> m_hand_length_scaled{};  // the same, pixels x distance / fx (end-on test)
  std::array<std::array<Item, kMaxItems>, 2> m_items;
  std::array<int, 2> m_item_count{};
  std::array<std::array<SkinBlob, kEffectorCount>, 2> m_parts;  // split part per view, effector
  std::vector<Candidate> m_candidates;
  double m_last_t = 0.0;
  bool m_have_time = false;
};

}  // namespace reachlab::pipeline
