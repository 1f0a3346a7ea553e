// A hand blob cut by the image border (a hand held up out of the top of the picture): the
// blob is only the part inside the image, so its centroid lies off the hand's centre toward the
// inside, and its ellipse is the cut part's, not the hand's (overhead-tiptoe: the wrist 0.11 m
// off). While the wrist end of the hand is still in the image, the hand's centre is put back
// from that end: the end is where the hand meets the forearm, and how far the hand reaches
// from its centre to that end is remembered while the hand is seen whole.
#pragma once

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include "reachlab/pipeline/calibration/stereo_calibration.h"
#include "reachlab/pipeline/vision/segmentation.h"
#include "reachlab/pipeline/vision/vision_result.h"

namespace reachlab::pipeline {

// A hand's axis (the 3D direction from its centre toward the wrist) as one view sees it at the
// hand: the unit image direction, and the pixels per metre along it, and across the viewing ray
// (the scale a broadside axis would have).
struct AxisInView {
  bool valid = false;
  cv::Point2d u;
  double px_per_m = 0.0;
  double broadside_px_per_m = 0.0;
};
AxisInView axisInView(const StereoCalibration& calib, int view, const Eigen::Vector3d& hand_W,
                      const Eigen::Vector3d& axis_W);

// How far a hand's blob reaches from its centroid toward the wrist, along the hand's axis,
// in metres: remembered from whole blobs whose axis the view sees broadside enough.
class HandReach {
 public:
  void reset() { m_known = false; }
  // From a whole (uncut, unshared) blob of the hand: its reach along `axis` (reachAlong from
  // its centroid), pixels.
  void remember(double reach_px, const AxisInView& axis);
  bool known() const { return m_known; }
  double metres() const { return m_reach_m; }

 private:
  double m_reach_m = 0.0;
  bool m_known = false;
};

// The centroid blob `blob` (index `index` among the segmenter's blobs of this frame) would have
// whole, when it is cut by the image border: its wrist end, seen, minus the hand's reach. False
// (px unchanged) when the blob is not cut, the reach or axis is not known, or the wrist end is
// itself on the border (nothing of the hand's length is left to measure from).
bool uncutCentroid(const ImageSegmenter& segmenter, int index, const SkinBlob& blob, const AxisInView& axis,
                   const HandReach& reach, cv::Point2d& px);

}  // namespace reachlab::pipeline
