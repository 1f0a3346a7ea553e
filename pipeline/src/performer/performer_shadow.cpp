// The performer's shadow in the textured room (part of PerformerRenderer): every body shape's
// outline seen from the room's lamp, cast onto the floor and the back wall, seen by the camera,
// blurred into a penumbra and multiplied into the background before the body is drawn.
#include <algorithm>
#include <cmath>
#include <cstring>

#include "performer/convex_fill.h"
#include "reachlab/pipeline/performer/performer_renderer.h"
#include "render_geometry.h"
#include "room_backdrop.h"

namespace reachlab::pipeline {
namespace {

constexpr int kShift = 4;              // sub-pixel bits of the polygon vertices
constexpr double kShadowDepth = 0.45;  // the lamp's share of the light where it is blocked

// Where the ray from `lamp` through `p` meets the floor (plane 0, z = 0) or the back wall
// (plane 1); false when it never does (the point is not between the lamp and the plane).
bool castOnto(int plane, const Eigen::Vector3d& lamp, const Eigen::Vector3d& p, Eigen::Vector3d& on_plane) {
  const Eigen::Vector3d d = p - lamp;
  const double t = plane == 0 ? (d.z() < -1e-6 ? -lamp.z() / d.z() : -1.0)
                              : (d.x() < -1e-6 ? (room::kBackWallX - lamp.x()) / d.x() : -1.0);
  if (!(t >= 1.0)) return false;
  on_plane = lamp + t * d;
  return true;
}

}  // namespace

// Fills the shadow of every shape on `plane` into view.blurred (as scratch, 255 = shadow) and
// keeps the pixels that show that plane; returns the box drawn into.
cv::Rect PerformerRenderer::shadowOnPlane(View& view, const PerformerPose& pose, int plane) {
  const Camera& cam = view.camera;
  const cv::Rect image(0, 0, m_size.width, m_size.height);
  std::array<Eigen::Vector3d, kOutlinePoints> outline;
  std::array<cv::Point2d, kOutlinePoints> pts;
  std::array<cv::Point2d, 2 * kOutlinePoints + 1> hull;
  std::array<cv::Point, 2 * kOutlinePoints + 1> fixed;
  cv::Rect box;
  for (std::size_t s = 0; s < kShapeCount; ++s) {
    const BodyShape& shape = m_model.shapes[s];
    if (!shapeOutline(shape, pose.X_WB[index(shape.bone)], room::kLampW, outline)) continue;
    bool ok = true;
    for (int i = 0; i < kOutlinePoints && ok; ++i) {
      Eigen::Vector3d q;
      ok = castOnto(plane, room::kLampW, outline[i], q);
      if (ok) pts[i] = cam.project(q, ok);
    }
    if (!ok) continue;
    const int k = convexHull(pts, kOutlinePoints, hull);
    if (k < 3) continue;
    double x0 = 1e9, y0 = 1e9, x1 = -1e9, y1 = -1e9;
    for (int i = 0; i < k; ++i) {
      x0 = std::min(x0, hull[i].x), y0 = std::min(y0, hull[i].y);
      x1 = std::max(x1, hull[i].x), y1 = std::max(y1, hull[i].y);
      fixed[i] = cv::Point(static_cast<int>(std::lround(hull[i].x * (1 << kShift))),
                           static_cast<int>(std::lround(hull[i].y * (1 << kShift))));
    }
    const cv::Rect drawn = cv::Rect(cv::Point(static_cast<int>(std::floor(std::max(x0, -1.0))),
                                              static_cast<int>(std::floor(std::max(y0, -1.0)))),
                                    cv::Point(static_cast<int>(std::ceil(std::min(x1, 1e5))) + 1,
                                              static_cast<int>(std::ceil(std::min(y1, 1e5))) + 1)) &
                           image;
    if (drawn.empty()) continue;
    fillConvexPolygon(view.blurred, fixed.data(), k, cv::Scalar(255), kShift);
    box = box.empty() ? drawn : (box | drawn);
  }
  const unsigned char wanted = plane == 0 ? room::kFloor : room::kBackWall;
  for (int y = box.y; y < box.y + box.height; ++y) {
    unsigned char* scratch = view.blurred.ptr<unsigned char>(y);
    unsigned char* shadow = view.shadow.ptr<unsigned char>(y);
    const unsigned char* surface = view.surface.ptr<unsigned char>(y);
    for (int x = box.x; x < box.x + box.width; ++x) {
      if (scratch[x] && surface[x] == wanted) shadow[x] = 255;
      scratch[x] = 0;
    }
  }
  return box;
}

// A box blur of view.shadow into view.blurred over `box` (which has a blur radius of margin
// around every shadow pixel), separably with running sums.
void PerformerRenderer::blurShadow(View& view, const cv::Rect& box) {
  const int r = std::max(2, m_size.width / 90);
  const int w = box.width, h = box.height;
  int* rows = m_blur_sums.data();  // horizontal sums, box-sized
  for (int y = 0; y < h; ++y) {
    const unsigned char* in = view.shadow.ptr<unsigned char>(y + box.y) + box.x;
    int* out = rows + static_cast<std::size_t>(y) * w;
    int sum = 0;
    for (int x = 0; x < std::min(r, w); ++x) sum += in[x];
    for (int x = 0; x < w; ++x) {
      if (x + r < w) sum += in[x + r];
      if (x - r - 1 >= 0) sum -= in[x - r - 1];
      out[x] = sum;
    }
  }
  const int area = (2 * r + 1) * (2 * r + 1);
  for (int x = 0; x < w; ++x) {
    int sum = 0;
    for (int y = 0; y < std::min(r, h); ++y) sum += rows[static_cast<std::size_t>(y) * w + x];
    for (int y = 0; y < h; ++y) {
      if (y + r < h) sum += rows[static_cast<std::size_t>(y + r) * w + x];
      if (y - r - 1 >= 0) sum -= rows[static_cast<std::size_t>(y - r - 1) * w + x];
      view.blurred.ptr<unsigned char>(y + box.y)[box.x + x] = static_cast<unsigned char>(sum / area);
    }
  }
}

void PerformerRenderer::castShadow(View& view, const PerformerPose& pose, cv::Mat& image) {
  if (view.shadow.empty()) {  // first frame: buffers for the life of the renderer
    view.shadow = cv::Mat::zeros(m_size, CV_8U);
    view.blurred = cv::Mat::zeros(m_size, CV_8U);
    m_blur_sums.resize(static_cast<std::size_t>(m_size.area()));
  }
  std::memset(view.shadow.data, 0, view.shadow.total());
  cv::Rect box = shadowOnPlane(view, pose, 0);
  const cv::Rect wall = shadowOnPlane(view, pose, 1);
  box = box.empty() ? wall : wall.empty() ? box : (box | wall);
  if (box.empty()) return;
  const int r = std::max(2, m_size.width / 90);
  box = (box + cv::Size(2 * r + 2, 2 * r + 2) - cv::Point(r + 1, r + 1)) &
        cv::Rect(0, 0, m_size.width, m_size.height);
  blurShadow(view, box);
  for (int y = box.y; y < box.y + box.height; ++y) {
    const unsigned char* s = view.blurred.ptr<unsigned char>(y);
    unsigned char* p = image.ptr<unsigned char>(y);
    for (int x = box.x; x < box.x + box.width; ++x) {
      if (!s[x]) continue;
      const int keep = 256 - static_cast<int>(kShadowDepth * s[x] + 0.5);  // of 256
      for (int c = 0; c < 3; ++c) p[3 * x + c] = static_cast<unsigned char>((p[3 * x + c] * keep) >> 8);
      view.blurred.ptr<unsigned char>(y)[x] = 0;  // scratch for the next frame
    }
  }
}

}  // namespace reachlab::pipeline
