// The silhouette hip band: how far forward the pelvis stands, from the sides of the hips. The
// silhouettes' centroid gives the CoG's depth only from the disparity of two image areas that
// are not views of one point: 2-6 cm off (docs/results-history.md), so both solvers mostly
// ignore the CoG's depth and cannot follow a lean over the feet (overhead-tiptoe's hips 17 cm
// forward) or a bow's hips going back. A silhouette's side edge is a view of nearly one point:
// each camera's ray grazes the body where its cross-section is widest, and for a baseline small
// against the distance the two grazing points almost coincide, so the two views' edges of one
// image row triangulate to the body's side at about its mid-depth. In a band of rows from the
// hip joints up (the last posture's hips say where), the run of subject pixels about the
// pelvis's centre gives its two sides; their mean depth is the pelvis's. An arm hanging at the
// side makes the edge its own: a row where an arm (shoulder, elbow, wrist, hand) passes near
// either edge in either view is left out. An arm or a thigh that touches the hips widens the
// run: rows wider or narrower than the hip width learned on the first frames (the subject
// standing as clicked) are left out too, and a band with too few
// rows keeps the last pelvis for a few frames (an arm swinging past), then gives no goal (both
// solvers then balance as without it).
#pragma once

#include <Eigen/Core>
#include <array>
#include <opencv2/core.hpp>

#include "reachlab/pipeline/calibration/stereo_calibration.h"
#include "reachlab/pipeline/settings/pipeline_settings.h"

namespace reachlab::pipeline {

// One arm as the band sees it (world, metres): the joints an arm passes through, shoulder to hand.
struct HipBandArm {
  std::array<Eigen::Vector3d, 4> joint_W{};  // shoulder, elbow, wrist, fingertips
  bool known = false;                        // false: the arm is not checked
};

struct HipBandResult {
  bool found = false;  // enough rows of the hip width this frame (or held over a short gap): a goal
  bool held = false;   // found: the last pelvis kept over a gap
  // The pelvis's sides' mid-point (world, metres): depth (x) and lateral (y) from the edges, z
  // the band's middle.
  Eigen::Vector3d p_W = Eigen::Vector3d::Zero();
  double width_m = 0.0;  // the accepted rows' median width between the two sides
  int rows = 0;          // rows accepted
  // The band's middle accepted row's two edges (left, right in the image) per view, pixels.
  std::array<std::array<cv::Point2d, 2>, 2> edge_px{};
};

class HipBandCue {
 public:
  void configure(const HipBandSettings& settings) { m_settings = settings; }
  // Forgets the learned hip width: the next learn_frames frames learn it again.
  void reset();
  // `silhouettes`: CV_8U masks (non-zero = subject) of [left, right]; `hips_W`: the last posture's
  // hip joints (by ik::Side), where the band starts; `subject_height` in metres. No allocation.
  // `arms` by ik::Side: rows where one passes near an edge are left out.
  const HipBandResult& process(const std::array<const cv::Mat*, 2>& silhouettes,
                               const StereoCalibration& calibration,
                               const std::array<Eigen::Vector3d, 2>& hips_W,
                               const std::array<HipBandArm, 2>& arms, double subject_height);
  const HipBandResult& result() const { return m_result; }
  // The hip width the rows are compared with (metres), 0 until learned.
  double learnedWidth() const { return m_width; }

 private:
  HipBandSettings m_settings;
  HipBandResult m_result;
  double m_width = 0.0;
  std::array<double, 64> m_learned{};  // per learning frame, its rows' median width
  int m_learned_count = 0;
  int m_frames_unseen = 0;
  std::array<double, kMaxHipBandRows> m_depth{}, m_lateral{}, m_row_width{};
  std::array<std::array<std::array<cv::Point2d, 2>, 2>, kMaxHipBandRows> m_row_px{};
  // This frame's arms in each view: kArmSamples points along each arm, and its clearance, px.
  static constexpr int kArmSamples = 24;
  std::array<std::array<std::array<cv::Point2d, kArmSamples>, 2>, 2> m_arm_px{};  // [view][side]
  std::array<std::array<bool, 2>, 2> m_arm_seen{};
  std::array<double, 2> m_arm_radius_px{};  // [view]
  // Whether an arm of view `view` passes within its radius of column x on row y.
  bool armNear(int view, double x, int y) const;
};

}  // namespace reachlab::pipeline
