// The skeleton's arm segment lengths and shoulder width from clicked joints, the way a length is
// estimated from noisy measurements: each click's pixel error propagated through the
// triangulation to a 3D covariance per joint (at 2.5 m one pixel of disparity is ~3 cm of depth,
// so the uncertainty lies mostly along the viewing rays), each length corrected for the bias a
// noisy distance has (it comes out long) and given its standard deviation, left and right pooled
// when they agree within their uncertainty, then fused with an anthropometric prior: the segment
// as a proportion of the stature (which the head click's height gives well) with the
// population's spread. A length the clicks measure well (a segment across the viewing rays, exact
// clicks) keeps its measurement; one they measure badly (along the rays) leans on the prior.
#pragma once

#include <Eigen/Core>
#include <array>
#include <optional>

#include "reachlab/ik/skeleton.h"
#include "reachlab/pipeline/calibration/stereo_calibration.h"

namespace reachlab::pipeline {

// Standard deviation, per image axis, of a careful click on a 640x480 view in the GUI's
// skeleton step at the calibration window's size: measured by tests/widgets/
// click_precision_test.cpp (mouse clicks through the window within a screen pixel of each
// joint; each view shows the image at 1 screen pixel per 1.59 image pixels there).
inline constexpr double kDefaultClickNoisePx = 1.36;
// The same careful click on an image of another size: the step fits each image into a view of
// the same size on the screen, so the error in image pixels scales with the image width.
double defaultClickNoisePx(const cv::Size& image_size);
// A click noise meaning "the default for the image size".
inline constexpr double kClickNoiseForImage = -1.0;

// A triangulated click with its uncertainty (world frame, metres; covariance in m²).
struct ClickedPoint {
  Eigen::Vector3d p_W = Eigen::Vector3d::Zero();
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();
};

// The triangulation of the two clicks with the covariance that an independent error of
// `click_sigma_px` per image axis in each click gives it (first order, through a numerical
// Jacobian of triangulate()). nullopt when the clicks do not triangulate.
std::optional<ClickedPoint> clickedPoint(const StereoCalibration& calib, const cv::Point2d& left_px,
                                         const cv::Point2d& right_px, double click_sigma_px);

struct LengthEstimate {
  double length = 0.0;  // metres
  double sigma = 0.0;   // standard deviation, metres
};

// |b - a| with the second-order bias of a noisy distance removed (E|d + e| = |d| + tr(P Σ)/2|d|,
// P the projection across the segment) and its standard deviation (along-segment variance plus
// the second-order term tr((P Σ)²)/2|d|²). The two joints' errors are taken as independent.
LengthEstimate measuredLength(const ClickedPoint& a, const ClickedPoint& b);

// A segment's prior: mean fraction × stature + offset, standard deviation relative_spread ×
// fraction × stature (the population's spread of the segment), plus the stature's own
// uncertainty times the fraction.
struct LengthPrior {
  double fraction = 0.0;
  double relative_spread = 0.0;
  double offset_m = 0.0;
};

// Proportions of Drillis & Contini (1966) as drawn in Winter (2009), Fig. 4.1 (upper arm 0.186 H,
// forearm 0.146 H, biacromial breadth 0.259 H; the skeleton's shoulder joints lie 3 cm inside the
// acromia), the same source and values as resources/anthropometry.json's manikins. Spreads: the
// population standard deviation of the segment in ANSUR II (Gordon et al. 2014, the stature
// source of that file), 5th-95th percentile range / 3.29, relative to the mean, the larger of
// women and men: acromion-radiale length 5.6 % (women 31.1 cm, 28.3-34.0; men 33.5, 30.7-36.5),
// radiale-stylion length 6.3 % (24.1, 21.8-26.8; 26.8, 24.4-29.5), biacromial breadth 5.2 %
// (36.5, 33.5-39.6; 41.6, 38.4-44.7). The spread of the whole population is an upper bound of
// the spread at a known stature, so the prior is on the weak side.
// The legs: thigh and shank as ik::SkeletonOptions' joint-centre heights (hip 0.500 H, knee
// 0.285 H, ankle 0.039 H: the same Drillis & Contini figure), spread 5.8 % (ANSUR II knee height
// at mid-patella, women 44.9 cm, 40.8-49.3; men 48.8, 44.3-53.6; the survey has no thigh between
// joint centres, so the thigh is given the same relative spread). The ankle of a foot on the
// floor lies at 0.039 H, spread 6 mm (ANSUR II lateral malleolus height, men 7.3 cm, 6.4-8.3).
// The stance of the calibration frame, which the skeleton step asks to be upright and symmetric,
// facing the cameras. A click's depth along the viewing ray is uncertain by ~6 cm at 2.5 m (1.36
// px), so the shoulder clicks alone put the standing trunk up to 9 cm in front of or behind the
// ankles (20 click seeds on squat-pick's stance: 39 mm RMS; the ankles themselves, held by the
// floor, within 13 mm) and turn the shoulder line up to 17 degrees; the rest posture, the
// standing CoM over the feet and every posture after it inherit both (squat-pick's pelvis 134-168
// mm RMS, the shoulders 48-67 mm on every clip, on the worst seeds). Three priors, combined with the
// clicks along their uncertainty (as the ankle on the floor):
// - the trunk over the feet: a person standing at ease holds the shoulder joints nearly over the
//   ankles (the lateral plumb line of the standing posture runs through the shoulder, hip, knee and
//   ankle joints, Kendall et al., Muscles: Testing and Function; its landmarks vary between people
//   more than that "standard posture" says, Barra-López 2024, J Rehabil Med 56:41899): the
//   mid-shoulder over the mid-ankle, SD 3 cm, along the subject's forward. The mean chosen on the
//   tuning subset among 0, 1 and 2 cm in front (the literature's "slightly in front"), PIK5 and
//   analytic mean of the nine columns over 10 click seeds: 20.65 / 21.70, 20.84 / 22.27, 21.57 /
//   23.24 mm (25.76 / 28.93 without the priors); held out 2 cm would have been best
//   (docs/results-history.md);
// - facing the cameras, as the step asks: the shoulder line across the cameras' viewing
//   direction, SD 10 degrees (a judgment: a person asked to face the cameras);
// - the head over the shoulders: the clicked head's depth is as uncertain as a shoulder's, and the
//   skeleton's neck -> head segment is its distance from the mid-shoulder point, so a depth
//   difference of the two clicks made it long (7.5 cm by 13 mm, 13 cm by 38) and every posture
//   hung the shoulders that much under the head goal (click seeds 5 and 9 of the suite: 26 / 38 mm). The head
//   centre stands over the mid-shoulder point (the plumb line through the ear and the acromion; the head's
//   centre a little in front of the ear), head_forward_m in front, SD head_sigma_m per horizontal axis (3 cm,
//   as the trunk's; not swept). The mean chosen on the tuning subset among 0, 1 and 2 cm, PIK5 and analytic
//   mean of the nine columns over 10 click seeds: 19.60 / 20.07, 19.58 / 20.03, 19.54 / 20.00 mm (20.65
//   / 21.70 without the head prior; docs/results-history.md).
// A clicked stance further than 3 SDs from a prior (a clear lean, turn or forward head) keeps its
// clicks there. A sigma of 0 turns a prior off.
struct StancePriors {
  double forward_m = 0.0;
  double forward_sigma_m = 0.03;
  double square_sigma_rad = 0.1745;  // 10 degrees
  double head_forward_m = 0.02;
  double head_sigma_m = 0.03;
};

struct AnthropometricPriors {
  // The stature from a clicked head (or shoulders) when none is typed in: the proportions are of
  // the erect stature a stadiometer measures, and a person standing at ease for the clicks is 1-1.5 %
  // shorter (Flügel et al. 1988, as cited by the German KAN's guide to body dimensions), so the
  // clicked height is taken as this fraction of the proportions' one. Over click seeds the
  // statures from the clicks came out 23.6 mm (1.35 %) short on every clip, the CMU person's too,
  // and every segment prior scaled from them short with them (an arm 9 mm). Chosen on the tuning
  // subset among 1, 0.99, 0.985 and 0.98 (docs/results-history.md, "The clicked person stands at
  // ease"). A typed height is the erect stature as measured and is used as typed.
  double relaxed_stance_ratio = 0.99;
  LengthPrior upper_arm{0.186, 0.056, 0.0};
  LengthPrior forearm{0.146, 0.063, 0.0};
  LengthPrior shoulder_width{0.259, 0.052, -0.06};
  double leg_relative_spread = 0.058;
  // The hip joint centres are not clicked: buildSkeleton places them from the back joint by the
  // proportions, so a thigh measured from them to a clicked knee carries that model's error too,
  // standard deviation per axis, metres. Without it a thigh from exact clicks was "measured" to
  // the millimetre however far the person's pelvis was from the model's: a mid-stride calibration
  // frame (CMU 12_01's first) gave thighs 1.154 apart, which ik::buildSkeleton refuses (over
  // 1.15), instead of pooling them and leaning on the prior. 2 cm is a judgment, not swept:
  // hip-centre prediction from pelvic landmarks is reported 1-3 cm off against imaging
  // (Harrington et al. 2007, J Biomech 40:595), and these hips have no pelvic landmark at all.
  double hip_centre_sigma_m = 0.02;
  double ankle_height_sigma_m = 0.006;
  StancePriors stance;
};

struct SegmentEstimationOptions {
  bool enabled = true;  // false: the lengths straight from the clicked points (no noise model)
  // The operator's click error per image axis; kClickNoiseForImage: defaultClickNoisePx.
  double click_sigma_px = kClickNoiseForImage;
  bool use_prior = true;
  // Left and right measured lengths are pooled into one when they differ by at most this many
  // standard deviations of their difference (a two-sided 95 % test: a person whose arms differ
  // more than the clicks can explain keeps two lengths).
  double symmetry_z = 1.96;
  AnthropometricPriors priors;
};

// A left/right pair (ik::Side index).
struct PairEstimate {
  std::array<LengthEstimate, 2> clicked{};   // straight from the clicked points, no correction
  std::array<LengthEstimate, 2> measured{};  // bias-corrected, with the clicks' uncertainty
  std::array<LengthEstimate, 2> fused{};     // what the skeleton uses
  bool pooled = false;                       // one length for both sides
  std::array<bool, 2> present{true, true};   // legs: the side's segment was clicked
};

struct SegmentEstimates {
  PairEstimate upper_arm, forearm;
  PairEstimate thigh, shank;  // present where the knee (and for the shank the ankle) is clicked
  // A clicked ankle moved along its uncertainty to the floor prior's height when the click is
  // consistent with a foot on the floor (within 3 SDs; a lifted foot or heel keeps its click).
  std::array<std::optional<ClickedPoint>, 2> ankle;
  std::array<bool, 2> ankle_on_floor{};
  LengthEstimate shoulder_width_clicked, shoulder_width_measured, shoulder_width;
  LengthEstimate stature;  // what the priors scale with: typed in, or from the head / shoulders
  // What the stance priors move each clicked shoulder by (ik::Side index; its elbow and wrist
  // with it, the head and a clicked back by the mean), horizontally and mostly along the viewing
  // rays, metres; which of the two priors were used (none without both ankles for the first, or
  // when the clicks are a clear lean or turn).
  std::array<Eigen::Vector3d, 2> shoulder_shift = {Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()};
  bool trunk_over_feet = false;
  bool shoulders_square = false;
  // What the head prior moves the clicked head by (after the shoulders' mean shift), horizontally,
  // and whether it was used (a head clicked; not a clear forward head).
  Eigen::Vector3d head_shift = Eigen::Vector3d::Zero();
  bool head_over_shoulders = false;
};

// The clicked joints (ik::Side index): the arms, and the optional head, back, knees and ankles.
struct ClickedJoints {
  std::array<ClickedPoint, 2> shoulder, elbow, wrist;
  std::optional<ClickedPoint> head, back;
  std::array<std::optional<ClickedPoint>, 2> knee, ankle;
  std::optional<double> typed_height;  // metres, exact
};

// The estimates above. The stature is the typed height, else the head click's height over
// priors.relaxed_stance_ratio x proportions' head_centre_height_ratio, else the mid-shoulder
// height over relaxed_stance_ratio x mid_shoulder_height_ratio, each with the click's vertical SD.
SegmentEstimates estimateSegments(const ClickedJoints& clicked, const SegmentEstimationOptions& options,
                                  const ik::SkeletonOptions& proportions = {});

// The clicked joints moved by the stance priors (shoulder_shift) and to the estimated lengths along
// their clicked directions: the
// shoulders symmetric about their clicked mid-point, each elbow along shoulder → clicked elbow,
// each wrist along elbow → clicked wrist; the ankles on the floor where the estimate put them,
// the thigh and shank lengths given to ik::buildSkeleton (which bends the rest knee toward the
// clicked one), the estimated stature as the subject height (unless one was typed). Everything
// else as clicked.
ik::CalibrationJoints withEstimatedLengths(const ik::CalibrationJoints& clicked, const SegmentEstimates& e);

}  // namespace reachlab::pipeline
