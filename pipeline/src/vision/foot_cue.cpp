#include "reachlab/pipeline/vision/foot_cue.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "reachlab/ik/support.h"
#include "vision_internal.h"

namespace reachlab::pipeline {
namespace {

// Rows within this many pixels of the lowest one belong to the toe's edge (its x is their mean).
constexpr int kEdgeRows = 2;
// How far above its last place a foot is searched (a knee lifted for a step), metres.
constexpr double kSearchUp = 0.35;
// The narrowest half window, metres: half a shoe's width, even when the feet stand together.
constexpr double kMinHalfWidth = 0.05;
// A toe farther than this from where the foot was cannot be the same foot (metres per frame).
constexpr double kMaxJump = 0.25;
// Toes closer than this give no heading (metres).
constexpr double kMinToeSeparation = 0.08;

// The horizontal forward of a subject whose left foot lies `across` (right to left) from the
// right one; non-finite when the feet are too close for a heading.
Eigen::Vector3d forwardAcross(Eigen::Vector3d across) {
  across.z() = 0.0;
  if (!(across.allFinite() && across.norm() > kMinToeSeparation))
    return Eigen::Vector3d::Constant(std::numeric_limits<double>::quiet_NaN());
  return Eigen::Vector3d(across.y(), -across.x(), 0.0).normalized();
}

// The horizontal left of a subject facing `forward`.
Eigen::Vector3d leftOf(const Eigen::Vector3d& forward) {
  return {-forward.y(), forward.x(), 0.0};
}

// The skin blob whose box holds pixel (x, y), or nullptr.
const SkinBlob* blobAt(const std::vector<SkinBlob>& blobs, int x, int y) {
  for (const SkinBlob& b : blobs)
    if (b.bbox.contains(cv::Point(x, y))) return &b;
  return nullptr;
}

// The lowest subject pixel of column x at or above row `from` and not below `top`, skipping
// skin blobs; -1 when none.
int lowestInColumn(const cv::Mat& mask, const std::vector<SkinBlob>& blobs, int x, int from, int top) {
  for (int y = from; y >= top; --y) {
    if (mask.ptr<unsigned char>(y)[x] == 0) continue;
    const SkinBlob* blob = blobAt(blobs, x, y);
    if (!blob) return y;
    y = blob->bbox.y;  // continue above the blob
  }
  return -1;
}

struct ToeSearch {
  bool found = false;
  cv::Point2d px;
};

// The toe's front edge in one view: the lowest subject pixels within columns [x0, x1] and rows
// [top, image bottom]. A foot cut by the image's bottom edge has no edge to find.
ToeSearch findToe(const cv::Mat& mask, const std::vector<SkinBlob>& blobs, int x0, int x1, int top) {
  ToeSearch out;
  const int bottom = mask.rows - 1;
  int lowest = -1;
  for (int x = x0; x <= x1; ++x) lowest = std::max(lowest, lowestInColumn(mask, blobs, x, bottom, top));
  if (lowest < 0 || lowest >= bottom) return out;
  double sum = 0.0;
  int count = 0;
  for (int x = x0; x <= x1; ++x) {
    const int y = lowestInColumn(mask, blobs, x, lowest, std::max(top, lowest - kEdgeRows));
    if (y >= lowest - kEdgeRows) sum += x, ++count;
  }
  if (count == 0) return out;
  out.found = true;
  out.px = cv::Point2d(sum / count, lowest + 0.5);
  return out;
}

}  // namespace

void FootCue::reset() {
  m_result = {};
  m_tracking = {false, false};
  m_frames_unseen = {0, 0};
  m_offset_learned = {false, false};
  m_have_forward = false;
  m_was_planted = {false, false};
  m_heels_up = false;
}

double FootCue::headAboveFlatStance(const ik::Skeleton& skeleton,
                                    const std::optional<Eigen::Vector3d>& head_W) const {
  if (!head_W) return 0.0;
  // The legs' slack: how much higher each hip would stand with its leg straight over the
  // clicked ankle; the stance can rise by the smaller (both legs carry it).
  double slack = std::numeric_limits<double>::infinity();
  for (int s = 0; s < 2; ++s) {
    const ik::Side side = static_cast<ik::Side>(s);
    const Eigen::Vector3d d = skeleton.rest(ik::hipOf(side)) - skeleton.rest(ik::ankleOf(side));
    const double leg = skeleton.thigh_length[s] + skeleton.shank_length[s];
    const double across = d.head<2>().squaredNorm();
    slack = std::min(slack, leg * leg > across ? std::sqrt(leg * leg - across) - d.z() : 0.0);
  }
  return head_W->z() - (skeleton.rest(ik::Joint::Head).z() + std::max(0.0, slack));
}

bool FootCue::measureToe(int s, const std::array<const cv::Mat*, 2>& silhouettes,
                         const std::array<const std::vector<SkinBlob>*, 2>& blobs,
                         const StereoCalibration& calibration,
                         const std::array<Eigen::Vector3d, 2>& expected) {
  const Eigen::Vector3d lateral = leftOf(m_forward);
  FootCueResult& r = m_result[s];
  r.seen = {false, false};
  for (int v = 0; v < 2; ++v) {
    const cv::Mat& mask = *silhouettes[v];
    if (mask.empty() || !expected[s].allFinite()) continue;
    const cv::Point2d p = detail::project(calibration, v, expected[s]);
    const cv::Point2d q = detail::project(calibration, v, expected[s] + 0.1 * lateral);
    const cv::Point2d other = detail::project(calibration, v, expected[1 - s]);
    if (!detail::finite(p) || !detail::finite(q)) continue;
    const double px_per_m = 10.0 * cv::norm(q - p);
    double half = m_settings.search_half_width_m * px_per_m;
    if (detail::finite(other)) half = std::min(half, 0.5 * std::abs(other.x - p.x));
    half = std::max(half, kMinHalfWidth * px_per_m);
    const int x0 = std::max(0, static_cast<int>(std::floor(p.x - half)));
    const int x1 = std::min(mask.cols - 1, static_cast<int>(std::ceil(p.x + half)));
    const int top = std::clamp(static_cast<int>(p.y - kSearchUp * px_per_m), 0, mask.rows - 1);
    if (x0 > x1) continue;
    const ToeSearch toe = findToe(mask, *blobs[v], x0, x1, top);
    r.seen[v] = toe.found;
    r.toe_px[v] = toe.px;
  }
  if (!(r.seen[0] && r.seen[1])) return false;
  const Triangulation t = triangulate(calibration, r.toe_px[0], r.toe_px[1]);
  if (!(t.valid && t.ray_gap < m_settings.max_ray_gap_m &&
        (t.p_W - expected[s]).head<2>().norm() < kMaxJump + m_settings.search_half_width_m))
    return false;
  r.toe_W = t.p_W;
  r.planted = t.p_W.z() < m_settings.planted_height_m;
  if (!r.planted) return true;
  // On the floor the toe's depth comes from where each view's ray meets it: the image rows
  // resolve depth about twice as finely as the disparity does (measured: a 1.5 px change of one
  // view's column moved the triangulated toe 5 cm).
  Eigen::Vector3d on_floor = Eigen::Vector3d::Zero();
  for (int v = 0; v < 2; ++v) {
    const ViewingRay ray = viewingRay(calibration, v, r.toe_px[v]);
    if (!(ray.direction_W.z() < -1e-6)) return true;
    on_floor += ray.origin_W - (ray.origin_W.z() / ray.direction_W.z()) * ray.direction_W;
  }
  r.toe_W = 0.5 * on_floor;
  return true;
}

void FootCue::process(const std::array<const cv::Mat*, 2>& silhouettes,
                      const std::array<const std::vector<SkinBlob>*, 2>& blobs,
                      const StereoCalibration& calibration, const ik::Skeleton& skeleton,
                      const std::array<Eigen::Vector3d, 2>& prior_ankles_W,
                      const std::optional<Eigen::Vector3d>& head_W) {
  // The feet's forward: across the line from the right toe to the left one (the shoulders turn
  // with the work while the feet stay: a 40 degree chest turn moved both ankle goals 10 cm
  // sideways), at first across the clicked ankles.
  if (!m_have_forward) {
    const Eigen::Vector3d clicked =
        forwardAcross(skeleton.rest(ik::Joint::AnkleLeft) - skeleton.rest(ik::Joint::AnkleRight));
    m_forward = clicked.allFinite() ? clicked : Eigen::Vector3d::UnitX();  // feet clicked together
  }
  const double toe_ahead = m_settings.toe_to_ankle * skeleton.subject_height;
  const Eigen::Vector2d anthropometric(-toe_ahead, 0.0);
  auto ankleFromToe = [&](int s, const Eigen::Vector3d& forward) {
    const Eigen::Vector2d& o = m_offset_learned[s] ? m_ankle_from_toe[s] : anthropometric;
    return Eigen::Vector3d(o.x() * forward + o.y() * leftOf(forward));
  };
  // Where each toe is looked for: ahead of the ankle it had, on the floor.
  std::array<Eigen::Vector3d, 2> expected;
  for (int s = 0; s < 2; ++s) {
    const Eigen::Vector3d ankle = m_tracking[s] ? m_flat_ankle_W[s] : prior_ankles_W[s];
    expected[s] = ankle - ankleFromToe(s, m_forward);
    expected[s].z() = m_tracking[s] ? std::max(0.0, m_result[s].toe_W.z()) : 0.0;
  }
  std::array<bool, 2> measured{};
  for (int s = 0; s < 2; ++s) measured[s] = measureToe(s, silhouettes, blobs, calibration, expected);
  // The heading of this frame's toes: the offsets below turn with it, the same line they were
  // learned across (across the clicked ankles instead, the two toes' lines differed by 9 degrees
  // on forward-reach: 3 cm of ankle error from the start).
  if (measured[0] && measured[1]) {
    const Eigen::Vector3d forward = forwardAcross(m_result[0].toe_W - m_result[1].toe_W);
    if (forward.allFinite()) m_forward = forward, m_have_forward = true;
  }
  for (int s = 0; s < 2; ++s) {
    FootCueResult& r = m_result[s];
    const Eigen::Vector3d clicked = skeleton.rest(ik::ankleOf(static_cast<ik::Side>(s)));
    if (measured[s]) {
      if (!m_offset_learned[s] && m_have_forward && r.planted) {
        const Eigen::Vector3d d = clicked - r.toe_W;
        const Eigen::Vector2d o(d.dot(m_forward), d.dot(leftOf(m_forward)));
        // A toe far from where the clicks expect it: the subject has moved since; the
        // anthropometric offset is kept for good.
        m_ankle_from_toe[s] =
            (o - anthropometric).norm() < m_settings.search_half_width_m ? o : anthropometric;
        m_offset_learned[s] = true;
      }
      Eigen::Vector3d ankle = r.toe_W + ankleFromToe(s, m_forward);
      ankle.z() = (r.planted ? 0.0 : r.toe_W.z()) + clicked.z();
      // A planted foot stays where it was put until the cue sees it elsewhere by more than the
      // step dead band: the legged body's legs are near full extension, and millimetres of
      // toe jitter turned into centimetres of pelvis (squat-pick: pelvis 42 -> 65 mm).
      Eigen::Vector3d& flat = m_flat_ankle_W[s];
      const bool stays = m_tracking[s] && r.planted && m_was_planted[s] &&
                         (ankle - flat).head<2>().norm() < m_settings.step_dead_band_m;
      if (!stays)
        flat = m_tracking[s] ? Eigen::Vector3d(flat + m_settings.smoothing * (ankle - flat)) : ankle;
      if (r.planted) flat.z() = ankle.z();  // on the floor: no smoothed height left from a lift
      m_was_planted[s] = r.planted;
      m_tracking[s] = true;
      m_frames_unseen[s] = 0;
      r.found = true;
    } else if (m_tracking[s] && ++m_frames_unseen[s] <= m_settings.hold_frames) {
      r.found = true;  // held where it was: a foot hidden for a moment has not moved far
    } else {
      m_tracking[s] = false;
      r.found = false;
    }
  }
  raiseHeels(skeleton, head_W);
}

void FootCue::raiseHeels(const ik::Skeleton& skeleton, const std::optional<Eigen::Vector3d>& head_W) {
  // Up while the head stands the threshold above the flat-footed ceiling, down again below half
  // of it (head noise of a few millimetres must not flicker the support between the whole feet
  // and the forefeet).
  const double above = headAboveFlatStance(skeleton, head_W);
  const double threshold = m_settings.heel_rise_threshold_m;
  m_heels_up = threshold > 0.0 && above > (m_heels_up ? 0.5 * threshold : threshold);
  for (int s = 0; s < 2; ++s) {
    FootCueResult& r = m_result[s];
    r.ankle_W = m_flat_ankle_W[s];
    r.heel_lift = 0.0;
    // Only a foot on the floor stands on its ball; the excess is the ankle's rise.
    if (!(r.found && r.planted && m_heels_up)) continue;
    const double ankle_height = skeleton.rest(ik::ankleOf(static_cast<ik::Side>(s))).z();
    r.heel_lift = ik::heelLiftForRise(above, skeleton.subject_height, ankle_height);
    r.ankle_W =
        ik::raisedAnkle(m_flat_ankle_W[s], m_forward, r.heel_lift, skeleton.subject_height, ankle_height);
  }
}

void cueFeet(FootCue& cue, const std::array<const cv::Mat*, 2>& silhouettes,
             const std::array<const std::vector<SkinBlob>*, 2>& blobs, const StereoCalibration& calibration,
             const ik::Skeleton& skeleton, const std::array<Eigen::Vector3d, 2>& prior_ankles_W,
             VisionResult& out, ik::EffectorGoals& goals) {
  cue.process(silhouettes, blobs, calibration, skeleton, prior_ankles_W, goals.head_W);
  for (int s = 0; s < 2; ++s) {
    const FootCueResult& r = cue.result(s);
    for (int v = 0; v < 2; ++v) {
      out.views[v].toe_found[s] = r.seen[v];
      out.views[v].toe_px[s] = r.toe_px[v];
    }
    if (r.found)
      (s == 0 ? goals.foot_left : goals.foot_right) =
          ik::FootGoal{r.ankle_W, r.planted, std::nullopt, r.heel_lift};
  }
}

}  // namespace reachlab::pipeline
