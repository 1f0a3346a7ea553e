#include "border_cut.h"

#include <cmath>

#include "vision_internal.h"

namespace reachlab::pipeline {
namespace {

// A view sees the axis broadside enough to measure the hand's reach along it when the axis is
// at most 45 degrees out of the image plane (its image at least cos 45 of its length).
constexpr double kMinBroadside = 0.7071;

}  // namespace

AxisInView axisInView(const StereoCalibration& calib, int view, const Eigen::Vector3d& hand_W,
                      const Eigen::Vector3d& axis_W) {
  constexpr double kStep = 0.01;  // metres, as the wrist locator's Jacobians
  AxisInView a;
  const double n = axis_W.norm();
  if (!(n > 1e-9)) return a;
  const cv::Point2d c = detail::project(calib, view, hand_W);
  const cv::Point2d d = (detail::project(calib, view, hand_W + (kStep / n) * axis_W) - c) * (1.0 / kStep);
  const Eigen::Isometry3d X_WC = view == 0 ? calib.X_WCl : calib.X_WCr();
  const double depth = (X_WC.inverse() * hand_W).z();
  const double fx = view == 0 ? calib.M1(0, 0) : calib.M2(0, 0);
  const double len = cv::norm(d);
  if (!detail::finite(d) || !(len > 1e-6) || !(depth > 0.0)) return a;
  a.valid = true;
  a.u = d * (1.0 / len);
  a.px_per_m = len;
  a.broadside_px_per_m = fx / depth;
  return a;
}

void HandReach::remember(double reach_px, const AxisInView& axis) {
  if (!axis.valid || !std::isfinite(reach_px) || axis.px_per_m < kMinBroadside * axis.broadside_px_per_m)
    return;
  const double r = reach_px / axis.px_per_m;
  m_reach_m = m_known ? 0.5 * (m_reach_m + r) : r;  // as the tracks' expected areas
  m_known = true;
}

bool uncutCentroid(const ImageSegmenter& segmenter, int index, const SkinBlob& blob, const AxisInView& axis,
                   const HandReach& reach, cv::Point2d& px) {
  if (blob.cut == 0 || !axis.valid || !reach.known()) return false;
  bool at_border = false;
  const double seen = segmenter.reachAlong(index, blob.centroid, axis.u, at_border);
  if (at_border || !std::isfinite(seen)) return false;
  px = blob.centroid + axis.u * (seen - reach.metres() * axis.px_per_m);
  return true;
}

}  // namespace reachlab::pipeline
