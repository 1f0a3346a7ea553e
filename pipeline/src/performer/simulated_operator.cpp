#include "reachlab/pipeline/performer/simulated_operator.h"

#include <cmath>
#include <cstdio>
#include <random>
#include <stdexcept>

#include "reachlab/pipeline/performer/synthetic_source.h"

namespace reachlab::pipeline {
namespace {

// Standard normal numbers from the portable 64-bit Mersenne Twister (Box-Muller), so a seed
// gives the same clicks with any standard library.
class ClickError {
 public:
  explicit ClickError(std::uint64_t seed) : m_engine(seed) {}
  cv::Point2d next(double sigma) {
    if (sigma <= 0.0) return {0.0, 0.0};
    const double u1 = uniform(), u2 = uniform();
    const double r = sigma * std::sqrt(-2.0 * std::log(u1));
    return {r * std::cos(2.0 * M_PI * u2), r * std::sin(2.0 * M_PI * u2)};
  }

 private:
  double uniform() {  // (0, 1]
    return (static_cast<double>(m_engine() >> 11) + 1.0) * (1.0 / 9007199254740992.0);
  }
  std::mt19937_64 m_engine;
};

constexpr int kMaxAttempts = 50;  // second clicks of a joint; a person would redo it long before
// Whole click sessions until the step accepts the skeleton. Generous: on a stance whose forearms
// point at the cameras (imaginary-box) a click's depth error (~6 cm at 2.5 m for 1.36 px) makes
// most sessions' forearms unequal; the count of sessions redone is reported.
constexpr int kMaxSessions = 200;

// One session: every joint but the back, the first view then the second until accepted.
void clickJoints(const GroundTruth& truth, double noise_px, ClickError& error, OperatorCalibration& out) {
  double squared = 0.0;
  int accepted_clicks = 0;
  for (int i = 0; i < kClickJointCount; ++i) {
    const auto joint = static_cast<ClickJoint>(i);
    out.clicks.select(joint);
    if (joint == ClickJoint::Back) {
      out.clicks.skip();
      continue;
    }
    const std::size_t k = ik::index(toIkJoint(joint));
    const cv::Point2d left = truth.left_px[k] + error.next(noise_px);
    out.clicks.click(StereoSide::Left, left);
    ++out.clicks_made;
    bool done = false;
    for (int attempt = 0; attempt < kMaxAttempts && !done; ++attempt) {
      const cv::Point2d right = truth.right_px[k] + error.next(noise_px);
      ++out.clicks_made;
      done = out.clicks.click(StereoSide::Right, right).kind == ClickOutcome::Kind::Accepted;
      if (!done) {
        ++out.clicks_refused;
        continue;
      }
      squared +=
          std::pow(cv::norm(left - truth.left_px[k]), 2) + std::pow(cv::norm(right - truth.right_px[k]), 2);
      accepted_clicks += 2;
    }
    if (!done)
      throw std::runtime_error("calibration clicks: the " + clickJointLabel(joint) + " was refused " +
                               std::to_string(kMaxAttempts) + " times (click noise " +
                               std::to_string(noise_px) + " px is too large for the rig)");
  }
  // Per click of the last session (the one whose skeleton is used), as distance in pixels.
  out.click_error_rms_px = accepted_clicks ? std::sqrt(squared / accepted_clicks) : 0.0;
}

}  // namespace

OperatorCalibration clickCalibration(const StereoCalibration& rig, const GroundTruth& truth,
                                     const OperatorOptions& options) {
  if (!std::isfinite(options.click_noise_px))
    throw std::invalid_argument("click noise must be a number of pixels (negative: the default)");
  OperatorCalibration out;
  out.options = options;
  out.click_noise_px =
      options.click_noise_px < 0.0 ? defaultClickNoisePx(rig.image_size) : options.click_noise_px;
  const RestPosture rest = options.on_calibration_posture ? RestPosture::AsClicked : RestPosture::Standing;
  ClickError error(options.seed);
  std::string refusal;
  for (int session = 0; session < kMaxSessions; ++session) {
    // A skeleton the step refuses (arms of implausible or unequal lengths) is clicked again.
    if (session > 0) ++out.sessions_redone;
    out.clicks = SkeletonClicks(rig);
    out.clicks.estimation.enabled = !options.clicked_lengths;
    out.clicks.estimation.click_sigma_px = out.click_noise_px;
    clickJoints(truth, out.click_noise_px, error, out);
    out.clicks.subject_height = options.typed_height_m;
    const ik::SkeletonResult built = out.clicks.buildSkeleton({}, rest);
    if (built.skeleton) {
      out.skeleton = *built.skeleton;
      out.joints = *out.clicks.calibrationJoints();
      return out;
    }
    refusal = built.error;
  }
  throw std::runtime_error("calibration clicks on frame " + std::to_string(options.frame) +
                           " give no skeleton in " + std::to_string(kMaxSessions) + " tries (click noise " +
                           std::to_string(out.click_noise_px) + " px): " + refusal);
}

OperatorCalibration clickCalibration(const SyntheticSource& source, const OperatorOptions& options) {
  OperatorOptions typed = options;
  if (!typed.typed_height_m && !(typed.typed_height_sd_m < 0.0)) {  // NaN: refused below
    if (!std::isfinite(typed.typed_height_sd_m))
      throw std::invalid_argument("the typed height's error must be a number of metres");
    // Its own stream of the seed (the clicks keep theirs): the same seed, the same typed value.
    ClickError measurement(options.seed ^ 0x5354415455524531ULL);
    typed.typed_height_m = source.model().height + measurement.next(typed.typed_height_sd_m).x;
  }
  if (typed.on_calibration_posture)
    return clickCalibration(
        source.rig(), groundTruthOf(source.model(), calibrationPose(source.model()), source.rig()), typed);
  return clickCalibration(source.rig(), source.truthAtFrame(source.emptyFrameCount() + typed.frame), typed);
}

std::string describe(const OperatorCalibration& c) {
  char where[96];
  if (c.options.on_calibration_posture)
    std::snprintf(where, sizeof where, "the performer's calibration posture (the paper's protocol)");
  else
    std::snprintf(where, sizeof where, "frame %lld of the clip", static_cast<long long>(c.options.frame));
  const char* lengths =
      c.options.clicked_lengths
          ? "lengths straight from the clicked points"
          : "lengths estimated (click noise through the triangulation, left/right pooled when they "
            "agree, fused with the stature's anthropometric prior)";
  char height[128] = "no height typed in";
  if (c.options.typed_height_m && c.options.typed_height_sd_m >= 0.0)
    std::snprintf(height, sizeof height, "height typed in: %.4f m (the true one with an error of SD %.1f mm)",
                  *c.options.typed_height_m, 1e3 * c.options.typed_height_sd_m);
  else if (c.options.typed_height_m)
    std::snprintf(height, sizeof height, "height typed in: %.4f m", *c.options.typed_height_m);
  char text[1000];
  std::snprintf(
      text, sizeof text,
      "clicked on %s (shoulders, elbows, wrists, head, knees and ankles in both views, back skipped, %s; "
      "click noise %.2f px per axis, seed %llu: %d clicks, %d refused, %d skeletons "
      "refused and clicked again, %.2f px RMS) through SkeletonClicks, %s, resting %s",
      where, height, c.click_noise_px, static_cast<unsigned long long>(c.options.seed), c.clicks_made,
      c.clicks_refused, c.sessions_redone, c.click_error_rms_px, lengths,
      c.options.on_calibration_posture ? "as clicked" : "standing (arms hanging at the skeleton's lengths)");
  return text;
}

}  // namespace reachlab::pipeline
