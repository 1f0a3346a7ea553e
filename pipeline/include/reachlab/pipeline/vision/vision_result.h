// What the vision stage found in one stereo pair, as a plain value inside FrameResult: the
// per-effector 3D track state and every 2D overlay the GUI draws on the two images.
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstddef>
#include <cstdint>
#include <opencv2/core.hpp>
#include <string_view>
#include <vector>

#include "reachlab/pipeline/settings/pipeline_settings.h"

namespace reachlab::pipeline {

// The three skin effectors vision tracks. Index order is used by every array below.
enum class Effector : int { Head = 0, HandLeft = 1, HandRight = 2 };
inline constexpr std::size_t kEffectorCount = 3;
constexpr std::size_t index(Effector e) {
  return static_cast<std::size_t>(e);
}
constexpr std::string_view effectorName(Effector e) {
  constexpr std::array<std::string_view, kEffectorCount> names = {"head", "hand_left", "hand_right"};
  return names[index(e)];
}

// Tracked: measured this frame. Occluded: merged with another skin blob (hand over face,
// hands together) in at least one view: measured from its part of the split union (depth
// mostly from the prediction), or only predicted while the members lie on top of each other
// (frames_unmeasured > 0). Predicted: no
// acceptable stereo measurement for a few frames, position extrapolated by the Kalman filter
// (but across the viewing ray of a view that still shows it alone, where it is measured).
// Lost: no measurement for longer than the lost limit; its goal is dropped.
enum class TrackState : int { Tracked = 0, Occluded = 1, Predicted = 2, Lost = 3 };
constexpr std::string_view trackStateName(TrackState s) {
  constexpr std::array<std::string_view, 4> names = {"tracked", "occluded", "predicted", "lost"};
  return names[static_cast<std::size_t>(s)];
}

struct EffectorTrack {
  TrackState state = TrackState::Lost;
  double confidence = 0.0;                        // 1 measured, decays while predicted, 0 lost
  Eigen::Vector3d p_W = Eigen::Vector3d::Zero();  // filtered position (blob centre), world, metres
  Eigen::Vector3d v_W = Eigen::Vector3d::Zero();  // filtered velocity, metres per second
  int frames_unmeasured = 0;                      // consecutive frames without a measurement
  double innovation_mahalanobis = 0.0;            // of the accepted measurement (0 when none)
  std::array<cv::Point2d, 2> px{};                // p_W back-projected into [left, right]
};

// One skin blob of one image. `effector` is -1 when the blob is not labelled; a merged blob
// carries the labels of every effector inside it in `labels` (bit i = Effector i).
struct SkinBlob {
  cv::Point2d centroid;
  double area_px = 0.0;
  cv::RotatedRect ellipse;  // from second-order moments: size = full axes (2 * 2 sigma)
  cv::Rect bbox;
  int effector = -1;
  unsigned labels = 0;
  // Sides of the blob in front of skin-coloured room (camouflage.h): the blob may end short
  // there, so its centroid is off toward the other side.
  static constexpr std::uint8_t kCamouflagedLeft = 1, kCamouflagedRight = 2;
  std::uint8_t camouflaged = 0;
  // Image borders the blob touches: it may go on beyond them, and then its centroid and ellipse
  // are those of the part inside the image (a hand held up out of the top of the picture).
  static constexpr std::uint8_t kCutLeft = 1, kCutRight = 2, kCutTop = 4, kCutBottom = 8;
  std::uint8_t cut = 0;
};

// Everything drawn on one image of the pair.
struct ViewOverlay {
  cv::Mat silhouette;                     // CV_8U mask (255 = subject), image size
  cv::Rect silhouette_box;                // bounding box of the silhouette (empty: none)
  std::vector<SkinBlob> blobs;            // skin blobs inside the silhouette
  std::array<cv::Point2d, 2> wrist_px{};  // wrist points found on the hand ellipses [L, R]
  std::array<bool, 2> wrist_found{};
  std::array<cv::Point2d, 2> elbow_px{};      // the elbow hints used for the wrists [L, R]
  std::array<cv::Point2d, 2> elbow_cue_px{};  // the silhouette elbow cue (elbow_cue.h) [L, R]
  std::array<bool, 2> elbow_cue_found{};
  std::array<cv::Point2d, 2> toe_px{};  // the foot cue's toe points (foot_cue.h) [L, R]
  std::array<bool, 2> toe_found{};
  std::array<cv::Point2d, 2>
      hip_edge_px{};  // the hip band's sides (hip_band_cue.h) [left, right in the image]
  bool hip_edges_found = false;
  cv::Point2d cog_px;  // silhouette centroid (m10/m00, m01/m00)
  bool cog_found = false;
  double scene_gain = 1.0;  // empty-scene segmentation: the light relative to the learned scene
};

struct VisionResult {
  bool valid = false;  // false when vision did not run on this frame
  std::array<EffectorTrack, kEffectorCount> effectors{};
  // 3D wrists and silhouette CoG, world frame (also in goals when found). Wrists are indexed
  // by ik::Side.
  std::array<Eigen::Vector3d, 2> wrist_W{};
  std::array<bool, 2> wrist_found{};
  std::array<std::array<cv::Point2d, 2>, 2> wrist_px_reprojected{};  // [side][view]
  // The silhouette elbow cue per side (elbow_cue.h): found = handed to the solvers as a goal;
  // the confidence is kept also when it stayed below the threshold.
  std::array<Eigen::Vector3d, 2> elbow_W{};
  std::array<bool, 2> elbow_found{};
  std::array<double, 2> elbow_confidence{};
  // The silhouette hip band (hip_band_cue.h): the pelvis's sides' mid-point; found = a goal.
  Eigen::Vector3d pelvis_W = Eigen::Vector3d::Zero();
  bool pelvis_found = false;
  Eigen::Vector3d cog_W = Eigen::Vector3d::Zero();
  bool cog_found = false;
  std::array<cv::Point2d, 2> cog_px_reprojected{};  // [view]
  std::array<ViewOverlay, 2> views{};               // [left, right]
  bool chroma_key = true;                           // false: another segmentation method in use
  SegmentationMethod segmentation = SegmentationMethod::ChromaKey;
  // The empty scene is learned (EmptyScene segmentation finds nothing without it), and whether
  // a capture of it is under way.
  bool scene_ready = false;
  bool capturing_background = false;
};

}  // namespace reachlab::pipeline
