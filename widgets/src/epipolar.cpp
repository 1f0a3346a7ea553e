#include "reachlab/widgets/epipolar.h"

#include <cmath>
#include <opencv2/calib3d.hpp>

namespace reachlab::widgets {

void epipolarCurve(const pipeline::StereoCalibration& calib, StereoSide from, const cv::Point2d& px,
                   std::vector<cv::Point2d>& curve_px, double near_m, double far_m, int samples) {
  curve_px.clear();
  const bool left = from == StereoSide::Left;
  const cv::Matx33d& K = left ? calib.M1 : calib.M2;
  const cv::Mat& D = left ? calib.D1 : calib.D2;
  std::vector<cv::Point2d> distorted{px}, normalised;
  cv::undistortPoints(distorted, normalised, cv::Mat(K), D);
  const Eigen::Isometry3d X_WC = left ? calib.X_WCl : calib.X_WCr();
  const Eigen::Vector3d ray_C(normalised[0].x, normalised[0].y, 1.0);
  // Depths spaced evenly in inverse depth: disparity changes evenly along the curve.
  const double inv_near = 1.0 / near_m, inv_far = 1.0 / far_m;
  for (int i = 0; i < samples; ++i) {
    const double s = samples > 1 ? static_cast<double>(i) / (samples - 1) : 0.0;
    const double depth = 1.0 / (inv_near + s * (inv_far - inv_near));
    const Eigen::Vector3d p_W = X_WC * (depth * ray_C);
    const cv::Point2d q = left ? pipeline::projectRight(calib, p_W) : pipeline::projectLeft(calib, p_W);
    if (std::isfinite(q.x) && std::isfinite(q.y)) curve_px.push_back(q);
  }
}

}  // namespace reachlab::widgets
