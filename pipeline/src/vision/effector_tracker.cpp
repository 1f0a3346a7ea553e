#include "effector_tracker.h"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>
#include <limits>

#include "head_outline.h"
#include "reachlab/ik/body_geometry.h"
#include "vision_internal.h"

namespace reachlab::pipeline {
namespace {

using detail::finite;
using detail::kHandBelowWrist;

constexpr double kNominalDt = 1.0 / 30.0;
constexpr double kPredictedVelocityDamping = 0.85;
// Predicted centres of a merged blob's members at least this far apart, in units of the sum of
// their radii, for the blob to be split between them (see splitMerged).
constexpr double kMinSplitSeparation = 0.6;

// The association's (see EffectorTracker::associate).
constexpr int kOptions = 6;          // best pairings kept per effector
constexpr double kMissCost = 1.5;    // an active effector left unmeasured
constexpr double kCapBase = 0.12;    // metres: the distance cap of a track measured last frame
constexpr double kCapGrowth = 0.04;  // metres per unmeasured frame
constexpr double kCapMax = 0.40;

}  // namespace

struct EffectorTracker::PairingOptions {
  struct Option {
    double cost;
    int candidate;
  };
  std::array<std::array<Option, kOptions>, kEffectorCount> best{};
  std::array<int, kEffectorCount> count{};

  // Keep the kOptions cheapest (insertion into a short sorted list).
  void keep(std::size_t e, double cost, int candidate) {
    int& n = count[e];
    int pos = n < kOptions ? n : kOptions - 1;
    if (n == kOptions && !(cost < best[e][pos].cost)) return;
    while (pos > 0 && cost < best[e][pos - 1].cost) {
      best[e][pos] = best[e][pos - 1];
      --pos;
    }
    best[e][pos] = {cost, candidate};
    if (n < kOptions) ++n;
  }
  // Option index k of effector e as a candidate; index count[e] = none (-1).
  int choice(std::size_t e, int k) const { return k < count[e] ? best[e][k].candidate : -1; }
};

EffectorTracker::EffectorTracker(const StereoCalibration& calibration, const ik::Skeleton& skeleton)
    : m_calib(calibration), m_skeleton(skeleton) {
  m_candidates.reserve(kMaxItems * kMaxItems);  // every left item with every right one: no per-frame growth
}

void EffectorTracker::configure(const Tracking2DSettings& tracking2d, const Tracking3DSettings& tracking3d) {
  m_tracking2d = tracking2d;
  m_tracking3d = tracking3d;
  for (auto& t : m_tracks) t.kalman.configure(tracking3d.process_noise_accel, tracking3d.measurement_noise_m);
}

void EffectorTracker::reset() {
  for (auto& t : m_tracks) {
    const EffectorKalman kalman = t.kalman;
    t = Track{};
    t.kalman = kalman;
    t.kalman.initialise(Eigen::Vector3d::Zero());
    t.active = false;
  }
  m_have_time = false;
}

Eigen::Vector3d EffectorTracker::restPosition(Effector e) const {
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

const SkinBlob& EffectorTracker::itemBlob(int view, int item) const {
  const Item& it = m_items[view][static_cast<std::size_t>(item)];
  return it.part_of >= 0 ? m_parts[view][static_cast<std::size_t>(it.part_of)]
                         : (*m_blobs)[view][static_cast<std::size_t>(it.blob)];
}

// A measurement from a split part, or from a whole blob that holds another effector too: its
// centroid is off the effector's own by a few pixels, which along the baseline is a disparity
// error of decimetres in depth (2 px ~ 6 cm at 2.5 m), while across the viewing ray it is a few
// millimetres.
bool EffectorTracker::sharedItem(int view, int item) const {
  const Item& it = m_items[view][static_cast<std::size_t>(item)];
  if (it.part_of >= 0 || it.unsure) return true;
  const unsigned l = (*m_blobs)[view][static_cast<std::size_t>(it.blob)].labels;
  return (l & (l - 1)) != 0;  // more than one label
}

// So a shared measurement counts three times the noise across the ray and decimetres along it:
// through a merge the depth is mostly the prediction's.
Eigen::Matrix3d EffectorTracker::sharedCovariance(const Eigen::Vector3d& p_W) const {
  constexpr double kAcrossScale = 3.0;
  constexpr double kAlongSigma = 0.15;  // metres
  const Eigen::Vector3d centre = 0.5 * (m_calib.X_WCl.translation() + m_calib.X_WCr().translation());
  const Eigen::Vector3d ray = (p_W - centre).normalized();
  return kAcrossScale * kAcrossScale * m_tracks[0].kalman.measurementVariance() *
             Eigen::Matrix3d::Identity() +
         kAlongSigma * kAlongSigma * ray * ray.transpose();
}

// The 2D measurements of each view: every blob, and for each blob the labelling gave to
// several effectors, its split into one part per effector, seeded at their predictions, so
// that through a merge each effector keeps its own measurement (its identity comes from its
// own motion, not from a re-pairing of the union).
void EffectorTracker::splitMerged(const std::array<Labelling2D, 2>& labels, const Hypotheses& hyp,
                                  const std::array<ImageSegmenter, 2>& segmenters) {
  for (int v = 0; v < 2; ++v) {
    const int n = std::min(static_cast<int>((*m_blobs)[v].size()), kMaxBlobs);
    int count = 0;
    for (int b = 0; b < n; ++b)
      m_items[v][static_cast<std::size_t>(count++)] = wholeBlobItem(v, b, labels, segmenters[v]);
    std::array<bool, kEffectorCount> done{};
    for (std::size_t e = 0; e < kEffectorCount; ++e) {
      if (done[e] || !labels[v].merged[e] || labels[v].blob[e] < 0 || labels[v].blob[e] >= n) continue;
      const int b = labels[v].blob[e];
      std::array<int, kEffectorCount> members{};
      std::array<cv::Point2d, kEffectorCount> seeds{};
      std::array<double, kEffectorCount> radius{};
      int k = 0;
      const SkinBlob& blob = (*m_blobs)[v][static_cast<std::size_t>(b)];
      for (std::size_t f = 0; f < kEffectorCount; ++f) {
        if (labels[v].blob[f] != b || !hyp[v][f].valid) continue;
        done[f] = true;
        members[k] = static_cast<int>(f);
        seeds[k] = hyp[v][f].predicted_px;
        // Expected size; an effector never measured alone gets an equal share of the union.
        const double area = hyp[v][f].area_px > 0.0 ? hyp[v][f].area_px : blob.area_px / 2.0;
        radius[k] = std::sqrt(area / 3.14159265358979);
        ++k;
      }
      if (k < 2) continue;
      // Members predicted on top of each other (two hands passing through each other) make a
      // union whose halves stand still while the hands move through: a split would measure them
      // bouncing back. Then the prediction carries them; the split only once they are apart.
      double closest = std::numeric_limits<double>::infinity();
      for (int i = 0; i < k; ++i)
        for (int j = i + 1; j < k; ++j)
          closest = std::min(closest, cv::norm(seeds[i] - seeds[j]) / (radius[i] + radius[j]));
      if (closest < kMinSplitSeparation) continue;
      std::array<SkinBlob, kEffectorCount> parts{};
      segmenters[v].splitBlob(b, k, seeds.data(), radius.data(), parts.data());
      for (int i = 0; i < k; ++i) {
        if (parts[i].area_px <= 0.0) continue;
        const std::size_t f = static_cast<std::size_t>(members[i]);
        m_parts[v][f] = parts[i];
        m_items[v][static_cast<std::size_t>(count++)] = {parts[i].centroid, b, members[i]};
      }
    }
    m_item_count[v] = count;
  }
}

// A whole blob as a measurement. A blob of one effector in front of skin-coloured room on one
// side is measured from the side that is seen, with the reach the other camera's blob of that
// effector shows now when it is clear (both cameras see it from nearly the same angle, so a
// turning head or a hand changing shape stays right). The head, which keeps its shape, falls
// back on the reach remembered while this view's blob was clear, and without either its
// disparity is not trusted. A hand's disparity is not trusted either way (its shape is not the
// other view's: the side it loses as it goes in front of the skin-coloured room biased the
// depth by decimetres just before it vanished, overhead-tiptoe's hand before the office's
// portrait): it is measured across the rays, with the corrected centroid, its depth mostly the
// prediction's (sharedCovariance). Chosen on the tuning subset: lateral-reach's right wrist in
// the lab 12.0 -> 10.9 mm, imaginary-box's left in the workshop 19.8 -> 19.7, nothing worse.
EffectorTracker::Item EffectorTracker::wholeBlobItem(int view, int blob,
                                                     const std::array<Labelling2D, 2>& labels,
                                                     const ImageSegmenter& segmenter) const {
  const std::vector<SkinBlob>& blobs = (*m_blobs)[view];
  const std::vector<SkinBlob>& other_blobs = (*m_blobs)[1 - view];
  const SkinBlob& b = blobs[static_cast<std::size_t>(blob)];
  Item item{b.centroid, blob, -1, false};
  // A hand's blob cut by the image border: from its wrist end while that is seen, else unsure.
  for (int s = 0; s < 2 && b.cut != 0; ++s) {
    const std::size_t e = s == 0 ? index(Effector::HandLeft) : index(Effector::HandRight);
    const Track& t = m_tracks[e];
    if (!t.active || b.labels != 1u << e) continue;
    const AxisInView axis = handAxis(s, view, t.kalman.position());
    item.unsure = !uncutCentroid(segmenter, blob, b, axis, t.hand_reach, item.px);
  }
  if (b.camouflaged == 0) return item;
  for (std::size_t e = 0; e < kEffectorCount; ++e) {
    const Track& t = m_tracks[e];
    if (!t.active || b.labels != 1u << e) continue;
    const Eigen::Vector3d& p_W = t.kalman.position();
    const bool head = e == index(Effector::Head);
    BlobReach reach = head ? t.reach[static_cast<std::size_t>(view)] : BlobReach{};
    const Labelling2D& other_labels = labels[static_cast<std::size_t>(1 - view)];
    const int o = other_labels.blob[e];
    if (o >= 0 && o < static_cast<int>(other_blobs.size()) && !other_labels.merged[e]) {
      BlobReach now;
      now.remember(other_blobs[static_cast<std::size_t>(o)], depthInView(1 - view, p_W));
      if (now.known()) reach = now;
    }
    const bool corrected = reach.correctedX(b, depthInView(view, p_W), item.px.x);
    item.unsure = head ? !corrected : true;
  }
  return item;
}

AxisInView EffectorTracker::handAxis(int side, int view, const Eigen::Vector3d& p_W) const {
  const std::optional<Eigen::Vector3d>& axis = m_hand_axis[static_cast<std::size_t>(side)];
  return axis ? axisInView(m_calib, view, p_W, *axis) : AxisInView{};
}

bool EffectorTracker::measureHeadOutline(Track& head, const std::array<ImageSegmenter, 2>& segmenters) {
  // The head's radius from the subject's height, the body model's proportion (breadth 0.116 H).
  const double radius_m = ik::BodyProportions{}.head_radius * m_skeleton.subject_height;
  const Eigen::Vector3d predicted = head.kalman.position();
  std::array<cv::Point2d, 2> centre;
  for (int v = 0; v < 2; ++v) {
    const Eigen::Isometry3d X_WC = v == 0 ? m_calib.X_WCl : m_calib.X_WCr();
    const cv::Point2d at = detail::project(m_calib, v, predicted);
    const cv::Point2d side = detail::project(m_calib, v, predicted + radius_m * X_WC.rotation().col(0));
    if (!detail::finite(at) || !detail::finite(side)) return false;
    if (!detail::headCentreFromOutline(segmenters[v], at, cv::norm(side - at), centre[v])) return false;
  }
  const Triangulation t = triangulate(m_calib, centre[0], centre[1]);
  if (!t.valid || t.ray_gap > m_tracking3d.max_ray_gap_m) return false;
  // An outline is less sure than a skin blob's centroid (the hair, the neck below it): three
  // times the blob's noise, inside the same gate.
  constexpr double kOutlineNoiseScale = 3.0;
  const double sigma = kOutlineNoiseScale * m_tracking3d.measurement_noise_m;
  const Eigen::Matrix3d R = sigma * sigma * Eigen::Matrix3d::Identity();
  const double m2 = head.kalman.mahalanobis2(t.p_W, R);
  const double gate = m_tracking3d.gate_mahalanobis;
  if (!(m2 <= gate * gate)) return false;
  head.innovation_mahalanobis = std::sqrt(m2);
  head.kalman.update(t.p_W, R);
  return true;
}

double EffectorTracker::depthInView(int view, const Eigen::Vector3d& p_W) const {
  const Eigen::Isometry3d X_WC = view == 0 ? m_calib.X_WCl : m_calib.X_WCr();
  return (X_WC.inverse() * p_W).z();
}

// Every left/right measurement pairing whose viewing rays meet closely enough; parts of two
// different effectors never pair.
void EffectorTracker::buildCandidates() {
  m_candidates.clear();
  for (int i = 0; i < m_item_count[0]; ++i)
    for (int j = 0; j < m_item_count[1]; ++j) {
      const Item& l = m_items[0][static_cast<std::size_t>(i)];
      const Item& r = m_items[1][static_cast<std::size_t>(j)];
      if (l.part_of >= 0 && r.part_of >= 0 && l.part_of != r.part_of) continue;
      const Triangulation t = triangulate(m_calib, l.px, r.px);
      if (t.valid && t.ray_gap <= m_tracking3d.max_ray_gap_m)
        m_candidates.push_back({t.p_W, i, j, l.part_of >= 0 ? l.part_of : r.part_of, t.ray_gap});
    }
}

// Both views at once: every active effector takes one stereo pairing (or none), jointly, at the
// least total cost, where a pairing must triangulate near the effector's prediction (Kalman
// gate and a distance cap that grows while it goes unmeasured: a pairing of one hand's blob in
// one image with the other hand's in the other is a ghost far from both) and costs more the
// less it agrees with each view's 2D labelling. No measurement (a blob, or a part of a split
// one) feeds two effectors. A pairing of the two hands' blobs across the views only wins when
// it is near a prediction, which a ghost is not.
void EffectorTracker::associate() {
  PairingOptions options;
  for (std::size_t e = 0; e < kEffectorCount; ++e) {
    Track& t = m_tracks[e];
    t.measured_left = t.measured_right = t.measured_candidate = -1;
    if (!t.active) continue;
    const double cap = std::min(kCapMax, kCapBase + kCapGrowth * t.unmeasured);
    for (std::size_t c = 0; c < m_candidates.size(); ++c) {
      const std::optional<double> cost = pairingCost(e, m_candidates[c], cap);
      if (cost) options.keep(e, *cost, static_cast<int>(c));
    }
  }
  const std::array<int, kEffectorCount> best = cheapestJointChoice(options);
  for (std::size_t e = 0; e < kEffectorCount; ++e) {
    if (best[e] < 0) continue;
    Track& t = m_tracks[e];
    const Candidate& cand = m_candidates[static_cast<std::size_t>(best[e])];
    t.measured_left = cand.left;
    t.measured_right = cand.right;
    t.measured_candidate = best[e];
  }
}

// What effector `e` taking pairing `cand` costs (see associate); none when the pairing is not
// its to take, lies beyond the distance cap `cap` (metres) or outside the Kalman gate.
std::optional<double> EffectorTracker::pairingCost(std::size_t e, const Candidate& cand, double cap) const {
  if (cand.only >= 0 && cand.only != static_cast<int>(e)) return std::nullopt;
  const Track& t = m_tracks[e];
  const double gate2 = m_tracking3d.gate_mahalanobis * m_tracking3d.gate_mahalanobis;
  const double max_gap = m_tracking3d.max_ray_gap_m;
  const unsigned bit = 1u << e;
  const Eigen::Vector3d predicted = t.kalman.position();
  const bool is_shared = sharedCandidate(cand);
  double d = (cand.p_W - predicted).norm();
  double m2 = 0.0;
  if (is_shared) {
    // Depth counts a third (see sharedCovariance).
    const Eigen::Vector3d centre = 0.5 * (m_calib.X_WCl.translation() + m_calib.X_WCr().translation());
    const Eigen::Vector3d ray = (predicted - centre).normalized();
    const Eigen::Vector3d r = cand.p_W - predicted;
    const double along = r.dot(ray);
    d = std::sqrt((r - along * ray).squaredNorm() + along * along / 9.0);
    if (d > cap) return std::nullopt;
    m2 = t.kalman.mahalanobis2(cand.p_W, sharedCovariance(cand.p_W));
  } else {
    if (d > cap) return std::nullopt;
    m2 = t.kalman.mahalanobis2(cand.p_W);
  }
  if (m2 > gate2) return std::nullopt;
  double cost =
      m2 / gate2 + (d / cap) * (d / cap) + 0.5 * (cand.ray_gap / max_gap) * (cand.ray_gap / max_gap);
  for (int v = 0; v < 2; ++v) {
    const Item& it = m_items[v][static_cast<std::size_t>(v == 0 ? cand.left : cand.right)];
    if (it.part_of >= 0) continue;  // a part is its effector's by construction
    const unsigned l = (*m_blobs)[v][static_cast<std::size_t>(it.blob)].labels;
    // A blob of its own costs nothing, an unlabelled one a little, a merged one holding
    // it (its union centroid is not its position) and another effector's blob more.
    cost += l == bit ? 0.0 : l == 0 ? 0.5 : (l & bit) ? 2.0 : 3.0;
  }
  return cost;
}

// The joint choice of least total cost among the kept options, no two of which clash: the
// candidate per effector, -1 for none. Exhaustive over at most (kOptions + 1)^3 joint choices;
// option index n = none.
std::array<int, kEffectorCount> EffectorTracker::cheapestJointChoice(const PairingOptions& options) const {
  double best_cost = std::numeric_limits<double>::infinity();
  std::array<int, kEffectorCount> best{-1, -1, -1};
  std::array<int, kEffectorCount> a{};
  const std::array<int, kEffectorCount>& count = options.count;
  for (a[0] = 0; a[0] <= count[0]; ++a[0])
    for (a[1] = 0; a[1] <= count[1]; ++a[1])
      for (a[2] = 0; a[2] <= count[2]; ++a[2]) {
        double cost = 0.0;
        for (std::size_t e = 0; e < kEffectorCount; ++e)
          cost += a[e] < count[e] ? options.best[e][a[e]].cost : (m_tracks[e].active ? kMissCost : 0.0);
        if (!(cost < best_cost)) continue;
        bool ok = true;
        for (std::size_t e = 0; e < kEffectorCount && ok; ++e)
          for (std::size_t f = e + 1; f < kEffectorCount && ok; ++f) {
            const int ce = options.choice(e, a[e]), cf = options.choice(f, a[f]);
            if (ce >= 0 && cf >= 0 && clash(ce, cf)) ok = false;
          }
        if (!ok) continue;
        best_cost = cost;
        for (std::size_t e = 0; e < kEffectorCount; ++e) best[e] = options.choice(e, a[e]);
      }
  return best;
}

// Two choices clash when they use the same measurement of a view, or a whole blob and a part
// of it; two parts of one blob do not.
bool EffectorTracker::clash(int candidate_a, int candidate_b) const {
  const Candidate& a = m_candidates[static_cast<std::size_t>(candidate_a)];
  const Candidate& b = m_candidates[static_cast<std::size_t>(candidate_b)];
  for (int v = 0; v < 2; ++v) {
    const int ia = v == 0 ? a.left : a.right, ib = v == 0 ? b.left : b.right;
    if (ia == ib) return true;
    const Item& x = m_items[v][static_cast<std::size_t>(ia)];
    const Item& y = m_items[v][static_cast<std::size_t>(ib)];
    if (x.blob == y.blob && (x.part_of < 0 || y.part_of < 0)) return true;
  }
  return false;
}

// Each active track takes the pairing the association gave it (the head, without one, its
// outline), or goes on predicted, and is lost after too many frames unmeasured.
void EffectorTracker::update(const std::array<Labelling2D, 2>& labels,
                             const std::array<ImageSegmenter, 2>& segmenters) {
  const int lost_after = m_tracking3d.lost_after_frames;
  for (std::size_t e = 0; e < kEffectorCount; ++e) {
    Track& t = m_tracks[e];
    if (!t.active) {
      ++t.lost_frames;
      continue;
    }
    t.lost_frames = 0;
    if (t.measured_left >= 0) {
      const Candidate& cand = m_candidates[static_cast<std::size_t>(t.measured_candidate)];
      const bool merged = sharedCandidate(cand);
      // The innovation against the prediction, before the update absorbs it.
      if (merged) {
        const Eigen::Matrix3d R = sharedCovariance(cand.p_W);
        t.innovation_mahalanobis = std::sqrt(t.kalman.mahalanobis2(cand.p_W, R));
        t.kalman.update(cand.p_W, R);
      } else {
        t.innovation_mahalanobis = std::sqrt(t.kalman.mahalanobis2(cand.p_W));
        t.kalman.update(cand.p_W);
      }
      t.unmeasured = 0;
      t.state = merged ? TrackState::Occluded : TrackState::Tracked;
    } else if (e == index(Effector::Head) && measureHeadOutline(t, segmenters)) {
      t.unmeasured = 0;
      t.state = TrackState::Tracked;
    } else {
      ++t.unmeasured;
      t.innovation_mahalanobis = 0.0;
      t.kalman.dampVelocity(kPredictedVelocityDamping);
      measureInOneView(e, labels);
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
}

// Effectors not tracked are looked for among the whole-blob pairings no tracked effector uses:
// the nearest to where the effector was last seen (or to its calibration position).
void EffectorTracker::acquire() {
  std::array<bool, kMaxItems> used_left{}, used_right{};
  std::array<bool, kMaxBlobs> blob_left{}, blob_right{};
  for (Track& t : m_tracks) {
    t.acquired = false;
    if (t.active && t.measured_left >= 0) {
      used_left[t.measured_left] = used_right[t.measured_right] = true;
      blob_left[m_items[0][t.measured_left].blob] = blob_right[m_items[1][t.measured_right].blob] = true;
    }
  }
  const double radius = m_tracking3d.reacquire_radius_m;
  for (std::size_t e = 0; e < kEffectorCount; ++e) {
    Track& t = m_tracks[e];
    if (t.active) continue;
    // Where it was last seen, or where it rests (a hand lost while its track was off comes
    // back down); the radius grows while it stays lost, up to twice.
    const Eigen::Vector3d rest = restPosition(static_cast<Effector>(e));
    const Eigen::Vector3d prior = t.ever_seen ? t.last_W : rest;
    constexpr double kGrowthPerFrame = 0.01;  // metres
    const double limit =
        t.ever_seen ? std::min(2.0 * radius, radius + kGrowthPerFrame * t.lost_frames) : 2.0 * radius;
    const Track& head = m_tracks[index(Effector::Head)];
    int best = -1;
    double best_d = limit;
    for (std::size_t c = 0; c < m_candidates.size(); ++c) {
      const Candidate& cand = m_candidates[c];
      if (cand.only >= 0) continue;
      const int bl = m_items[0][cand.left].blob, br = m_items[1][cand.right].blob;
      if (used_left[cand.left] || used_right[cand.right] || blob_left[bl] || blob_right[br]) continue;
      // A returning hand must come back on its own side of the head (world y: subject's left).
      if (e != index(Effector::Head) && head.active) {
        const double side = cand.p_W.y() - head.kalman.position().y();
        if ((e == index(Effector::HandLeft) && side < -0.05) ||
            (e == index(Effector::HandRight) && side > 0.05))
          continue;
      }
      const double d = std::min((cand.p_W - prior).norm(), (cand.p_W - rest).norm());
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
    t.acquired = true;
    t.unmeasured = 0;
    t.state = TrackState::Tracked;
    t.measured_left = cand.left;
    t.measured_right = cand.right;
    t.measured_candidate = best;
    used_left[cand.left] = used_right[cand.right] = true;
    blob_left[m_items[0][cand.left].blob] = blob_right[m_items[1][cand.right].blob] = true;
  }
}

// Expected blob sizes for the next frame's labelling, from unshared blobs only, and a hand's
// reach toward its wrist from its whole blobs.
void EffectorTracker::learnMeasuredBlobs(const std::array<ImageSegmenter, 2>& segmenters) {
  for (std::size_t e = 0; e < kEffectorCount; ++e) {
    Track& t = m_tracks[e];
    // A head measured from its outline has no blob of its own to learn a size from.
    if (t.state != TrackState::Tracked || !t.active || t.measured_left < 0) continue;
    const int idx[2] = {m_items[0][static_cast<std::size_t>(t.measured_left)].blob,
                        m_items[1][static_cast<std::size_t>(t.measured_right)].blob};
    for (int v = 0; v < 2; ++v) {
      std::vector<SkinBlob>& blobs = (*m_blobs)[v];
      const double a = blobs[static_cast<std::size_t>(idx[v])].area_px;
      t.area_px[v] = t.area_px[v] > 0.0 ? 0.5 * (t.area_px[v] + a) : a;
      const SkinBlob& seen = blobs[static_cast<std::size_t>(idx[v])];
      if (e == index(Effector::Head))
        t.reach[static_cast<std::size_t>(v)].remember(seen, depthInView(v, t.kalman.position()));
      else if (seen.cut == 0 && (seen.labels & ~(1u << e)) == 0) {
        const AxisInView axis = handAxis(e == index(Effector::HandLeft) ? 0 : 1, v, t.kalman.position());
        bool at_border = false;
        if (axis.valid)
          t.hand_reach.remember(segmenters[v].reachAlong(idx[v], seen.centroid, axis.u, at_border), axis);
      }
      // The 3D association is the final word on the labels shown.
      SkinBlob& blob = blobs[static_cast<std::size_t>(idx[v])];
      blob.effector = static_cast<int>(e);
      blob.labels |= 1u << e;
    }
  }
}

double EffectorTracker::frameInterval(double t_s) {
  double dt = kNominalDt;
  if (m_have_time) {
    const double d = t_s - m_last_t;
    if (d > 0.0 && d < 1.0) dt = d;
  }
  m_last_t = t_s;
  m_have_time = true;
  return dt;
}

// Predict, and seed the 2D hypotheses with the predictions seen from each camera.
void EffectorTracker::predict(double dt, Hypotheses& hyp) {
  for (std::size_t e = 0; e < kEffectorCount; ++e) {
    Track& t = m_tracks[e];
    if (!t.active) continue;
    t.kalman.predict(dt);
    for (int v = 0; v < 2; ++v) {
      const cv::Point2d px = detail::project(m_calib, v, t.kalman.position());
      hyp[v][e] = {finite(px), px, t.area_px[v]};
    }
  }
}

void EffectorTracker::track(double t_s, std::array<std::vector<SkinBlob>, 2>& blobs,
                            const std::array<ImageSegmenter, 2>& segmenters,
                            const std::array<int, 2>& image_width) {
  m_blobs = &blobs;
  const double dt = frameInterval(t_s);
  Hypotheses hyp{};
  predict(dt, hyp);
  std::array<Labelling2D, 2> labels;
  for (int v = 0; v < 2; ++v) labels[v] = labelBlobs(hyp[v], blobs[v], m_tracking2d, image_width[v]);
  splitMerged(labels, hyp, segmenters);
  buildCandidates();
  associate();
  update(labels, segmenters);
  acquire();
  learnMeasuredBlobs(segmenters);
}

void EffectorTracker::report(std::array<EffectorTrack, kEffectorCount>& effectors) const {
  const int lost_after = m_tracking3d.lost_after_frames;
  for (std::size_t e = 0; e < kEffectorCount; ++e) {
    const Track& t = m_tracks[e];
    EffectorTrack& o = effectors[e];
    o.state = t.active ? t.state : TrackState::Lost;
    o.frames_unmeasured = t.unmeasured;
    o.p_W = t.active ? t.kalman.position() : t.last_W;
    o.v_W = t.active ? t.kalman.velocity() : Eigen::Vector3d::Zero();
    const int limit = o.state == TrackState::Occluded ? 3 * lost_after : lost_after;
    o.confidence = !t.active ? 0.0 : 1.0 - static_cast<double>(t.unmeasured) / (limit + 1);
    o.innovation_mahalanobis = t.active ? t.innovation_mahalanobis : 0.0;
    o.px = {detail::project(m_calib, 0, o.p_W), detail::project(m_calib, 1, o.p_W)};
  }
}

EffectorMeasurement EffectorTracker::measurement(Effector effector) const {
  const Track& t = m_tracks[index(effector)];
  EffectorMeasurement m;
  m.active = t.active;
  m.state = t.state;
  m.filtered_W = t.kalman.position();
  m.paired = t.measured_left >= 0 && t.measured_right >= 0;
  if (!m.paired) return m;
  m.paired_W = m_candidates[static_cast<std::size_t>(t.measured_candidate)].p_W;
  for (int v = 0; v < 2; ++v) {
    const int item = v == 0 ? t.measured_left : t.measured_right;
    m.blob[v] = &itemBlob(v, item);
    m.whole_blob_labels[v] =
        (*m_blobs)[v][static_cast<std::size_t>(m_items[v][static_cast<std::size_t>(item)].blob)].labels;
    m.shared[v] = sharedItem(v, item);
  }
  return m;
}

}  // namespace reachlab::pipeline
