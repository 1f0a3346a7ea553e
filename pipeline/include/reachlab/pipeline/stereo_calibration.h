// The stereo rig: intrinsics, distortion and extrinsics of the two cameras (OpenCV's
// stereo_calib key names M1 D1 M2 D2 R T E F) plus the rig's pose in the world frame.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <opencv2/core.hpp>

namespace reachlab::pipeline {

// Camera frames follow OpenCV: x right, y down, z forward. The left camera is the stereo
// reference: R, T map a point from the left camera frame to the right one (p_Cr = R p_Cl + T).
struct StereoCalibration {
  cv::Size image_size;                                                           // pixels, both cameras
  cv::Matx33d M1 = cv::Matx33d::eye(), M2 = cv::Matx33d::eye();                  // camera matrices
  cv::Mat D1 = cv::Mat::zeros(1, 5, CV_64F), D2 = cv::Mat::zeros(1, 5, CV_64F);  // distortion
  cv::Matx33d R = cv::Matx33d::eye();
  cv::Vec3d T = cv::Vec3d(0, 0, 0);
  cv::Matx33d E = cv::Matx33d::zeros(), F = cv::Matx33d::zeros();
  Eigen::Isometry3d X_WCl = Eigen::Isometry3d::Identity();  // left camera pose in the world
  double rms_px = 0.0;  // reprojection error of the calibration that produced it (0: synthetic)

  Eigen::Isometry3d X_ClCr() const;  // right camera pose in the left camera frame
  Eigen::Isometry3d X_WCr() const { return X_WCl * X_ClCr(); }
  double baseline() const { return cv::norm(T); }
  // E and F recomputed from R, T, M1, M2 (what a synthetic rig needs before saving).
  void updateEssentialAndFundamental();
};

// Pixel coordinates (with distortion) of a world point in the left/right image; z <= 0 in the
// camera frame gives a non-finite result. No allocation.
cv::Point2d projectLeft(const StereoCalibration& calib, const Eigen::Vector3d& p_W);
cv::Point2d projectRight(const StereoCalibration& calib, const Eigen::Vector3d& p_W);

struct Triangulation {
  Eigen::Vector3d p_W = Eigen::Vector3d::Zero();
  double ray_gap = 0.0;          // closest distance between the two viewing rays, metres
  double reprojection_px = 0.0;  // mean reprojection error in the two images, pixels
  bool valid = false;            // false when the rays are parallel or the point is behind
};

// Midpoint triangulation of one correspondence (pixels in distorted images). The ray gap is
// what calibration clicks are judged by (reject above 2 cm).
Triangulation triangulate(const StereoCalibration& calib, const cv::Point2d& left_px,
                          const cv::Point2d& right_px);

}  // namespace reachlab::pipeline
