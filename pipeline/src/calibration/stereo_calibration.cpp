#include "reachlab/pipeline/calibration/stereo_calibration.h"

#include <cmath>
#include <limits>
#include <opencv2/calib3d.hpp>

namespace reachlab::pipeline {
namespace {

Eigen::Matrix3d toEigen(const cv::Matx33d& m) {
  Eigen::Matrix3d out;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) out(r, c) = m(r, c);
  return out;
}

// Applies OpenCV's distortion model to normalised coordinates: radial/tangential (k1 k2 p1
// p2 k3), the rational model (k4 k5 k6) and thin prism (s1..s4) when D holds 8 or 12 values,
// as files from OpenCV's stereo_calib sample (CALIB_RATIONAL_MODEL) do.
cv::Point2d distortAndProject(const cv::Matx33d& M, const cv::Mat& D, const Eigen::Vector3d& p_C) {
  if (!(p_C.z() > 1e-9)) {
    const double nan = std::numeric_limits<double>::quiet_NaN();
    return {nan, nan};
  }
  const double x = p_C.x() / p_C.z();
  const double y = p_C.y() / p_C.z();
  double k[12] = {0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0};
  const int count = D.empty() ? 0 : static_cast<int>(D.total());
  for (int i = 0; i < std::min(count, 12); ++i) k[i] = D.at<double>(i);
  const double r2 = x * x + y * y;
  const double r4 = r2 * r2;
  const double r6 = r4 * r2;
  const double radial = (1.0 + k[0] * r2 + k[1] * r4 + k[4] * r6) / (1.0 + k[5] * r2 + k[6] * r4 + k[7] * r6);
  const double xd = x * radial + 2.0 * k[2] * x * y + k[3] * (r2 + 2.0 * x * x) + k[8] * r2 + k[9] * r4;
  const double yd = y * radial + k[2] * (r2 + 2.0 * y * y) + 2.0 * k[3] * x * y + k[10] * r2 + k[11] * r4;
  return {M(0, 0) * xd + M(0, 1) * yd + M(0, 2), M(1, 1) * yd + M(1, 2)};
}

// Viewing ray direction in the camera frame for a distorted pixel.
Eigen::Vector3d rayOf(const cv::Matx33d& M, const cv::Mat& D, const cv::Point2d& px) {
  cv::Matx<double, 1, 2> in(px.x, px.y);
  cv::Matx<double, 1, 2> out;
  cv::Mat in_mat(1, 1, CV_64FC2, in.val), out_mat(1, 1, CV_64FC2, out.val);
  cv::undistortPoints(in_mat, out_mat, M, D);
  return Eigen::Vector3d(out(0, 0), out(0, 1), 1.0).normalized();
}

}  // namespace

Eigen::Isometry3d StereoCalibration::X_ClCr() const {
  // p_Cr = R p_Cl + T  =>  the right camera's pose in the left frame is the inverse.
  Eigen::Isometry3d X_CrCl = Eigen::Isometry3d::Identity();
  X_CrCl.linear() = toEigen(R);
  X_CrCl.translation() = Eigen::Vector3d(T[0], T[1], T[2]);
  return X_CrCl.inverse();
}

void StereoCalibration::updateEssentialAndFundamental() {
  const cv::Matx33d tx(0, -T[2], T[1], T[2], 0, -T[0], -T[1], T[0], 0);
  E = tx * R;
  F = M2.inv().t() * E * M1.inv();
  if (std::abs(F(2, 2)) > 1e-12) F = F * (1.0 / F(2, 2));
}

cv::Point2d projectLeft(const StereoCalibration& calib, const Eigen::Vector3d& p_W) {
  return distortAndProject(calib.M1, calib.D1, calib.X_WCl.inverse() * p_W);
}

cv::Point2d projectRight(const StereoCalibration& calib, const Eigen::Vector3d& p_W) {
  return distortAndProject(calib.M2, calib.D2, calib.X_WCr().inverse() * p_W);
}

ViewingRay viewingRay(const StereoCalibration& calib, int view, const cv::Point2d& px) {
  const Eigen::Isometry3d X_WC = view == 0 ? calib.X_WCl : calib.X_WCr();
  ViewingRay ray;
  ray.origin_W = X_WC.translation();
  ray.direction_W =
      X_WC.linear() * (view == 0 ? rayOf(calib.M1, calib.D1, px) : rayOf(calib.M2, calib.D2, px));
  return ray;
}

Triangulation triangulate(const StereoCalibration& calib, const cv::Point2d& left_px,
                          const cv::Point2d& right_px) {
  Triangulation result;
  if (!(std::isfinite(left_px.x) && std::isfinite(left_px.y) && std::isfinite(right_px.x) &&
        std::isfinite(right_px.y)))
    return result;
  const ViewingRay left = viewingRay(calib, 0, left_px), right = viewingRay(calib, 1, right_px);
  const Eigen::Vector3d &o1 = left.origin_W, &o2 = right.origin_W;
  const Eigen::Vector3d &d1 = left.direction_W, &d2 = right.direction_W;
  // Closest points o1 + s d1 and o2 + t d2 of the two rays.
  const Eigen::Vector3d w = o1 - o2;
  const double b = d1.dot(d2);
  const double denom = 1.0 - b * b;
  if (denom < 1e-12) return result;
  const double d = d1.dot(w);
  const double e = d2.dot(w);
  const double s = (b * e - d) / denom;
  const double t = (e - b * d) / denom;
  if (s <= 0.0 || t <= 0.0) return result;
  const Eigen::Vector3d q1 = o1 + s * d1;
  const Eigen::Vector3d q2 = o2 + t * d2;
  result.p_W = 0.5 * (q1 + q2);
  result.ray_gap = (q1 - q2).norm();
  const cv::Point2d l = projectLeft(calib, result.p_W);
  const cv::Point2d r = projectRight(calib, result.p_W);
  result.reprojection_px = 0.5 * (cv::norm(l - left_px) + cv::norm(r - right_px));
  result.valid = true;
  return result;
}

}  // namespace reachlab::pipeline
