// Vision's 3D effector tracker (ALGORITHMS.md §2, steps 4-5): the head and hands from the two
// views' skin blobs, as one constant-velocity Kalman track each, through merges and losses.
#pragma once

#include <array>
#include <optional>
#include <vector>

#include "border_cut.h"
#include "reachlab/ik/skeleton.h"
#include "reachlab/pipeline/calibration/stereo_calibration.h"
#include "reachlab/pipeline/settings/pipeline_settings.h"
#include "reachlab/pipeline/vision/camouflage.h"
#include "reachlab/pipeline/vision/segmentation.h"
#include "reachlab/pipeline/vision/tracking.h"
#include "reachlab/pipeline/vision/vision_result.h"

namespace reachlab::pipeline {

// One effector as the tracker has it after a frame: what the stages after it (the wrist
// locator) read. The blob pointers point into the frame's blobs (those given to track(), or the
// tracker's split parts) and are valid until the next track().
struct EffectorMeasurement {
  bool active = false;  // tracked, occluded or predicted: not lost
  TrackState state = TrackState::Lost;
  Eigen::Vector3d filtered_W = Eigen::Vector3d::Zero();  // the track's position after the update
  // Measured by a stereo pairing this frame (not predicted, nor from the head's outline); then:
  bool paired = false;
  Eigen::Vector3d paired_W = Eigen::Vector3d::Zero();  // the pairing's triangulation
  // Per view: the measurement's blob (a split part, or a whole blob), the labels of the whole
  // blob it is or is part of, and whether its centroid is shared (EffectorTracker::sharedItem).
  std::array<const SkinBlob*, 2> blob{};
  std::array<unsigned, 2> whole_blob_labels{};
  std::array<bool, 2> shared{};
};

class EffectorTracker {
 public:
  // `calibration` and `skeleton` (its calibration posture: where the effectors are first looked
  // for) are referenced, not copied: they must outlive the tracker (Vision's own members).
  EffectorTracker(const StereoCalibration& calibration, const ik::Skeleton& skeleton);
  EffectorTracker(const EffectorTracker&) = delete;
  EffectorTracker& operator=(const EffectorTracker&) = delete;

  // The 2D labelling's and the 3D tracks' settings (checked by the caller).
  void configure(const Tracking2DSettings& tracking2d, const Tracking3DSettings& tracking3d);
  // Forgets every track (and the last frame's time).
  void reset();
  // The hands' axes (by ik::Side: the direction from the hand's centre toward its wrist, the
  // wrist locator's last; none: not known) for the next track(): a hand blob cut by the image
  // border is measured from its wrist end (border_cut.h).
  void setHandAxes(const std::array<std::optional<Eigen::Vector3d>, 2>& axis_W) { m_hand_axis = axis_W; }

  // One frame at time `t_s` (seconds): predicts every track, labels each view's `blobs` by the
  // predictions, splits merged blobs between their effectors, pairs the views' measurements,
  // updates, loses and acquires tracks. The blobs' labels end as the 3D association's (what is
  // shown). `segmenters` are the ones that made `blobs` this frame (for the splits and the head
  // outline); `image_width` per view, pixels. `blobs` must stay until the next track():
  // measurement() reads them. No allocation after the first frames.
  void track(double t_s, std::array<std::vector<SkinBlob>, 2>& blobs,
             const std::array<ImageSegmenter, 2>& segmenters, const std::array<int, 2>& image_width);

  // Each effector's track state, position, confidence and image points into `effectors`.
  void report(std::array<EffectorTrack, kEffectorCount>& effectors) const;
  // The effector after the last track() (see EffectorMeasurement).
  EffectorMeasurement measurement(Effector e) const;
  // The effector's track was (re)acquired by the last track(): nothing measured of it before
  // belongs to this track.
  bool acquired(Effector e) const { return m_tracks[index(e)].acquired; }

 private:
  static constexpr int kMaxBlobs = 16;                               // per view, as labelBlobs
  static constexpr int kMaxItems = kMaxBlobs + int(kEffectorCount);  // blobs, then split parts
  // What one view offers as a 2D measurement: a whole blob, or the part of a merged blob that
  // the split gave to one effector (part_of: that effector; -1 for a whole blob). An unsure
  // item is a whole blob that ends short (in front of skin-coloured room, or cut by the image
  // border) and could not be put back: its disparity is not trusted (as a shared one's).
  struct Item {
    cv::Point2d px;
    int blob = -1;
    int part_of = -1;
    bool unsure = false;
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
    bool acquired = false;  // by this frame's acquire()
    Eigen::Vector3d last_W = Eigen::Vector3d::Zero();
    int unmeasured = 0;
    TrackState state = TrackState::Lost;
    std::array<double, 2> area_px{};  // expected blob area per view
    int measured_left = -1, measured_right = -1, measured_candidate = -1;
    int lost_frames = 0;                  // frames since the track was lost
    double innovation_mahalanobis = 0.0;  // of this frame's accepted measurement, 0 when none
    std::array<BlobReach, 2> reach;       // the head blob's reach per view, while clear (camouflage.h)
    HandReach hand_reach;                 // a hand's, toward its wrist (border_cut.h)
  };
  using Hypotheses = std::array<std::array<Hypothesis2D, kEffectorCount>, 2>;
  // The cheapest pairings found for each active effector (see associate).
  struct PairingOptions;

  double frameInterval(double t_s);
  void predict(double dt, Hypotheses& hyp);
  void splitMerged(const std::array<Labelling2D, 2>& labels, const Hypotheses& hyp,
                   const std::array<ImageSegmenter, 2>& segmenters);
  Item wholeBlobItem(int view, int blob, const std::array<Labelling2D, 2>& labels,
                     const ImageSegmenter& segmenter) const;
  // The hand of side `side` (ik::Side) as view `view` sees its axis at p_W (invalid: no axis).
  AxisInView handAxis(int side, int view, const Eigen::Vector3d& p_W) const;
  double depthInView(int view, const Eigen::Vector3d& p_W) const;
  // A head whose skin no view shows, measured from the silhouette's outline (head_outline.h):
  // false when the outline does not give it inside the track's gate.
  bool measureHeadOutline(Track& head, const std::array<ImageSegmenter, 2>& segmenters);
  // A track no stereo pairing measured that one view alone shows (the other hides it: a hand
  // before skin-coloured room or behind the head), measured across that view's viewing ray and
  // its depth held (one_view_measurement.cpp): false when no view, or both, offer a blob for it.
  bool measureInOneView(std::size_t e, const std::array<Labelling2D, 2>& labels);
  bool takenByAnotherTrack(std::size_t e, int view, int blob) const;
  void buildCandidates();
  void associate();
  std::optional<double> pairingCost(std::size_t e, const Candidate& cand, double cap) const;
  std::array<int, kEffectorCount> cheapestJointChoice(const PairingOptions& options) const;
  bool clash(int candidate_a, int candidate_b) const;
  void update(const std::array<Labelling2D, 2>& labels, const std::array<ImageSegmenter, 2>& segmenters);
  void acquire();
  void learnMeasuredBlobs(const std::array<ImageSegmenter, 2>& segmenters);
  const SkinBlob& itemBlob(int view, int item) const;
  bool sharedItem(int view, int item) const;
  bool sharedCandidate(const Candidate& c) const { return sharedItem(0, c.left) || sharedItem(1, c.right); }
  Eigen::Matrix3d sharedCovariance(const Eigen::Vector3d& p_W) const;
  Eigen::Vector3d restPosition(Effector e) const;

  const StereoCalibration& m_calib;
  const ik::Skeleton& m_skeleton;
  Tracking2DSettings m_tracking2d;
  Tracking3DSettings m_tracking3d;
  std::array<std::vector<SkinBlob>, 2>* m_blobs = nullptr;  // the last track()'s
  std::array<Track, kEffectorCount> m_tracks;
  std::array<std::optional<Eigen::Vector3d>, 2> m_hand_axis;
  std::array<std::array<Item, kMaxItems>, 2> m_items;
  std::array<int, 2> m_item_count{};
  std::array<std::array<SkinBlob, kEffectorCount>, 2> m_parts;  // split part per view, effector
  std::vector<Candidate> m_candidates;
  double m_last_t = 0.0;
  bool m_have_time = false;
};

}  // namespace reachlab::pipeline
