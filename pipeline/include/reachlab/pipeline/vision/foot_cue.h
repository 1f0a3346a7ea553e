// The silhouette foot cue: where each foot stands, from the bottom of the silhouette. The
// legged PIK (ik::BodyLayout::Pelvis) stands on foot goals; without them its feet stay where
// the calibration clicked them, so a step, a changed stance or a turn of the feet cannot be
// followed (issue 17). No skin marks a shoe, but a foot is the lowest part of the silhouette
// near where it was: in each view, in a window about the foot's last place, the lowest
// silhouette pixels are the toe's front edge (the cameras look at the subject from the front
// and above). The two views' toe points triangulate into the toe in 3D; a toe near the floor
// is planted. The ankle, the solvers' foot joint, lies behind the toe by a share of the stature
// (anthropometric: foot length 0.15 of stature, the ankle a fifth of it in front of the heel)
// and at the skeleton's clicked ankle height above the toe. Where the subject stands as clicked
// when tracking starts (the first frame after reset), the offset is learned instead: the silhouette's
// lowest points are not the toe's tip but a contour each camera sees from its side (measured
// 5 cm behind the tip and 1.5-4.5 cm outward, differently per foot).
// A heel raised on planted toes (tiptoe) leaves the toe's edge where it was; what shows it is
// the body standing higher than its legs allow on flat feet: a head measured above the
// skeleton's standing head by more than the straight legs' slack and the settings' threshold
// raises every planted foot's ankle by the excess, turned about the ball of the foot (the
// forefoot is then the foot's support).
#pragma once

#include <Eigen/Core>
#include <array>
#include <opencv2/core.hpp>
#include <optional>
#include <vector>

#include "reachlab/ik/goals.h"
#include "reachlab/ik/skeleton.h"
#include "reachlab/pipeline/calibration/stereo_calibration.h"
#include "reachlab/pipeline/settings/pipeline_settings.h"
#include "reachlab/pipeline/vision/vision_result.h"

namespace reachlab::pipeline {

struct FootCueResult {
  bool found = false;    // measured this frame (or held over a short gap): a goal
  bool planted = false;  // the toe on the floor
  Eigen::Vector3d ankle_W = Eigen::Vector3d::Zero();  // smoothed ankle (raised with the heel), world, metres
  double heel_lift = 0.0;                             // radians about the ball (ik::FootGoal::heel_lift)
  Eigen::Vector3d toe_W = Eigen::Vector3d::Zero();    // this frame's triangulated toe
  std::array<cv::Point2d, 2> toe_px{};                // the toe points found in [left, right]
  std::array<bool, 2> seen{};                         // a toe point was found in that view
};

class FootCue {
 public:
  void configure(const FootCueSettings& settings) { m_settings = settings; }
  // Forgets the feet's places: the next process() searches about `start_ankles_W` (by ik::Side).
  void reset();
  // `silhouettes`: CV_8U masks (non-zero = subject) of [left, right]; `hand_boxes`: the skin
  // blobs of each view, whose pixels are never a foot (a hand picking from the floor);
  // `prior_ankles_W`: where the solvers had the ankles, used until a foot has been found;
  // `head_W`: this frame's head goal (absent: no heel lift is inferred). No allocation.
  void process(const std::array<const cv::Mat*, 2>& silhouettes,
               const std::array<const std::vector<SkinBlob>*, 2>& blobs, const StereoCalibration& calibration,
               const ik::Skeleton& skeleton, const std::array<Eigen::Vector3d, 2>& prior_ankles_W,
               const std::optional<Eigen::Vector3d>& head_W);
  const FootCueResult& result(int side) const { return m_result[side]; }

 private:
  FootCueSettings m_settings;
  std::array<FootCueResult, 2> m_result{};
  std::array<bool, 2> m_tracking{};
  std::array<int, 2> m_frames_unseen{};
  // The ankle relative to the toe this subject's shoes and these cameras give (along the
  // forward, along the left), learned on the first frame after reset() from the skeleton's
  // clicked ankles, when the toe lies where the anthropometric offset expects it.
  std::array<Eigen::Vector2d, 2> m_ankle_from_toe{};
  std::array<bool, 2> m_offset_learned{};
  Eigen::Vector3d m_forward = Eigen::Vector3d::UnitX();  // the feet's forward, horizontal, unit
  bool m_have_forward = false;                           // m_forward measured from the toes
  std::array<bool, 2> m_was_planted{};
  // The tracked ankles as if the heels were down (where the toes are searched from).
  std::array<Eigen::Vector3d, 2> m_flat_ankle_W{};
  bool m_heels_up = false;  // the head stood above the flat-footed ceiling (with hysteresis)

  // How far the head stands above the highest a flat-footed, straight-legged stance of the
  // skeleton puts it, metres (negative below); 0 without a head goal.
  double headAboveFlatStance(const ik::Skeleton& skeleton,
                             const std::optional<Eigen::Vector3d>& head_W) const;
  // The results' ankles and heel lifts from the flat ankles and the head.
  void raiseHeels(const ik::Skeleton& skeleton, const std::optional<Eigen::Vector3d>& head_W);

  // This frame's toe of side `s` searched about `expected` (both sides', world), into m_result.
  bool measureToe(int s, const std::array<const cv::Mat*, 2>& silhouettes,
                  const std::array<const std::vector<SkinBlob>*, 2>& blobs,
                  const StereoCalibration& calibration, const std::array<Eigen::Vector3d, 2>& expected);
};

// The Vision stage's hook: fills the views' toe overlays, and the goals' foot_left / foot_right
// (the ankle and whether it is planted) when found.
void cueFeet(FootCue& cue, const std::array<const cv::Mat*, 2>& silhouettes,
             const std::array<const std::vector<SkinBlob>*, 2>& blobs, const StereoCalibration& calibration,
             const ik::Skeleton& skeleton, const std::array<Eigen::Vector3d, 2>& prior_ankles_W,
             VisionResult& out, ik::EffectorGoals& goals);  // reads goals.head_W

}  // namespace reachlab::pipeline
