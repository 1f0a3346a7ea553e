// A careful operator calibrating the skeleton on the synthetic performer as a user does on a
// person: on a frame of the clip itself (whatever the stance), clicking each visible joint in
// both views with the pixel error of a real click, through the same SkeletonClicks path as the
// GUI's calibration step (triangulation, the ray-miss check, ik::buildSkeleton). The clicks are
// the only place the evaluation's solvers learn anything from the ground truth.
#pragma once

#include <cstdint>
#include <optional>
#include <string>

#include "reachlab/ik/skeleton.h"
#include "reachlab/pipeline/calibration/skeleton_clicks.h"
#include "reachlab/pipeline/sources/stereo_frame.h"

namespace reachlab::pipeline {

class SyntheticSource;

// The default click error (kDefaultClickNoisePx, defaultClickNoisePx) is in
// calibration/segment_estimate.h, beside the estimator that models it.

struct OperatorOptions {
  std::int64_t frame = 0;  // the frame of the clip the operator clicks on (0: the first with the person)
  // Instead: the performer standing in its calibration posture before the clip (symmetric,
  // straight arms along the body: the paper's protocol, for reproducing its Table 2).
  bool on_calibration_posture = false;
  // Per axis, each click, image pixels; negative: defaultClickNoisePx of the rig's images.
  double click_noise_px = kClickNoiseForImage;
  std::uint64_t seed = 1;  // of the click errors: the same seed, the same clicks
  // Diagnosis: the skeleton's lengths straight from the clicked points (no click-noise model,
  // prior or left/right pooling; the behaviour before segment_estimate.h). Otherwise the
  // estimator is told the click noise used here, as an operator's tool knows its precision.
  bool clicked_lengths = false;
  // The operator types the subject's measured stature into the step's "Subject height" field
  // (as an engineer who measured the person does): the value typed, metres. Absent: no height is
  // typed and the head click's height gives it (AnthropometricPriors::relaxed_stance_ratio). The
  // priors of the segment lengths then scale with the typed stature instead of that estimate.
  std::optional<double> typed_height_m;
  // On a synthetic source: type the performer's true height plus a Gaussian error of this SD
  // (metres, drawn from `seed`), as typed_height_m; negative: none typed.
  double typed_height_sd_m = -1.0;
};

struct OperatorCalibration {
  SkeletonClicks clicks;  // as the GUI step would hold them (toJson() saves them)
  ik::CalibrationJoints joints;
  ik::Skeleton skeleton;
  OperatorOptions options;          // how it was clicked
  double click_noise_px = 0.0;      // the noise used (options' or the image size's default)
  int clicks_made = 0;              // mouse clicks, the refused ones included
  int clicks_refused = 0;           // second clicks whose viewing rays missed the first one's
  int sessions_redone = 0;          // skeletons the step refused (arms unequal, ...) and clicked again
  double click_error_rms_px = 0.0;  // of the accepted clicks against the true projections
};

// Clicks every joint SkeletonClicks asks for except the back (inside the body, nothing to aim
// at; buildSkeleton places it from the proportions) at its true projection in `truth` plus a
// Gaussian error of `click_noise_px` per axis. A refused second click is clicked again with a
// new error, as the window asks; a skeleton the step refuses (buildSkeleton: implausible or
// unequal arm segments) is clicked again from the start, as an operator who reads the reason
// would. No height is typed in unless options.typed_height_m says so: it comes from the head click. The
// skeleton rests standing (standingSkeleton), or as clicked on the calibration posture (the paper's
// protocol). Throws std::runtime_error with buildSkeleton's reason when 200 sessions give no skeleton,
// std::invalid_argument when the noise is not a number.
OperatorCalibration clickCalibration(const StereoCalibration& rig, const GroundTruth& truth,
                                     const OperatorOptions& options);

// The same on a synthetic source's frame options.frame, counted from the first frame with the
// performer (after an empty-room start), its pose at that time, not rendered; or on its
// calibration posture. Throws std::invalid_argument when the frame is past the end.
OperatorCalibration clickCalibration(const SyntheticSource& source, const OperatorOptions& options);

// "clicked on frame N of the clip (... click noise x px per axis, seed S ...)" for reports.
std::string describe(const OperatorCalibration& calibration);

}  // namespace reachlab::pipeline
