// Helpers shared by Vision (vision.cpp) and its two stages, the effector tracker
// (effector_tracker.cpp) and the wrist locator (wrist_locator.cpp).
#pragma once

#include <Eigen/Core>
#include <cmath>
#include <opencv2/core.hpp>

#include "reachlab/pipeline/calibration/stereo_calibration.h"

namespace reachlab::pipeline::detail {

inline constexpr double kHandBelowWrist = 0.08;  // hand centre below the wrist at rest, metres

inline bool finite(const cv::Point2d& p) {
  return std::isfinite(p.x) && std::isfinite(p.y);
}

// `p_W` in view `view` (0 left, 1 right) of `calib`, pixels (see projectLeft).
inline cv::Point2d project(const StereoCalibration& calib, int view, const Eigen::Vector3d& p_W) {
  return view == 0 ? projectLeft(calib, p_W) : projectRight(calib, p_W);
}

}  // namespace reachlab::pipeline::detail
