#include "reachlab/pipeline/calibration/segment_estimate.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <optional>

namespace reachlab::pipeline {
namespace {

// Inverse-variance combination of two estimates of one quantity; an exact one (sigma 0) wins.
LengthEstimate combine(const LengthEstimate& a, const LengthEstimate& b) {
  if (a.sigma <= 0.0 && b.sigma <= 0.0) return {0.5 * (a.length + b.length), 0.0};
  if (a.sigma <= 0.0) return a;
  if (b.sigma <= 0.0) return b;
  const double wa = 1.0 / (a.sigma * a.sigma), wb = 1.0 / (b.sigma * b.sigma);
  return {(wa * a.length + wb * b.length) / (wa + wb), std::sqrt(1.0 / (wa + wb))};
}

LengthEstimate priorOf(const LengthPrior& prior, const LengthEstimate& stature) {
  const double mean = prior.fraction * stature.length;
  const double population = prior.relative_spread * mean;
  const double from_stature = prior.fraction * stature.sigma;
  return {mean + prior.offset_m, std::sqrt(population * population + from_stature * from_stature)};
}

LengthEstimate clickedLength(const ClickedPoint& a, const ClickedPoint& b) {
  return {(b.p_W - a.p_W).norm(), 0.0};
}

PairEstimate estimatePair(const std::array<std::optional<ClickedPoint>, 2>& from,
                          const std::array<std::optional<ClickedPoint>, 2>& to, const LengthEstimate& prior,
                          const SegmentEstimationOptions& options) {
  PairEstimate pair;
  for (int s = 0; s < 2; ++s) {
    pair.present[s] = from[s] && to[s];
    if (!pair.present[s]) continue;
    pair.clicked[s] = clickedLength(*from[s], *to[s]);
    pair.measured[s] = measuredLength(*from[s], *to[s]);
  }
  const LengthEstimate& l = pair.measured[0];
  const LengthEstimate& r = pair.measured[1];
  const double difference_sigma = std::hypot(l.sigma, r.sigma);
  pair.pooled = pair.present[0] && pair.present[1] &&
                std::abs(l.length - r.length) <= options.symmetry_z * difference_sigma;
  if (pair.pooled) {
    const LengthEstimate both = combine(l, r);
    const LengthEstimate fused = options.use_prior ? combine(both, prior) : both;
    pair.fused = {fused, fused};
  } else {
    for (int s = 0; s < 2; ++s)
      if (pair.present[s])
        pair.fused[s] = options.use_prior ? combine(pair.measured[s], prior) : pair.measured[s];
  }
  return pair;
}

std::array<std::optional<ClickedPoint>, 2> asOptional(const std::array<ClickedPoint, 2>& points) {
  return {points[0], points[1]};
}

// A clicked ankle conditioned on the floor prior's height (a scalar Kalman update: the point moves
// along its uncertainty, i.e. mostly along the viewing rays), when the click agrees with it.
std::optional<ClickedPoint> ankleOnFloor(const ClickedPoint& ankle, double height_m, double sigma_m) {
  const double innovation = height_m - ankle.p_W.z();
  const double variance = ankle.covariance(2, 2) + sigma_m * sigma_m;
  if (!(variance > 0.0) || std::abs(innovation) > 3.0 * std::sqrt(variance)) return std::nullopt;
  const Eigen::Vector3d gain = ankle.covariance.col(2) / variance;
  ClickedPoint out;
  out.p_W = ankle.p_W + gain * innovation;
  out.covariance = ankle.covariance - gain * ankle.covariance.row(2);
  return out;
}

// The subject's forward (horizontal, unit): across the clicked shoulder line, toward the
// cameras for a subject facing them. Absent when the shoulders are clicked one above the other.
std::optional<Eigen::Vector3d> subjectForward(const ClickedJoints& c) {
  Eigen::Vector3d left = c.shoulder[0].p_W - c.shoulder[1].p_W;
  left.z() = 0.0;
  if (!(left.norm() > 1e-6)) return std::nullopt;
  left.normalize();
  return Eigen::Vector3d(left.y(), -left.x(), 0.0);
}

// The stance priors of a calibration frame (StancePriors), as one linear update of the two
// clicked shoulders (each moved along its own uncertainty, mostly its viewing ray): the
// mid-shoulder's offset from the mid-ankle along the subject's forward (across the clicked
// shoulder line), and the shoulders' difference along the cameras' horizontal viewing direction
// (the subject faces them). A prior the clicks are more than 3 SDs from (a clear lean or turn)
// is left out. Horizontally: a click's height is sure to millimetres.
std::array<Eigen::Vector3d, 2> stanceShifts(const ClickedJoints& c,
                                            const std::array<std::optional<ClickedPoint>, 2>& ankle,
                                            const StancePriors& prior, bool& over_feet, bool& square) {
  over_feet = square = false;
  std::array<Eigen::Vector3d, 2> shift = {Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()};
  const std::optional<Eigen::Vector3d> facing = subjectForward(c);
  if (!facing) return shift;
  const Eigen::Vector3d& forward = *facing;
  // The viewing direction: the mid-shoulder's most uncertain axis (its viewing ray), horizontal,
  // signed toward the subject's forward.
  const Eigen::Matrix3d mid_cov = 0.25 * (c.shoulder[0].covariance + c.shoulder[1].covariance);
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(mid_cov);
  Eigen::Vector3d view = eig.eigenvectors().col(2);
  view.z() = 0.0;
  const bool has_view = eig.info() == Eigen::Success && view.norm() > 1e-6 && eig.eigenvalues()(2) > 0.0;
  if (has_view) view = (view.dot(forward) < 0.0 ? -1.0 : 1.0) * view.normalized();
  // Rows: h . [left shoulder; right shoulder] + offset = z, with noise r^2.
  Eigen::Matrix<double, 2, 6> H = Eigen::Matrix<double, 2, 6>::Zero();
  Eigen::Vector2d y = Eigen::Vector2d::Zero(), r2 = Eigen::Vector2d::Zero();
  std::array<bool, 2> use{};
  Eigen::Matrix<double, 6, 6> P = Eigen::Matrix<double, 6, 6>::Zero();
  P.topLeftCorner<3, 3>() = c.shoulder[0].covariance;
  P.bottomRightCorner<3, 3>() = c.shoulder[1].covariance;
  const Eigen::Vector3d mid = 0.5 * (c.shoulder[0].p_W + c.shoulder[1].p_W);
  if (ankle[0] && ankle[1] && prior.forward_sigma_m > 0.0) {
    H.block<1, 3>(0, 0) = 0.5 * forward.transpose();
    H.block<1, 3>(0, 3) = 0.5 * forward.transpose();
    const Eigen::Vector3d mid_ankle = 0.5 * (ankle[0]->p_W + ankle[1]->p_W);
    const Eigen::Matrix3d ankle_cov = 0.25 * (ankle[0]->covariance + ankle[1]->covariance);
    y(0) = prior.forward_m - forward.dot(mid - mid_ankle);
    r2(0) = prior.forward_sigma_m * prior.forward_sigma_m + forward.dot(ankle_cov * forward);
    use[0] = true;
  }
  if (has_view && prior.square_sigma_rad > 0.0) {
    H.block<1, 3>(1, 0) = view.transpose();
    H.block<1, 3>(1, 3) = -view.transpose();
    const double width = (c.shoulder[0].p_W - c.shoulder[1].p_W).norm();
    y(1) = -view.dot(c.shoulder[0].p_W - c.shoulder[1].p_W);
    r2(1) = std::pow(width * std::sin(prior.square_sigma_rad), 2);
    use[1] = true;
  }
  for (int k = 0; k < 2; ++k) {
    if (!use[k]) continue;
    const double variance = H.row(k) * P * H.row(k).transpose() + r2(k);
    if (!std::isfinite(y(k)) || !(variance > 0.0) || !(std::abs(y(k)) <= 3.0 * std::sqrt(variance)))
      use[k] = false;
  }
  over_feet = use[0];
  square = use[1];
  if (!use[0] && !use[1]) return shift;
  for (int k = 0; k < 2; ++k)
    if (!use[k]) H.row(k).setZero(), y(k) = 0.0, r2(k) = 1.0;
  const Eigen::Matrix2d S = H * P * H.transpose() + Eigen::Matrix2d(r2.asDiagonal());
  const Eigen::Matrix<double, 6, 1> dx = P * H.transpose() * S.ldlt().solve(y);
  if (!dx.allFinite()) {
    over_feet = square = false;
    return shift;
  }
  for (int s = 0; s < 2; ++s) {
    shift[s] = dx.segment<3>(3 * s);
    shift[s].z() = 0.0;
  }
  return shift;
}

// The head prior of a calibration frame (StancePriors::head_*), as one linear update of the
// clicked head (moved along its own uncertainty, mostly its viewing ray, horizontally) toward
// standing over the mid-shoulder point, the shoulders as the stance priors left them. The
// head's depth is as uncertain as a shoulder's (~6 cm), and the skeleton's neck → head segment
// is the distance from the mid-shoulder point: a depth difference of the two clicks lengthens it
// (7.5 cm by 13 mm, 13 cm by 38), and every posture hung the shoulders that much under the head
// goal (click seeds 5 and 9: the neck 26 / 38 mm low at the calibration frame). A head further than 3 SDs
// from the prior (a clear forward head) keeps its click. Returns the head's shift (zero when unused).
Eigen::Vector3d headShift(const ClickedJoints& c, const std::array<Eigen::Vector3d, 2>& shoulder_shift,
                          const StancePriors& prior, bool& used) {
  used = false;
  const std::optional<Eigen::Vector3d> facing = subjectForward(c);
  if (!c.head || !(prior.head_sigma_m > 0.0) || !facing) return Eigen::Vector3d::Zero();
  const Eigen::Vector2d forward = facing->head<2>();
  const Eigen::Vector3d both = 0.5 * (shoulder_shift[0] + shoulder_shift[1]);
  const Eigen::Vector3d mid = 0.5 * (c.shoulder[0].p_W + c.shoulder[1].p_W) + both;
  const Eigen::Vector3d head = c.head->p_W + both;
  const Eigen::Vector2d y = mid.head<2>() + prior.head_forward_m * forward - head.head<2>();
  const Eigen::Matrix3d& P = c.head->covariance;
  const Eigen::Matrix3d mid_cov = 0.25 * (c.shoulder[0].covariance + c.shoulder[1].covariance);
  const Eigen::Matrix2d S = P.topLeftCorner<2, 2>() + mid_cov.topLeftCorner<2, 2>() +
                            prior.head_sigma_m * prior.head_sigma_m * Eigen::Matrix2d::Identity();
  const Eigen::LDLT<Eigen::Matrix2d> ldlt(S);
  if (!y.allFinite() || ldlt.info() != Eigen::Success) return Eigen::Vector3d::Zero();
  const Eigen::Vector2d w = ldlt.solve(y);
  if (!w.allFinite() || !(y.dot(w) <= 9.0)) return Eigen::Vector3d::Zero();
  Eigen::Vector3d shift = P.leftCols<2>() * w;
  shift.z() = 0.0;
  if (!shift.allFinite()) return Eigen::Vector3d::Zero();
  used = true;
  return shift;
}

ClickedJoints shifted(ClickedJoints c, const std::array<Eigen::Vector3d, 2>& shift) {
  for (int s = 0; s < 2; ++s) {
    c.shoulder[s].p_W += shift[s];
    c.elbow[s].p_W += shift[s];
    c.wrist[s].p_W += shift[s];
  }
  const Eigen::Vector3d both = 0.5 * (shift[0] + shift[1]);
  if (c.head) c.head->p_W += both;
  if (c.back) c.back->p_W += both;
  return c;
}

// The hips as ik::buildSkeleton hangs them from the back joint (clicked, or below the
// mid-shoulder point), with the uncertainty of what they hang from and of the hip model's
// placement (`hip_sigma`, per axis, each side's own).
std::array<std::optional<ClickedPoint>, 2> hipsOf(const ClickedJoints& c, double stature, double hip_sigma,
                                                  const ik::SkeletonOptions& proportions) {
  ClickedPoint back;
  if (c.back) {
    back = *c.back;
  } else {
    back.p_W = 0.5 * (c.shoulder[0].p_W + c.shoulder[1].p_W) -
               (proportions.mid_shoulder_height_ratio - proportions.back_height_ratio) * stature *
                   Eigen::Vector3d::UnitZ();
    back.covariance = 0.25 * (c.shoulder[0].covariance + c.shoulder[1].covariance);
  }
  Eigen::Vector3d left = c.shoulder[0].p_W - c.shoulder[1].p_W;
  left.z() = 0.0;
  left = left.norm() > 1e-9 ? Eigen::Vector3d(left.normalized()) : Eigen::Vector3d::UnitY();
  std::array<std::optional<ClickedPoint>, 2> hips;
  for (int s = 0; s < 2; ++s)
    hips[s] = ClickedPoint{ik::restHipCentre(back.p_W, left, stature, static_cast<ik::Side>(s), proportions),
                           back.covariance + hip_sigma * hip_sigma * Eigen::Matrix3d::Identity()};
  return hips;
}

LengthEstimate statureOf(const ClickedJoints& arms, const ik::SkeletonOptions& proportions, double relaxed) {
  if (arms.typed_height) return {*arms.typed_height, 0.0};
  // The proportions are of the erect stature; the clicked stance stands at ease, `relaxed` of it.
  if (arms.head) {
    const double ratio = relaxed * proportions.head_centre_height_ratio;
    return {arms.head->p_W.z() / ratio, std::sqrt(std::max(0.0, arms.head->covariance(2, 2))) / ratio};
  }
  const double mid_z = 0.5 * (arms.shoulder[0].p_W.z() + arms.shoulder[1].p_W.z());
  const double var_z = 0.25 * (arms.shoulder[0].covariance(2, 2) + arms.shoulder[1].covariance(2, 2));
  const double ratio = relaxed * proportions.mid_shoulder_height_ratio;
  return {mid_z / ratio, std::sqrt(std::max(0.0, var_z)) / ratio};
}

}  // namespace

double defaultClickNoisePx(const cv::Size& image_size) {
  return kDefaultClickNoisePx * image_size.width / 640.0;
}

std::optional<ClickedPoint> clickedPoint(const StereoCalibration& calib, const cv::Point2d& left_px,
                                         const cv::Point2d& right_px, double click_sigma_px) {
  const Triangulation centre = triangulate(calib, left_px, right_px);
  if (!centre.valid || !centre.p_W.allFinite()) return std::nullopt;
  ClickedPoint point;
  point.p_W = centre.p_W;
  if (!(click_sigma_px > 0.0)) return point;
  // Central differences of the triangulated point in each of the four clicked coordinates.
  constexpr double kStepPx = 0.25;
  Eigen::Matrix<double, 3, 4> jacobian;
  for (int k = 0; k < 4; ++k) {
    const cv::Point2d step = (k % 2 == 0) ? cv::Point2d(kStepPx, 0.0) : cv::Point2d(0.0, kStepPx);
    const bool in_left = k < 2;
    const Triangulation plus =
        triangulate(calib, in_left ? left_px + step : left_px, in_left ? right_px : right_px + step);
    const Triangulation minus =
        triangulate(calib, in_left ? left_px - step : left_px, in_left ? right_px : right_px - step);
    if (!plus.valid || !minus.valid) return std::nullopt;
    jacobian.col(k) = (plus.p_W - minus.p_W) / (2.0 * kStepPx);
  }
  point.covariance = click_sigma_px * click_sigma_px * jacobian * jacobian.transpose();
  return point;
}

LengthEstimate measuredLength(const ClickedPoint& a, const ClickedPoint& b) {
  const Eigen::Vector3d d = b.p_W - a.p_W;
  const double observed = d.norm();
  if (observed < 1e-9) return {observed, 0.0};
  const Eigen::Vector3d u = d / observed;
  const Eigen::Matrix3d sigma = a.covariance + b.covariance;
  const Eigen::Matrix3d across = (Eigen::Matrix3d::Identity() - u * u.transpose()) * sigma;
  // The correction is second order: a noise comparable to the length itself is not corrected
  // by more than half the length (the estimate then rests on the prior through its variance).
  const double bias = std::min(across.trace() / (2.0 * observed), 0.5 * observed);
  const double variance = u.dot(sigma * u) + (across * across).trace() / (2.0 * observed * observed);
  return {observed - bias, std::sqrt(std::max(0.0, variance))};
}

SegmentEstimates estimateSegments(const ClickedJoints& clicked, const SegmentEstimationOptions& options,
                                  const ik::SkeletonOptions& proportions) {
  SegmentEstimates e;
  e.stature = statureOf(clicked, proportions, options.priors.relaxed_stance_ratio);
  const AnthropometricPriors& p = options.priors;
  e.upper_arm = estimatePair(asOptional(clicked.shoulder), asOptional(clicked.elbow),
                             priorOf(p.upper_arm, e.stature), options);
  e.forearm = estimatePair(asOptional(clicked.elbow), asOptional(clicked.wrist),
                           priorOf(p.forearm, e.stature), options);
  e.shoulder_width_clicked = clickedLength(clicked.shoulder[1], clicked.shoulder[0]);
  e.shoulder_width_measured = measuredLength(clicked.shoulder[1], clicked.shoulder[0]);
  e.shoulder_width = options.use_prior
                         ? combine(e.shoulder_width_measured, priorOf(p.shoulder_width, e.stature))
                         : e.shoulder_width_measured;
  const double ankle_height = proportions.ankle_height_ratio * e.stature.length;
  const double ankle_sigma =
      std::hypot(p.ankle_height_sigma_m, proportions.ankle_height_ratio * e.stature.sigma);
  for (int s = 0; s < 2; ++s) {
    e.ankle[s] = clicked.ankle[s];
    if (!clicked.ankle[s] || !options.use_prior) continue;
    if (const auto on_floor = ankleOnFloor(*clicked.ankle[s], ankle_height, ankle_sigma)) {
      e.ankle[s] = on_floor;
      e.ankle_on_floor[s] = true;
    }
  }
  if (options.use_prior) {
    e.shoulder_shift = stanceShifts(clicked, e.ankle, p.stance, e.trunk_over_feet, e.shoulders_square);
    e.head_shift = headShift(clicked, e.shoulder_shift, p.stance, e.head_over_shoulders);
  }
  const LengthPrior thigh{proportions.hip_height_ratio - proportions.knee_height_ratio,
                          p.leg_relative_spread};
  const LengthPrior shank{proportions.knee_height_ratio - proportions.ankle_height_ratio,
                          p.leg_relative_spread};
  e.thigh = estimatePair(
      hipsOf(shifted(clicked, e.shoulder_shift), e.stature.length, p.hip_centre_sigma_m, proportions),
      clicked.knee, priorOf(thigh, e.stature), options);
  e.shank = estimatePair(clicked.knee, e.ankle, priorOf(shank, e.stature), options);
  return e;
}

ik::CalibrationJoints withEstimatedLengths(const ik::CalibrationJoints& as_clicked,
                                           const SegmentEstimates& e) {
  ik::CalibrationJoints clicked = as_clicked;
  for (int s = 0; s < 2; ++s) {
    const Eigen::Vector3d& d = e.shoulder_shift[static_cast<std::size_t>(s)];
    (s == 0 ? clicked.shoulder_left_W : clicked.shoulder_right_W) += d;
    (s == 0 ? clicked.elbow_left_W : clicked.elbow_right_W) += d;
    (s == 0 ? clicked.wrist_left_W : clicked.wrist_right_W) += d;
  }
  const Eigen::Vector3d both = 0.5 * (e.shoulder_shift[0] + e.shoulder_shift[1]);
  if (clicked.head_W) *clicked.head_W += both + e.head_shift;
  if (clicked.back_W) *clicked.back_W += both;
  ik::CalibrationJoints out = clicked;
  const Eigen::Vector3d mid = 0.5 * (clicked.shoulder_left_W + clicked.shoulder_right_W);
  const Eigen::Vector3d across = clicked.shoulder_left_W - clicked.shoulder_right_W;
  const Eigen::Vector3d left =
      across.norm() > 1e-9 ? Eigen::Vector3d(across.normalized()) : Eigen::Vector3d::UnitY();
  auto along = [](const Eigen::Vector3d& from, const Eigen::Vector3d& to, const Eigen::Vector3d& origin,
                  double length) {
    const Eigen::Vector3d d = to - from;
    return d.norm() > 1e-9 ? Eigen::Vector3d(origin + length * d.normalized()) : to;
  };
  out.shoulder_left_W = mid + 0.5 * e.shoulder_width.length * left;
  out.shoulder_right_W = mid - 0.5 * e.shoulder_width.length * left;
  out.elbow_left_W =
      along(clicked.shoulder_left_W, clicked.elbow_left_W, out.shoulder_left_W, e.upper_arm.fused[0].length);
  out.elbow_right_W = along(clicked.shoulder_right_W, clicked.elbow_right_W, out.shoulder_right_W,
                            e.upper_arm.fused[1].length);
  out.wrist_left_W =
      along(clicked.elbow_left_W, clicked.wrist_left_W, out.elbow_left_W, e.forearm.fused[0].length);
  out.wrist_right_W =
      along(clicked.elbow_right_W, clicked.wrist_right_W, out.elbow_right_W, e.forearm.fused[1].length);
  // The estimated stature, so that ik::buildSkeleton does not take it from the head click again
  // (the erect proportions alone: relaxed_stance_ratio).
  if (!out.subject_height) out.subject_height = e.stature.length;
  for (int s = 0; s < 2; ++s) {
    if (e.ankle[s] && out.ankle_W[s]) out.ankle_W[s] = e.ankle[s]->p_W;
    if (e.thigh.present[s]) out.thigh_length[s] = e.thigh.fused[s].length;
    if (e.shank.present[s]) out.shank_length[s] = e.shank.fused[s].length;
  }
  return out;
}

}  // namespace reachlab::pipeline
