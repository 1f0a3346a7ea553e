// The stereo rig: intrinsics, distortion and extrinsics of the two cameras (OpenCV's
// stereo_calib key names M1 D1 M2 D2 R T E F) plus the rig's pose in the world frame.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <opencv2/core.hpp>
#include <stdexcept>
#include <string>

namespace reachlab::pipeline {

// Camera frames follow OpenCV: x right, y down, z forward. The left camera is the stereo
// reference: R, T map a point from the left camera frame to the right one (p_Cr = R p_Cl + T).
struct StereoCalibration {
  cv::Size image_size;                                           // pixels, both cameras
  cv::Matx33d M1 = cv::Matx33d::eye(), M2 = cv::Matx33d::eye();  // camera matrices
  // Distortion, OpenCV order (k1 k2 p1 p2 [k3 [k4 k5 k6 [s1 s2 s3 s4]]]): 4, 5, 8 or 12 values.
  cv::Mat D1 = cv::Mat::zeros(1, 5, CV_64F), D2 = cv::Mat::zeros(1, 5, CV_64F);
  cv::Matx33d R = cv::Matx33d::eye();
  cv::Vec3d T = cv::Vec3d(0, 0, 0);
  cv::Matx33d E = cv::Matx33d::zeros(), F = cv::Matx33d::zeros();
  Eigen::Isometry3d X_WCl = Eigen::Isometry3d::Identity();  // left camera pose in the world
  double rms_px = 0.0;  // reprojection error of the calibration that produced it (0: unknown/synthetic)

  Eigen::Isometry3d X_ClCr() const;  // right camera pose in the left camera frame
  Eigen::Isometry3d X_WCr() const { return X_WCl * X_ClCr(); }
  double baseline() const { return cv::norm(T); }
  // E and F recomputed from R, T, M1, M2 (what a synthetic rig needs before saving).
  void updateEssentialAndFundamental();
};

// A calibration file that cannot be read or does not hold a valid rig. The message names the
// file and, when one is at fault, the key and what was expected.
// The largest image side a camera, a calibration or a stored frame may have (pixels): checked
// before any image of that size is allocated.
inline constexpr int kMaxImageSide = 16384;

class CalibrationError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Writes one OpenCV FileStorage file (YAML, or XML/JSON by the extension) holding
// image_width, image_height, M1 D1 M2 D2 R T E F (OpenCV's stereo_calib names), the
// rectification R1 R2 P1 P2 Q the sample also writes, X_WCl (4x4, metres) and rms (pixels).
// Throws CalibrationError if the file cannot be written or the rig is invalid (same checks
// as loading).
void saveStereoCalibration(const StereoCalibration& calib, const std::string& path);

// Reads a file written by saveStereoCalibration (or any file with at least M1 D1 M2 D2 R T
// and image_width/image_height). E and F are recomputed when absent; X_WCl defaults to the
// identity (world = left camera frame) and rms to 0 when absent. Throws CalibrationError
// naming the file and the missing or malformed key.
StereoCalibration loadStereoCalibration(const std::string& path);

// Reads the pair OpenCV's samples/cpp/stereo_calib.cpp writes: intrinsics.yml (M1 D1 M2 D2)
// and extrinsics.yml (R T, plus R1 R2 P1 P2 Q which are ignored). The sample stores no image
// size: image_size is taken from image_width/image_height in either file when present and
// is otherwise left 0x0 for the caller to set from the first frame. Same defaults and errors
// as the one-file form.
StereoCalibration loadStereoCalibration(const std::string& intrinsics_path,
                                        const std::string& extrinsics_path);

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

// The viewing ray of a pixel (distorted image) of view 0 (left) or 1 (right), world frame:
// origin the camera centre, direction unit.
struct ViewingRay {
  Eigen::Vector3d origin_W = Eigen::Vector3d::Zero();
  Eigen::Vector3d direction_W = Eigen::Vector3d::UnitZ();
};
ViewingRay viewingRay(const StereoCalibration& calib, int view, const cv::Point2d& px);

// Midpoint triangulation of one correspondence (pixels in distorted images). The ray gap is
// what calibration clicks are judged by (reject above 2 cm).
Triangulation triangulate(const StereoCalibration& calib, const cv::Point2d& left_px,
                          const cv::Point2d& right_px);

}  // namespace reachlab::pipeline
