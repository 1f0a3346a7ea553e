#include "reachlab/widgets/overlay_builder.h"

#include <cmath>

#include "reachlab/widgets/skeleton_bones.h"

namespace reachlab::widgets {
namespace {

cv::Point2d project(const pipeline::StereoCalibration& calib, StereoSide side, const Eigen::Vector3d& p_W) {
  return side == StereoSide::Left ? pipeline::projectLeft(calib, p_W) : pipeline::projectRight(calib, p_W);
}

bool finite(const cv::Point2d& p) {
  return std::isfinite(p.x) && std::isfinite(p.y);
}

void addSkeleton(const std::array<Eigen::Vector3d, ik::kJointCount>& p_W,
                 const pipeline::StereoCalibration& calib, StereoSide side, Rgb colour, ImageOverlay& out) {
  std::array<cv::Point2d, ik::kJointCount> px;
  for (std::size_t j = 0; j < ik::kJointCount; ++j) px[j] = project(calib, side, p_W[j]);
  for (const Bone& bone : kBones) {
    const cv::Point2d& a = px[ik::index(bone.from)];
    const cv::Point2d& b = px[ik::index(bone.to)];
    if (!finite(a) || !finite(b)) continue;
    out.polylines.push_back({{a, b}, false, colour});
  }
  for (const cv::Point2d& p : px)
    if (finite(p)) out.markers.push_back({p, 2.5, MarkerShape::Square, colour});
}

void addGoal(const std::optional<Eigen::Vector3d>& goal_W, const pipeline::StereoCalibration& calib,
             StereoSide side, Rgb colour, ImageOverlay& out) {
  if (!goal_W) return;
  const cv::Point2d p = project(calib, side, *goal_W);
  if (finite(p)) out.markers.push_back({p, 7.0, MarkerShape::Diamond, colour});
}

}  // namespace

void buildOverlay(const pipeline::FrameResult& result, const pipeline::StereoCalibration* calib,
                  StereoSide side, const OverlayOptions& options, ImageOverlay& out) {
  out.clear();
  if (!calib) return;
  if (options.truth && result.truth) addSkeleton(result.truth->p_W, *calib, side, colours::kTruth, out);
  if (options.analytic_skeleton && result.analytic.valid)
    addSkeleton(result.analytic.p_W, *calib, side, colours::kAnalytic, out);
  if (options.numeric_skeleton && result.numeric.valid)
    addSkeleton(result.numeric.p_W, *calib, side, colours::kNumeric, out);
  if (options.goals) {
    addGoal(result.goals.head_W, *calib, side, colours::kHead, out);
    addGoal(result.goals.wrist_left_W, *calib, side, colours::kLeft, out);
    addGoal(result.goals.wrist_right_W, *calib, side, colours::kRight, out);
    addGoal(result.goals.cog_W, *calib, side, colours::kCog, out);
  }
}

}  // namespace reachlab::widgets
