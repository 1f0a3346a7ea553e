#include "reachlab/pipeline/vision.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace reachlab::pipeline {
namespace {

constexpr double kNominalDt = 1.0 / 30.0;
constexpr double kHandBelowWrist = 0.08;  // hand centre below the wrist at rest, metres
constexpr double kPredictedVelocityDamping = 0.85;

bool finite(const cv::Point2d& p) {
  return std::isfinite(p.x) && std::isfinite(p.y);
}

// Where the ray from the ellipse centre along `u` (unit, image plane) leaves the ellipse.
cv::Point2d ellipseExit(const cv::RotatedRect& ellipse, const cv::Point2d& u) {
  const double a = std::max(0.5, 0.5 * ellipse.size.width), b = std::max(0.5, 0.5 * ellipse.size.height);
  const double th = ellipse.angle * 3.14159265358979323846 / 180.0;
  const double c = std::cos(th), s = std::sin(th);
  const double ux = c * u.x + s * u.y, uy = -s * u.x + c * u.y;  // in the ellipse's axes
  const double t = 1.0 / std::sqrt((ux / a) * (ux / a) + (uy / b) * (uy / b));
  return cv::Point2d(ellipse.center.x + t * u.x, ellipse.center.y + t * u.y);
}

}  // namespace

Vision::Vision(const StereoCalibration& calibration, const ik::Skeleton& skeleton,
               const PipelineSettings& settings)
    : m_calib(calibration), m_skeleton(skeleton) {
  for (auto& b : m_blobs) b.reserve(16);
  m_candidates.reserve(16 * 16);
  applySettings(settings);
  reset();
}

void Vision::applySettings(const PipelineSettings& settings) {
  validateSettings(settings);
  m_settings = settings;
  m_classifier.configure(settings.segmentation, settings.skin);
  for (auto& s : m_segmenters) s.configure(settings);
  for (auto& t : m_tracks)
    t.kalman.configure(settings.tracking3d.process_noise_accel, settings.tracking3d.measurement_noise_m);
}

void Vision::setElbows(const std::array<Eigen::Vector3d, 2>& elbow_W) {
  for (int s = 0; s < 2; ++s)
    if (elbow_W[s].allFinite()) m_elbow_W[s] = elbow_W[s];
  m_elbow_from_ik = true;
}

void Vision::reset() {
  for (auto& t : m_tracks) {
    const EffectorKalman kalman = t.kalman;
    t = Track{};
    t.kalman = kalman;
    t.kalman.initialise(Eigen::Vector3d::Zero());
    t.active = false;
  }
  m_elbow_W[0] = m_skeleton.rest(ik::Joint::ElbowLeft);
  m_elbow_W[1] = m_skeleton.rest(ik::Joint::ElbowRight);
  m_wrist_offset_valid = {false, false};
  m_edge_distance = {0.0, 0.0};
  m_elbow_from_ik = false;
  for (auto& s : m_segmenters) s.reset();
  m_have_time = false;
}

ModelFitResult Vision::trainSkin(const cv::Mat& bgr, const cv::Mat& selection) {
  PipelineSettings s = m_settings;
  ModelFitResult r = trainSkinModel(bgr, selection, s.skin);
  if (r.ok) applySettings(s);
  return r;
}

ModelFitResult Vision::learnChromaKey(const std::vector<cv::Mat>& frames) {
  PipelineSettings s = m_settings;
  ModelFitResult r = pipeline::learnChromaKey(frames, s.segmentation);
  if (r.ok) applySettings(s);
  return r;
}

Eigen::Vector3d Vision::restPosition(Effector e) const {
  switch (e) {
    case Effector::Head:
      return m_skeleton.rest(ik::Joint::Head);
    case Effector::HandLeft:
      return m_skeleton.rest(ik::Joint::WristLeft) - Eigen::Vector3d(0, 0, kHandBelowWrist);
    case Effector::HandRight:
      return m_skeleton.rest(ik::Joint::WristRight) - Eigen::Vector3d(0, 0, kHandBelowWrist);
  }
  return Eigen::Vector3d::Zero();
}

cv::Point2d Vision::project(int view, const Eigen::Vector3d& p_W) const {
  return view == 0 ? projectLeft(m_calib, p_W) : projectRight(m_calib, p_W);
}

// Every left/right blob pairing whose viewing rays meet closely enough.
void Vision::buildCandidates() {
  m_candidates.clear();
  for (int i = 0; i < static_cast<int>(m_blobs[0].size()); ++i)
    for (int j = 0; j < static_cast<int>(m_blobs[1].size()); ++j) {
      const Triangulation t = triangulate(m_calib, m_blobs[0][i].centroid, m_blobs[1][j].centroid);
      if (t.valid && t.ray_gap <= m_settings.tracking3d.max_ray_gap_m) m_candidates.push_back({t.p_W, i, j});
    }
}

// Per active effector, the pairing nearest its Kalman prediction (Mahalanobis gate), with a
// penalty for pairings whose blobs the 2D labelling gave to another effector; resolved
// greedily by cost so that no blob feeds two effectors.
void Vision::associate(std::array<Labelling2D, 2>& labels) {
  struct Option {
    double cost;
    int effector, candidate;
  };
  constexpr std::size_t kMaxOptions = kEffectorCount * 16 * 16;
  std::array<Option, kMaxOptions> options;
  std::size_t count = 0;
  const double gate2 = m_settings.tracking3d.gate_mahalanobis * m_settings.tracking3d.gate_mahalanobis;
  for (std::size_t e = 0; e < kEffectorCount; ++e) {
    Track& t = m_tracks[e];
    t.measured_left = t.measured_right = t.measured_candidate = -1;
    if (!t.active || labels[0].merged[e] || labels[1].merged[e]) continue;
    const unsigned bit = 1u << e;
    for (std::size_t c = 0; c < m_candidates.size() && count < kMaxOptions; ++c) {
      const Candidate& cand = m_candidates[c];
      const double m2 = t.kalman.mahalanobis2(cand.p_W);
      if (m2 > gate2) continue;
      double penalty = 0.0;
      const unsigned ll = m_blobs[0][cand.left].labels, rl = m_blobs[1][cand.right].labels;
      penalty += (ll & bit) ? 0.0 : (ll == 0 ? 0.5 : 3.0);
      penalty += (rl & bit) ? 0.0 : (rl == 0 ? 0.5 : 3.0);
      options[count++] = {m2 / gate2 + penalty, static_cast<int>(e), static_cast<int>(c)};
    }
  }
  std::sort(options.begin(), options.begin() + static_cast<std::ptrdiff_t>(count),
            [](const Option& a, const Option& b) { return a.cost < b.cost; });
  std::array<bool, 16> used_left{}, used_right{};
  for (std::size_t k = 0; k < count; ++k) {
    Track& t = m_tracks[static_cast<std::size_t>(options[k].effector)];
    const Candidate& cand = m_candidates[static_cast<std::size_t>(options[k].candidate)];
    if (t.measured_left >= 0 || used_left[cand.left] || used_right[cand.right]) continue;
    t.measured_left = cand.left;
    t.measured_right = cand.right;
    t.measured_candidate = options[k].candidate;
    used_left[cand.left] = used_right[cand.right] = true;
  }
}

// Effectors not tracked are looked for among the pairings no tracked effector uses: the
// nearest to where the effector was last seen (or to its calibration position).
void Vision::acquire() {
  std::array<bool, 16> used_left{}, used_right{};
  for (const Track& t : m_tracks)
    if (t.active) {
      if (t.measured_left >= 0) used_left[t.measured_left] = true;
      if (t.measured_right >= 0) used_right[t.measured_right] = true;
    }
  const double radius = m_settings.tracking3d.reacquire_radius_m;
  for (std::size_t e = 0; e < kEffectorCount; ++e) {
    Track& t = m_tracks[e];
    if (t.active) continue;
    const Eigen::Vector3d prior = t.ever_seen ? t.last_W : restPosition(static_cast<Effector>(e));
    const double limit = t.ever_seen ? radius : 2.0 * radius;
    const Track& head = m_tracks[index(Effector::Head)];
    int best = -1;
    double best_d = limit;
    for (std::size_t c = 0; c < m_candidates.size(); ++c) {
      const Candidate& cand = m_candidates[c];
      if (used_left[cand.left] || used_right[cand.right]) continue;
      // A returning hand must come back on its own side of the head (world y: subject's left).
      if (e != index(Effector::Head) && head.active) {
        const double side = cand.p_W.y() - head.kalman.position().y();
        if ((e == index(Effector::HandLeft) && side < -0.05) ||
            (e == index(Effector::HandRight) && side > 0.05))
          continue;
      }
      const double d = (cand.p_W - prior).norm();
      if (d < best_d) {
        best_d = d;
        best = static_cast<int>(c);
      }
    }
    if (best < 0) continue;
    const Candidate& cand = m_candidates[static_cast<std::size_t>(best)];
    t.kalman.initialise(cand.p_W);
    t.active = true;
    t.ever_seen = true;
    t.unmeasured = 0;
    t.state = TrackState::Tracked;
    t.measured_left = cand.left;
    t.measured_right = cand.right;
    t.measured_candidate = best;
    used_left[cand.left] = used_right[cand.right] = true;
  }
}

// How many probe pixels just beyond `end` (along `axis`, across the blob's width) are
// silhouette but not skin, i.e. sleeve: the wrist end of a hand continues into the sleeve.
int Vision::sleeveScore(int view, const SkinBlob& blob, const cv::Point2d& axis, double sign) const {
  const cv::Mat& silhouette = m_segmenters[view].silhouette();
  const cv::Mat& skin = m_segmenters[view].skin();
  const cv::Rect box = m_segmenters[view].silhouetteBox();
  const double a = 0.5 * blob.ellipse.size.width, b = 0.5 * blob.ellipse.size.height;
  const cv::Point2d c(blob.ellipse.center.x, blob.ellipse.center.y);
  const cv::Point2d across(-axis.y, axis.x);
  int score = 0;
  for (double reach : {1.15, 1.35, 1.6})
    for (double side : {-0.5, 0.0, 0.5}) {
      const cv::Point2d p = c + sign * (a * reach + 2.0) * axis + side * b * across;
      const cv::Point q(cvRound(p.x), cvRound(p.y));
      if (!box.contains(q)) continue;
      if (silhouette.at<unsigned char>(q) && !skin.at<unsigned char>(q)) ++score;
    }
  return score;
}

void Vision::locateWrists(VisionResult& out) {
  constexpr double kMaxEdgeDistance = 0.15;  // hand centre to skin edge, metres: beyond is a mismatch
  constexpr double kWellShaped = 1.6;        // elongation at which the edge distance is trusted
  const double kMaxAxisDisagreement = std::cos(40.0 * 3.14159265358979323846 / 180.0);
  for (int s = 0; s < 2; ++s) {
    const std::size_t e = s == 0 ? index(Effector::HandLeft) : index(Effector::HandRight);
    const Track& t = m_tracks[e];
    out.wrist_found[s] = false;
    for (auto& v : out.views) v.wrist_found[s] = false;
    if (!t.active) continue;
    std::array<cv::Point2d, 2> wrist_px;
    bool measured = t.state == TrackState::Tracked && t.measured_left >= 0 && t.measured_right >= 0;
    bool well_shaped = true;
    const Eigen::Vector3d hand_W =
        measured ? m_candidates[static_cast<std::size_t>(t.measured_candidate)].p_W : t.kalman.position();
    // Where the wrist is expected: last frame's wrist moved with the hand (the offset changes
    // slowly), else the elbow hint, which is stale until IK feeds it back.
    // With IK in the loop its elbow is the reference (paper §4); without, the last wrist.
    const Eigen::Vector3d reference_W = m_elbow_from_ik || !m_wrist_offset_valid[s]
                                            ? m_elbow_W[s]
                                            : Eigen::Vector3d(hand_W + m_wrist_offset_W[s]);
    for (int v = 0; v < 2 && measured; ++v) {
      const SkinBlob& blob =
          m_blobs[v][static_cast<std::size_t>(v == 0 ? t.measured_left : t.measured_right)];
      out.views[v].elbow_px[s] = project(v, m_elbow_W[s]);
      const cv::Point2d reference = project(v, reference_W);
      const cv::Point2d c(blob.ellipse.center.x, blob.ellipse.center.y);
      cv::Point2d u = reference - c;
      const double len = cv::norm(u);
      const bool reference_usable = finite(reference) && len > 1e-6;
      if (reference_usable) u *= 1.0 / len;
      const double major = blob.ellipse.size.width, minor = std::max(1e-3f, blob.ellipse.size.height);
      if (major / minor < kWellShaped) well_shaped = false;
      if (m_settings.wrists.use_major_axis && major / minor >= m_settings.wrists.min_elongation) {
        const double th = blob.ellipse.angle * 3.14159265358979323846 / 180.0;
        cv::Point2d axis(std::cos(th), std::sin(th));
        // The sleeve decides when it is clear (not when the hand lies over the shirt).
        const int plus = sleeveScore(v, blob, axis, 1.0), minus = sleeveScore(v, blob, axis, -1.0);
        if (std::abs(plus - minus) >= 4 && !m_elbow_from_ik) {
          if (minus > plus) axis = -axis;
        } else if (reference_usable) {
          if (axis.dot(u) < 0.0) axis = -axis;
        } else {
          measured = false;
          break;
        }
        u = axis;
      } else if (!reference_usable) {
        measured = false;
        break;
      }
      wrist_px[v] = ellipseExit(blob.ellipse, u);
      out.views[v].wrist_px[s] = wrist_px[v];
      out.views[v].wrist_found[s] = true;
    }
    if (measured) {
      const Triangulation tri = triangulate(m_calib, wrist_px[0], wrist_px[1]);
      const Eigen::Vector3d edge_offset = tri.p_W - hand_W;
      const double n = edge_offset.norm();
      if (tri.valid && tri.ray_gap <= 2.0 * m_settings.tracking3d.max_ray_gap_m && n > 1e-3 &&
          n < kMaxEdgeDistance) {
        // The edge distance is a constant of the hand: learn it from well-shaped views and
        // use it when foreshortening shortens the ellipses.
        if (well_shaped)
          m_edge_distance[s] = m_edge_distance[s] > 0.0 ? 0.9 * m_edge_distance[s] + 0.1 * n : n;
        const double length =
            (m_edge_distance[s] > 0.0 ? m_edge_distance[s] : n) + m_settings.wrists.joint_inset_m;
        // The wrist moves rigidly with the hand: keep the offset and apply it to the filtered
        // hand, so the wrist shares the filter's smoothing.
        m_wrist_offset_W[s] = edge_offset * (length / n);
        m_wrist_offset_valid[s] = true;
      }
    }
    // With an IK elbow, a wrist off the forearm line (the ellipse axis of a foreshortened or
    // rotated hand) is replaced by the point on the line elbow-hand (paper §4, in 3D).
    if (m_elbow_from_ik && m_edge_distance[s] > 0.0) {
      const Eigen::Vector3d to_elbow = m_elbow_W[s] - hand_W;
      const double d = to_elbow.norm();
      if (d > 1e-3) {
        const Eigen::Vector3d dir = to_elbow / d;
        const double length = std::min(d, m_edge_distance[s] + m_settings.wrists.joint_inset_m);
        if (!m_wrist_offset_valid[s] || m_wrist_offset_W[s].normalized().dot(dir) < kMaxAxisDisagreement) {
          m_wrist_offset_W[s] = dir * length;
          m_wrist_offset_valid[s] = true;
        }
      }
    }
    if (!m_wrist_offset_valid[s]) continue;
    out.wrist_W[s] = t.kalman.position() + m_wrist_offset_W[s];
    out.wrist_found[s] = true;
    out.wrist_px_reprojected[s] = {project(0, out.wrist_W[s]), project(1, out.wrist_W[s])};
  }
}

void Vision::process(const StereoFrame& frame, VisionResult& out, ik::EffectorGoals& goals,
                     bool publish_images) {
  goals = ik::EffectorGoals{};
  out.valid = true;
  out.chroma_key = m_settings.segmentation.method == SegmentationMethod::ChromaKey;
  double dt = kNominalDt;
  if (m_have_time) {
    const double d = frame.t_s - m_last_t;
    if (d > 0.0 && d < 1.0) dt = d;
  }
  m_last_t = frame.t_s;
  m_have_time = true;

  const std::array<const cv::Mat*, 2> images = {&frame.left, &frame.right};
  for (int v = 0; v < 2; ++v) {
    if (images[v]->empty() || images[v]->type() != CV_8UC3) {
      m_blobs[v].clear();
      continue;
    }
    m_segmenters[v].process(*images[v], m_classifier, m_blobs[v]);
  }

  // Predict, and seed the 2D hypotheses with the predictions seen from each camera.
  std::array<std::array<Hypothesis2D, kEffectorCount>, 2> hyp{};
  for (std::size_t e = 0; e < kEffectorCount; ++e) {
    Track& t = m_tracks[e];
    if (!t.active) continue;
    t.kalman.predict(dt);
    for (int v = 0; v < 2; ++v) {
      const cv::Point2d px = project(v, t.kalman.position());
      hyp[v][e] = {finite(px), px, t.area_px[v]};
    }
  }
  std::array<Labelling2D, 2> labels;
  for (int v = 0; v < 2; ++v)
    labels[v] =
        labelBlobs(hyp[v], m_blobs[v], m_settings.tracking2d, images[v]->cols > 0 ? images[v]->cols : 640);

  buildCandidates();
  associate(labels);
  const int lost_after = m_settings.tracking3d.lost_after_frames;
  for (std::size_t e = 0; e < kEffectorCount; ++e) {
    Track& t = m_tracks[e];
    if (!t.active) continue;
    if (t.measured_left >= 0) {
      t.kalman.update(m_candidates[static_cast<std::size_t>(t.measured_candidate)].p_W);
      t.unmeasured = 0;
      t.state = TrackState::Tracked;
    } else {
      ++t.unmeasured;
      t.kalman.dampVelocity(kPredictedVelocityDamping);
      const bool merged = labels[0].merged[e] || labels[1].merged[e];
      t.state = merged ? TrackState::Occluded : TrackState::Predicted;
      // Occluded effectors are still seen (inside another blob): they may wait longer.
      const int limit = merged ? 3 * lost_after : lost_after;
      if (t.unmeasured > limit) {
        t.active = false;
        t.state = TrackState::Lost;
      }
    }
    if (t.active) t.last_W = t.kalman.position();
  }
  acquire();

  // Expected blob sizes for the next frame's labelling, from unshared blobs only.
  for (std::size_t e = 0; e < kEffectorCount; ++e) {
    Track& t = m_tracks[e];
    if (t.state != TrackState::Tracked || !t.active) continue;
    const int idx[2] = {t.measured_left, t.measured_right};
    for (int v = 0; v < 2; ++v) {
      const double a = m_blobs[v][static_cast<std::size_t>(idx[v])].area_px;
      t.area_px[v] = t.area_px[v] > 0.0 ? 0.5 * (t.area_px[v] + a) : a;
      // The 3D association is the final word on the labels shown.
      SkinBlob& blob = m_blobs[v][static_cast<std::size_t>(idx[v])];
      blob.effector = static_cast<int>(e);
      blob.labels |= 1u << e;
    }
  }

  for (std::size_t e = 0; e < kEffectorCount; ++e) {
    const Track& t = m_tracks[e];
    EffectorTrack& o = out.effectors[e];
    o.state = t.active ? t.state : TrackState::Lost;
    o.frames_unmeasured = t.unmeasured;
    o.p_W = t.active ? t.kalman.position() : t.last_W;
    o.v_W = t.active ? t.kalman.velocity() : Eigen::Vector3d::Zero();
    const int limit = o.state == TrackState::Occluded ? 3 * lost_after : lost_after;
    o.confidence = !t.active ? 0.0 : 1.0 - static_cast<double>(t.unmeasured) / (limit + 1);
    o.innovation_mahalanobis = 0.0;
    o.px = {project(0, o.p_W), project(1, o.p_W)};
  }
  if (m_tracks[index(Effector::Head)].active)
    goals.head_W = m_tracks[index(Effector::Head)].kalman.position();

  if (m_settings.wrists.enabled) {
    locateWrists(out);
    if (out.wrist_found[0]) goals.wrist_left_W = out.wrist_W[0];
    if (out.wrist_found[1]) goals.wrist_right_W = out.wrist_W[1];
  } else {
    out.wrist_found = {false, false};
  }

  out.cog_found = false;
  for (int v = 0; v < 2; ++v) {
    const SilhouetteMoments& m = m_segmenters[v].moments();
    out.views[v].cog_found = m.found();
    if (m.found()) out.views[v].cog_px = m.centroid();
  }
  if (m_settings.cog.enabled && out.views[0].cog_found && out.views[1].cog_found) {
    const Triangulation t = triangulate(m_calib, out.views[0].cog_px, out.views[1].cog_px);
    if (t.valid) {
      out.cog_W = t.p_W;
      out.cog_found = true;
      out.cog_px_reprojected = {project(0, t.p_W), project(1, t.p_W)};
      goals.cog_W = t.p_W;
    }
  }

  for (int v = 0; v < 2; ++v) {
    ViewOverlay& o = out.views[v];
    o.blobs.assign(m_blobs[v].begin(), m_blobs[v].end());
    o.silhouette_box = m_segmenters[v].silhouetteBox();
    if (publish_images && !m_segmenters[v].silhouette().empty())
      m_segmenters[v].silhouette().copyTo(o.silhouette);
  }
}

}  // namespace reachlab::pipeline
