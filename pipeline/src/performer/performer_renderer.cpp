#include "reachlab/pipeline/performer/performer_renderer.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>
#include <random>
#include <vector>

#include "performer/convex_fill.h"
#include "render_geometry.h"
#include "room_backdrop.h"
#include "seed_mix.h"

namespace reachlab::pipeline {
namespace {

constexpr int kShift = 4;         // sub-pixel bits of the polygon vertices
constexpr int kNoiseMargin = 64;  // noise tables are this much larger than the image

cv::Vec3b lerp(const cv::Vec3b& a, const cv::Vec3b& b, double t) {
  cv::Vec3b out;
  for (int c = 0; c < 3; ++c) out[c] = cv::saturate_cast<uchar>(a[c] + t * (b[c] - a[c]));
  return out;
}

}  // namespace

cv::Point2d PerformerRenderer::Camera::project(const Eigen::Vector3d& p_W, bool& in_front) const {
  const Eigen::Vector3d p = R_CW * p_W + p_CW;
  if (!(p.z() > 0.05)) {
    in_front = false;
    return {0.0, 0.0};
  }
  // Same model as stereo_calibration.cpp's projection (OpenCV k1 k2 p1 p2 k3).
  const double x = p.x() / p.z(), y = p.y() / p.z();
  const double r2 = x * x + y * y;
  const double radial = 1.0 + k[0] * r2 + k[1] * r2 * r2 + k[4] * r2 * r2 * r2;
  const double xd = x * radial + 2.0 * k[2] * x * y + k[3] * (r2 + 2.0 * x * x);
  const double yd = y * radial + k[2] * (r2 + 2.0 * y * y) + 2.0 * k[3] * x * y;
  return {fx * xd + skew * yd + cx, fy * yd + cy};
}

PerformerRenderer::PerformerRenderer(const PerformerModel& model, const StereoCalibration& rig,
                                     const AppearanceOptions& options)
    : m_model(model), m_options(options), m_size(rig.image_size) {
  for (int v = 0; v < 2; ++v) {
    Camera& c = m_views[v].camera;
    const Eigen::Isometry3d X_WC = v == 0 ? rig.X_WCl : rig.X_WCr();
    const Eigen::Isometry3d X_CW = X_WC.inverse();
    c.R_CW = X_CW.linear();
    c.p_CW = X_CW.translation();
    c.eye_W = X_WC.translation();
    const cv::Matx33d& M = v == 0 ? rig.M1 : rig.M2;
    const cv::Mat& D = v == 0 ? rig.D1 : rig.D2;
    c.fx = M(0, 0), c.fy = M(1, 1), c.cx = M(0, 2), c.cy = M(1, 2), c.skew = M(0, 1);
    c.k.fill(0.0);
    for (int i = 0; i < std::min<int>(5, static_cast<int>(D.total())); ++i) c.k[i] = D.at<double>(i);
    m_views[v].labels.create(m_size, CV_8U);
    buildBackground(v, rig);
  }

  std::mt19937_64 rng(mix(options.seed, 0x5EED));
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  double tone = std::clamp(options.skin_tone, 0.0, 1.0);
  if (options.skin_tone_variation) tone = 0.05 + 0.9 * unit(rng);
  const cv::Vec3b skin = lerp(cv::Vec3b(150, 180, 232), cv::Vec3b(55, 80, 128), tone);  // BGR
  m_colour[static_cast<int>(Material::Skin)] = skin;
  m_colour[static_cast<int>(Material::Shirt)] = cv::Vec3b(150, 70, 45);    // blue long-sleeved shirt
  m_colour[static_cast<int>(Material::Trousers)] = cv::Vec3b(60, 52, 50);  // dark grey trousers
  m_colour[static_cast<int>(Material::Shoes)] = cv::Vec3b(25, 25, 30);     // black shoes
  m_colour[static_cast<int>(Material::Hair)] = cv::Vec3b(30, 45, 70);      // dark brown hair
  for (std::size_t s = 0; s < kShapeCount; ++s) {
    const BodyShape& shape = model.shapes[s];
    cv::Vec3b colour = m_colour[static_cast<int>(shape.material)];
    if (shape.material == Material::Skin && options.skin_tone_variation) {
      // Faces are usually a little redder than hands; vary each part slightly.
      const double shift = (unit(rng) - 0.5) * 16.0;
      colour = cv::Vec3b(cv::saturate_cast<uchar>(colour[0] - shift), colour[1],
                         cv::saturate_cast<uchar>(colour[2] + shift));
    }
    m_shape_colour[s] = colour;
  }

  if (options.noise_sigma > 0.0) {
    const cv::Size noise_size(m_size.width + kNoiseMargin, m_size.height + kNoiseMargin);
    cv::Mat noise(noise_size, CV_32FC3);
    cv::RNG cv_rng(mix(options.seed, 0x4015E));
    cv_rng.fill(noise, cv::RNG::NORMAL, cv::Scalar::all(0.0), cv::Scalar::all(options.noise_sigma));
    cv::Mat plus, minus;
    cv::max(noise, 0.0, plus);
    cv::max(-noise, 0.0, minus);
    plus.convertTo(m_noise_plus, CV_8UC3);
    minus.convertTo(m_noise_minus, CV_8UC3);
  }
}

void PerformerRenderer::buildBackground(int v, const StereoCalibration& rig) {
  const Camera& c = m_views[v].camera;
  const cv::Matx33d& M = v == 0 ? rig.M1 : rig.M2;
  const cv::Mat& D = v == 0 ? rig.D1 : rig.D2;
  const int w = m_size.width, h = m_size.height;
  std::vector<cv::Point2f> pixels;
  pixels.reserve(static_cast<std::size_t>(w) * h);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) pixels.emplace_back(static_cast<float>(x), static_cast<float>(y));
  std::vector<cv::Point2f> normalised;
  cv::undistortPoints(pixels, normalised, M, D);
  const Eigen::Matrix3d R_WC = c.R_CW.transpose();

  // The room: floor z = 0, back wall x = -1.5 m behind the subject, side walls y = ±2.5 m; the
  // studio is the same room painted chroma-key green.
  const room::Backdrop backdrop(m_options.chroma_key ? room::kStudio : m_options.room_style, m_options.seed);
  cv::Mat& bg = m_views[v].background;
  bg.create(m_size, CV_8UC3);
  m_views[v].surface.create(m_size, CV_8U);
  for (int y = 0; y < h; ++y) {
    cv::Vec3b* row = bg.ptr<cv::Vec3b>(y);
    unsigned char* surface = m_views[v].surface.ptr<unsigned char>(y);
    for (int x = 0; x < w; ++x) {
      const cv::Point2f& n = normalised[static_cast<std::size_t>(y) * w + x];
      const Eigen::Vector3d d = R_WC * Eigen::Vector3d(n.x, n.y, 1.0);
      room::Surface hit = room::kFloor;
      row[x] = backdrop.shade(c.eye_W, d, hit);
      surface[x] = hit;
    }
  }
}

void PerformerRenderer::render(const PerformerPose& pose, std::int64_t frame_index, cv::Mat& left,
                               cv::Mat& right, std::array<ViewVisibility, 2>& visibility) {
  renderView(0, &pose, frame_index, left, visibility[0]);
  renderView(1, &pose, frame_index, right, visibility[1]);
}

void PerformerRenderer::renderEmpty(std::int64_t frame_index, cv::Mat& left, cv::Mat& right) {
  ViewVisibility unused;
  renderView(0, nullptr, frame_index, left, unused);
  renderView(1, nullptr, frame_index, right, unused);
}

void PerformerRenderer::renderView(int v, const PerformerPose* pose, std::int64_t frame_index, cv::Mat& image,
                                   ViewVisibility& visibility) {
  View& view = m_views[v];
  // Reuse the buffer unless someone else still holds it (frames are read-only once handed on).
  const bool reusable = !image.empty() && image.size() == m_size && image.type() == CV_8UC3 && image.u &&
                        image.u->refcount == 1 && image.isContinuous();
  if (!reusable) image = cv::Mat(m_size, CV_8UC3);
  view.background.copyTo(image);
  std::memset(view.labels.data, 255, view.labels.total());  // setTo(255) allocates a temporary
  visibility = ViewVisibility{};
  if (pose) {
    if (!m_options.chroma_key && m_options.shadows) castShadow(view, *pose, image);
    drawPerformer(view, *pose, image, visibility);
  }
  applySensorEffects(v, frame_index, image);
}

void PerformerRenderer::drawPerformer(View& view, const PerformerPose& pose, cv::Mat& image,
                                      ViewVisibility& visibility) {
  const Camera& cam = view.camera;
  std::array<Eigen::Vector3d, kOutlinePoints> outline;
  std::array<cv::Point2d, kOutlinePoints> pts;
  std::array<cv::Point2d, 2 * kOutlinePoints + 1> hull;
  int drawn = 0;
  for (std::size_t s = 0; s < kShapeCount; ++s) {
    const BodyShape& shape = m_model.shapes[s];
    const Eigen::Isometry3d& X_WB = pose.X_WB[index(shape.bone)];
    ShapeDraw& draw = view.shapes[s];
    draw.count = 0;
    bool ok = shapeOutline(shape, X_WB, cam.eye_W, outline);
    for (int i = 0; i < kOutlinePoints && ok; ++i) pts[i] = cam.project(outline[i], ok);
    if (!ok) continue;
    const int k = convexHull(pts, kOutlinePoints, hull);
    if (k < 3) continue;
    double area = 0.0;
    double x0 = 1e9, y0 = 1e9, x1 = -1e9, y1 = -1e9;
    for (int i = 0; i < k; ++i) {
      const cv::Point2d& a = hull[i];
      const cv::Point2d& b = hull[(i + 1) % k];
      area += a.x * b.y - a.y * b.x;
      x0 = std::min(x0, a.x), y0 = std::min(y0, a.y), x1 = std::max(x1, a.x), y1 = std::max(y1, a.y);
      draw.hull[i] = cv::Point(static_cast<int>(std::lround(a.x * (1 << kShift))),
                               static_cast<int>(std::lround(a.y * (1 << kShift))));
    }
    if (x1 < -1 || y1 < -1 || x0 > m_size.width || y0 > m_size.height) continue;  // wholly out of view
    draw.count = k;
    draw.area = 0.5 * std::abs(area);
    draw.box = cv::Rect(cv::Point(static_cast<int>(std::floor(x0)), static_cast<int>(std::floor(y0))),
                        cv::Point(static_cast<int>(std::ceil(x1)) + 1, static_cast<int>(std::ceil(y1)) + 1)) &
               cv::Rect(0, 0, m_size.width, m_size.height);
    const Eigen::Vector3d mid_W = X_WB * (0.5 * (shape.centre_a_B + shape.centre_b_B));
    draw.depth = (cam.R_CW * mid_W + cam.p_CW).z();
    view.order[drawn++] = static_cast<int>(s);
  }
  // Far to near; ties broken by shape index so the result is deterministic.
  std::sort(view.order.begin(), view.order.begin() + drawn, [&](int a, int b) {
    return view.shapes[a].depth > view.shapes[b].depth ||
           (view.shapes[a].depth == view.shapes[b].depth && a < b);
  });
  for (int i = 0; i < drawn; ++i) {
    const int s = view.order[i];
    const ShapeDraw& draw = view.shapes[s];
    const cv::Vec3b& c = m_shape_colour[s];
    // cv::fillConvexPoly's pixels, without its per-call copy of the points onto the heap.
    fillConvexPolygon(image, draw.hull.data(), draw.count, cv::Scalar(c[0], c[1], c[2]), kShift);
    fillConvexPolygon(view.labels, draw.hull.data(), draw.count, cv::Scalar(s), kShift);
  }

  // Effector visibility from the labels: at least half of the part's outline area still shows.
  const std::array<int, 3> effector_shape = {5, 9, 16};  // head skin, left hand, right hand
  for (int e = 0; e < 3; ++e) {
    const int s = effector_shape[e];
    const ShapeDraw& draw = view.shapes[s];
    int count = 0;
    if (draw.count > 0) {
      for (int y = draw.box.y; y < draw.box.y + draw.box.height; ++y) {
        const uchar* row = view.labels.ptr<uchar>(y);
        for (int x = draw.box.x; x < draw.box.x + draw.box.width; ++x) count += row[x] == s;
      }
    }
    visibility.visible_pixels[e] = count;
    visibility.projected_area_px[e] = draw.count > 0 ? draw.area : 0.0;
    visibility.effector_visible[e] = draw.count > 0 && count >= 4 && count >= 0.5 * draw.area;
  }
}

// Light and sensor effects, all seeded by (seed, frame, view).
void PerformerRenderer::applySensorEffects(int v, std::int64_t frame_index, cv::Mat& image) const {
  double gain = 1.0;
  if (m_options.brightness_variation > 0.0) {
    const double phase = static_cast<double>(mix(m_options.seed, 0xB817) % 1000) * 0.00628;
    gain = 1.0 + m_options.brightness_variation *
                     std::sin(2.0 * M_PI * static_cast<double>(frame_index) / 90.0 + phase);
  }
  if (m_options.light_step_frame >= 0 && frame_index >= m_options.light_step_frame)
    gain *= m_options.light_step_gain;
  if (gain != 1.0) image.convertTo(image, -1, gain, 0.0);
  if (m_options.blur_sigma_px > 0.0) cv::GaussianBlur(image, image, cv::Size(0, 0), m_options.blur_sigma_px);
  if (!m_noise_plus.empty()) {
    const std::uint64_t r = mix(mix(m_options.seed, static_cast<std::uint64_t>(frame_index)), v + 1);
    const int ox = static_cast<int>(r % kNoiseMargin), oy = static_cast<int>((r >> 16) % kNoiseMargin);
    // The same window of both halves: each pixel gets one N(0, sigma^2) sample.
    const cv::Rect window(ox, oy, m_size.width, m_size.height);
    cv::add(image, m_noise_plus(window), image);
    cv::subtract(image, m_noise_minus(window), image);
  }
}

}  // namespace reachlab::pipeline
