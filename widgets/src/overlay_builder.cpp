#include "reachlab/widgets/overlay_builder.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <opencv2/imgproc.hpp>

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

// The silhouette elbow cue the solvers received: a triangle (larger when more confident) and
// the confidence, in the arm's colour.
void addElbowGoal(const std::optional<ik::ElbowGoal>& goal, const pipeline::StereoCalibration& calib,
                  StereoSide side, Rgb colour, ImageOverlay& out) {
  if (!goal) return;
  const cv::Point2d p = project(calib, side, goal->p_W);
  if (!finite(p)) return;
  const double c = std::clamp(goal->confidence, 0.0, 1.0);
  const double r = 7.0 + 7.0 * c;
  out.markers.push_back({p, r, MarkerShape::Triangle, colour});
  char text[16];
  std::snprintf(text, sizeof text, "elbow %.2f", c);  // short: no heap for the label text
  // Under the marker: the hand's blob label sits above the hand, and with the arm held out
  // sideways a label beside the elbow ran into it.
  out.labels.push_back({{p.x - 2.0 * r, p.y + r + 26.0}, text, colour});
}

// A foot goal: a diamond at the ankle the solvers stand on; a heel the foot cue raised (tiptoe)
// says so, with its angle, under the marker (the ankle drawn higher than the toe's cross is then
// the cue's inference, not a mis-detection).
void addFootGoal(const ik::FootGoal& goal, const pipeline::StereoCalibration& calib, StereoSide side,
                 Rgb colour, ImageOverlay& out) {
  addGoal(goal.ankle_W, calib, side, colour, out);
  if (!(goal.heel_lift > 0.0)) return;
  const cv::Point2d p = project(calib, side, goal.ankle_W);
  if (!finite(p)) return;
  char text[24];
  std::snprintf(text, sizeof text, "heel up %.0f deg", goal.heel_lift * 180.0 / M_PI);
  out.labels.push_back({{p.x - 20.0, p.y + 22.0}, text, colour});
}

Rgb effectorColour(int effector) {
  switch (effector) {
    case 0:
      return colours::kHead;
    case 1:
      return colours::kLeft;
    case 2:
      return colours::kRight;
    default:
      return colours::kUnlabelled;
  }
}

const char* effectorLabel(int effector) {
  switch (effector) {
    case 0:
      return "head";
    case 1:
      return "left";
    case 2:
      return "right";
    default:
      return "";
  }
}

// An ellipse as a closed polyline (OpenCV's RotatedRect: full axes, angle in degrees).
void addEllipse(const cv::RotatedRect& e, Rgb colour, ImageOverlay& out) {
  if (!(e.size.width > 0 && e.size.height > 0)) return;
  ImageOverlay::Polyline line;
  line.closed = true;
  line.colour = colour;
  const double a = e.size.width / 2.0, b = e.size.height / 2.0;
  const double t = e.angle * 3.14159265358979323846 / 180.0;
  constexpr int kSides = 32;
  for (int i = 0; i < kSides; ++i) {
    const double s = 2.0 * 3.14159265358979323846 * i / kSides;
    const double x = a * std::cos(s), y = b * std::sin(s);
    line.points_px.emplace_back(e.center.x + x * std::cos(t) - y * std::sin(t),
                                e.center.y + x * std::sin(t) + y * std::cos(t));
  }
  out.polylines.push_back(std::move(line));
}

void addVision(const pipeline::VisionResult& vision, StereoSide side, ImageOverlay& out) {
  const pipeline::ViewOverlay& view = vision.views[static_cast<std::size_t>(side)];
  // Silhouette outline: the outer contours of the mask, simplified to ~1.5 px.
  if (!view.silhouette.empty()) {
    std::vector<std::vector<cv::Point>> contours;
    cv::findContours(view.silhouette, contours, cv::RETR_EXTERNAL, cv::CHAIN_APPROX_SIMPLE);
    for (const auto& contour : contours) {
      if (contour.size() < 8) continue;
      std::vector<cv::Point> simple;
      cv::approxPolyDP(contour, simple, 1.5, true);
      ImageOverlay::Polyline line;
      line.closed = true;
      line.colour = colours::kSilhouette;
      for (const cv::Point& p : simple) line.points_px.emplace_back(p.x, p.y);
      out.polylines.push_back(std::move(line));
    }
  }
  for (const pipeline::SkinBlob& blob : view.blobs) {
    const Rgb colour = effectorColour(blob.effector);
    addEllipse(blob.ellipse, colour, out);
    out.markers.push_back({blob.centroid, 3.0, MarkerShape::Cross, colour});
    // Label every effector in the blob (a merged blob carries several).
    std::string text;
    for (int e = 0; e < 3; ++e)
      if ((blob.labels >> e) & 1u) text += (text.empty() ? "" : "+") + std::string(effectorLabel(e));
    if (text.empty() && blob.effector >= 0) text = effectorLabel(blob.effector);
    if (!text.empty()) {
      const double dy = blob.ellipse.size.height > 0
                            ? std::max(blob.ellipse.size.width, blob.ellipse.size.height) / 2.0
                            : 10.0;
      out.labels.push_back({{blob.centroid.x + 6.0, blob.centroid.y - dy - 4.0}, text, colour});
    }
  }
  for (int s = 0; s < 2; ++s)
    if (view.wrist_found[static_cast<std::size_t>(s)])
      out.markers.push_back({view.wrist_px[static_cast<std::size_t>(s)], 5.0, MarkerShape::Circle,
                             s == 0 ? colours::kLeft : colours::kRight});
  if (view.cog_found) out.markers.push_back({view.cog_px, 6.0, MarkerShape::Cross, colours::kCog});
  // The foot cue's toe points: the lowest silhouette pixels it took for each foot.
  for (std::size_t s = 0; s < 2; ++s)
    if (view.toe_found[s])
      out.markers.push_back(
          {view.toe_px[s], 4.0, MarkerShape::Cross, s == 0 ? colours::kLeft : colours::kRight});
  // The hip band's two sides on its middle row (hip_band_cue.h): where the pelvis's depth was read.
  if (view.hip_edges_found) {
    out.polylines.push_back({{view.hip_edge_px[0], view.hip_edge_px[1]}, false, colours::kCog});
    for (const cv::Point2d& p : view.hip_edge_px)
      out.markers.push_back({p, 4.0, MarkerShape::Diamond, colours::kCog});
  }
  // The 3D tracks back-projected: where the tracker believes each effector is.
  for (std::size_t e = 0; e < pipeline::kEffectorCount; ++e) {
    const pipeline::EffectorTrack& track = vision.effectors[e];
    if (track.state == pipeline::TrackState::Lost) continue;
    const cv::Point2d p = track.px[static_cast<std::size_t>(side)];
    if (finite(p)) out.markers.push_back({p, 9.0, MarkerShape::Circle, effectorColour(static_cast<int>(e))});
  }
}

}  // namespace

void buildOverlay(const pipeline::FrameResult& result, const pipeline::StereoCalibration* calib,
                  StereoSide side, const OverlayOptions& options, ImageOverlay& out) {
  out.clear();
  if (options.vision && result.vision.valid) addVision(result.vision, side, out);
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
    for (int s = 0; s < 2; ++s)
      if (const std::optional<ik::FootGoal>& foot = result.goals.foot(s))
        addFootGoal(*foot, *calib, side, s == 0 ? colours::kLeft : colours::kRight, out);
  }
  if (options.elbow_cue) {
    addElbowGoal(result.goals.elbow_left, *calib, side, colours::kLeft, out);
    addElbowGoal(result.goals.elbow_right, *calib, side, colours::kRight, out);
  }
}

}  // namespace reachlab::widgets
