// Drawn silhouettes for the cue tests: body parts as capsules rasterised into one view's mask of
// a stereo rig (elbow_cue_test.cpp, foot_cue_test.cpp).
#pragma once

#include <Eigen/Core>
#include <cmath>
#include <opencv2/imgproc.hpp>
#include <vector>

#include "reachlab/pipeline/calibration/stereo_calibration.h"

namespace reachlab::testing {

struct Capsule {
  Eigen::Vector3d a, b;
  double radius;
};

// Rasterises capsules into one view's mask: discs along the axis, each of the radius its
// sphere projects to (measured across the image's vertical, good enough at 2.5 m).
inline cv::Mat drawMask(const pipeline::StereoCalibration& rig, int view, const std::vector<Capsule>& parts) {
  cv::Mat mask(rig.image_size, CV_8UC1, cv::Scalar(0));
  const auto project = [&](const Eigen::Vector3d& p) {
    return view == 0 ? pipeline::projectLeft(rig, p) : pipeline::projectRight(rig, p);
  };
  for (const Capsule& c : parts) {
    for (int i = 0; i <= 100; ++i) {
      const Eigen::Vector3d p = c.a + (c.b - c.a) * (i / 100.0);
      const cv::Point2d q = project(p);
      const double r = cv::norm(project(p + Eigen::Vector3d(0, 0, c.radius)) - q);
      cv::circle(mask, cv::Point(static_cast<int>(std::lround(q.x)), static_cast<int>(std::lround(q.y))),
                 static_cast<int>(std::lround(r)), cv::Scalar(255), cv::FILLED);
    }
  }
  return mask;
}

}  // namespace reachlab::testing
