#include "reachlab/pipeline/vision/hip_band_cue.h"

#include <algorithm>
#include <cmath>

#include "vision_internal.h"

namespace reachlab::pipeline {
namespace {

// How far from the projected pelvis centre a row's subject run is looked for, pixels (the last
// posture's hips lag the body by a frame).
constexpr int kSeedSearchPx = 8;
// Before the hip width is learned, a row counts only within this range of the stature
// (bitrochanteric breadth 0.18-0.21 H for adults; wider is an arm against the hips).
constexpr double kMinHipShare = 0.14, kMaxHipShare = 0.24;
// Two sides' rays must pass this close (metres): farther, the rows are not views of one edge.
constexpr double kMaxRayGap = 0.03;

// The median of the first n values (partially reordered).
double median(double* values, int n) {
  std::nth_element(values, values + n / 2, values + n);
  const double upper = values[n / 2];
  if (n % 2 == 1) return upper;
  return 0.5 * (upper + *std::max_element(values, values + n / 2));
}

// The run of subject pixels of row y about column x (searched within kSeedSearchPx): its first
// and last column, or false when the row holds none there.
bool runAbout(const cv::Mat& mask, int y, double x, int& first, int& last) {
  if (y < 0 || y >= mask.rows || !std::isfinite(x)) return false;
  const unsigned char* row = mask.ptr<unsigned char>(y);
  const int x0 = static_cast<int>(std::lround(x));
  int seed = -1;
  for (int d = 0; d <= kSeedSearchPx && seed < 0; ++d)
    for (int c : {x0 - d, x0 + d})
      if (c >= 0 && c < mask.cols && row[c] != 0) {
        seed = c;
        break;
      }
  if (seed < 0) return false;
  first = last = seed;
  while (first > 0 && row[first - 1] != 0) --first;
  while (last < mask.cols - 1 && row[last + 1] != 0) ++last;
  return true;
}

}  // namespace

bool HipBandCue::armNear(int view, double x, int y) const {
  const double r = m_arm_radius_px[view];
  for (int side = 0; side < 2; ++side) {
    if (!m_arm_seen[view][side]) continue;
    for (const cv::Point2d& p : m_arm_px[view][side])
      if (std::fabs(p.y - y) <= r && std::fabs(p.x - x) <= r) return true;
  }
  return false;
}

void HipBandCue::reset() {
  m_result = HipBandResult{};
  m_width = 0.0;
  m_learned_count = 0;
  m_frames_unseen = 0;
}

const HipBandResult& HipBandCue::process(const std::array<const cv::Mat*, 2>& silhouettes,
                                         const StereoCalibration& calibration,
                                         const std::array<Eigen::Vector3d, 2>& hips_W,
                                         const std::array<HipBandArm, 2>& arms, double subject_height) {
  m_result.rows = 0;
  // Not measured this frame: a pelvis found lately is held, then the goal goes.
  const auto unseen = [&]() -> const HipBandResult& {
    m_result.found = m_result.found && ++m_frames_unseen <= m_settings.hold_frames;
    m_result.held = m_result.found;
    return m_result;
  };
  for (const cv::Mat* m : silhouettes)
    if (!m || m->empty() || m->type() != CV_8UC1) return unseen();
  const Eigen::Vector3d centre = 0.5 * (hips_W[0] + hips_W[1]);
  if (!centre.allFinite() || !(subject_height > 0.0)) return unseen();

  // The arms in both views, sampled evenly along shoulder → elbow → wrist → hand.
  for (int v = 0; v < 2; ++v) {
    const cv::Point2d c = detail::project(calibration, v, centre);
    const cv::Point2d e =
        detail::project(calibration, v, centre + Eigen::Vector3d(0.0, 0.0, m_settings.arm_clearance_m));
    m_arm_radius_px[v] = detail::finite(c) && detail::finite(e) ? std::hypot(c.x - e.x, c.y - e.y) : 0.0;
    for (int side = 0; side < 2; ++side) {
      const HipBandArm& arm = arms[side];
      bool seen = arm.known && m_settings.arm_clearance_m > 0.0;
      for (int k = 0; k < kArmSamples && seen; ++k) {
        const double t = 3.0 * k / (kArmSamples - 1);
        const int segment = std::min(2, static_cast<int>(t));
        const Eigen::Vector3d p =
            arm.joint_W[segment] + (t - segment) * (arm.joint_W[segment + 1] - arm.joint_W[segment]);
        m_arm_px[v][side][k] = detail::project(calibration, v, p);
        seen = p.allFinite() && detail::finite(m_arm_px[v][side][k]);
      }
      m_arm_seen[v][side] = seen;
    }
  }

  const int rows = std::clamp(m_settings.rows, 1, kMaxHipBandRows);
  const double band = m_settings.band_height * subject_height;
  const bool learning = !(m_width > 0.0);
  int n = 0;
  for (int k = 0; k < rows; ++k) {
    const Eigen::Vector3d at =
        centre + Eigen::Vector3d(0.0, 0.0, rows > 1 ? band * k / (rows - 1) : 0.5 * band);
    std::array<std::array<cv::Point2d, 2>, 2> px;
    bool seen = true;
    for (int v = 0; v < 2 && seen; ++v) {
      const cv::Point2d c = detail::project(calibration, v, at);
      const int y = static_cast<int>(std::lround(c.y));
      int first = 0, last = 0;
      seen = detail::finite(c) && runAbout(*silhouettes[v], y, c.x, first, last);
      // The edges lie between a subject pixel and the background next to it.
      px[v] = {cv::Point2d(first - 0.5, y), cv::Point2d(last + 0.5, y)};
      seen = seen && !armNear(v, px[v][0].x, y) && !armNear(v, px[v][1].x, y);
    }
    if (!seen) continue;
    const Triangulation left = triangulate(calibration, px[0][0], px[1][0]);
    const Triangulation right = triangulate(calibration, px[0][1], px[1][1]);
    if (!left.valid || !right.valid || left.ray_gap > kMaxRayGap || right.ray_gap > kMaxRayGap) continue;
    const double width = (left.p_W - right.p_W).head<2>().norm();
    const bool fits = learning
                          ? width >= kMinHipShare * subject_height && width <= kMaxHipShare * subject_height
                          : std::fabs(width - m_width) <= m_settings.width_tolerance * m_width;
    if (!fits) continue;
    m_depth[n] = 0.5 * (left.p_W.x() + right.p_W.x());
    m_lateral[n] = 0.5 * (left.p_W.y() + right.p_W.y());
    m_row_width[n] = width;
    m_row_px[n] = px;
    ++n;
  }
  const int needed = std::min(std::max(m_settings.min_rows, 1), rows);
  if (n < needed) return unseen();
  m_result.edge_px = m_row_px[n / 2];
  m_result.rows = n;
  m_result.width_m = median(m_row_width.data(), n);
  if (learning) {
    // The subject stands as clicked: these frames' widths are the hips'. No goal until learned.
    if (m_learned_count < static_cast<int>(m_learned.size())) m_learned[m_learned_count++] = m_result.width_m;
    if (m_learned_count >= std::max(1, m_settings.learn_frames))
      m_width = median(m_learned.data(), m_learned_count);
    return m_result;
  }
  m_result.found = true;
  m_result.held = false;
  m_frames_unseen = 0;
  // The mean, not the median: a vertical edge crosses a pixel column only every few centimetres
  // of depth, and the rows' edges, each quantised differently, average to a finer depth.
  double depth = 0.0, lateral = 0.0;
  for (int k = 0; k < n; ++k) depth += m_depth[k], lateral += m_lateral[k];
  m_result.p_W = Eigen::Vector3d(depth / n, lateral / n, centre.z() + 0.5 * band);
  return m_result;
}

}  // namespace reachlab::pipeline
