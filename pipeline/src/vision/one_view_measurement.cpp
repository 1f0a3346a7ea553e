// EffectorTracker's measurement of an effector that one view alone shows (effector_tracker.h).
#include <algorithm>
#include <cmath>

#include "effector_tracker.h"

namespace reachlab::pipeline {

// A hand before a skin-coloured poster is not in that view's silhouette at all (the empty-scene
// test cannot tell it from the poster), or it passes behind the head there: no stereo pairing,
// while the other view shows it plainly. Predicted alone, its track drifted 0.1-0.29 m in ten
// frames (overhead-tiptoe's left hand before the office's portrait), and the wrist goal with
// it. The view that sees it fixes the two directions across its viewing ray, from the blob of
// its own, or an unlabelled one (the 2D labelling's area cost drops a hand half hidden), nearest
// the prediction inside the Kalman gate. Along the ray nothing is measured, and the velocity
// there is not extrapolated: it is the derivative of the stereo depth just before one view
// lost the effector, when that view's blob was shrinking from one side (the disparity error of
// a partly hidden blob, camouflage.h), not a motion of the hand (overhead-tiptoe's hand centre
// went on 0.1 m toward the cameras while its wrist stood still). A blob another track took, an
// unsure one (its centroid is not the effector's), a view where the effector is merged into
// another's blob, or candidates in both views (which then did not pair: one of them is not
// this effector) give nothing.
bool EffectorTracker::measureInOneView(std::size_t e, const std::array<Labelling2D, 2>& labels) {
  Track& t = m_tracks[e];
  const double gate2 = m_tracking3d.gate_mahalanobis * m_tracking3d.gate_mahalanobis;
  int view = -1;
  double best_m2 = gate2;
  ViewingRay best_ray;
  for (int v = 0; v < 2; ++v) {
    if (labels[static_cast<std::size_t>(v)].merged[e]) continue;
    const std::vector<SkinBlob>& blobs = (*m_blobs)[static_cast<std::size_t>(v)];
    const int n = std::min(static_cast<int>(blobs.size()), kMaxBlobs);
    for (int b = 0; b < n; ++b) {
      const unsigned l = blobs[static_cast<std::size_t>(b)].labels;
      if ((l != 0 && l != 1u << e) || takenByAnotherTrack(e, v, b)) continue;
      // Whole blobs are the first items, in blob order (splitMerged).
      const Item& item = m_items[static_cast<std::size_t>(v)][static_cast<std::size_t>(b)];
      if (item.unsure) continue;
      const ViewingRay ray = viewingRay(m_calib, v, item.px);
      const double m2 = t.kalman.mahalanobis2AcrossRay(ray.origin_W, ray.direction_W);
      if (!(m2 <= gate2)) continue;
      if (view >= 0 && view != v) return false;
      view = v;
      if (m2 <= best_m2) {
        best_m2 = m2;
        best_ray = ray;
      }
    }
  }
  if (view < 0) return false;
  t.innovation_mahalanobis = std::sqrt(best_m2);
  t.kalman.updateAcrossRay(best_ray.origin_W, best_ray.direction_W);
  t.kalman.stopAlong(best_ray.direction_W);
  return true;
}

bool EffectorTracker::takenByAnotherTrack(std::size_t e, int view, int blob) const {
  for (std::size_t f = 0; f < kEffectorCount; ++f) {
    const Track& o = m_tracks[f];
    const int item = view == 0 ? o.measured_left : o.measured_right;
    if (f != e && o.active && item >= 0 &&
        m_items[static_cast<std::size_t>(view)][static_cast<std::size_t>(item)].blob == blob)
      return true;
  }
  return false;
}

}  // namespace reachlab::pipeline
