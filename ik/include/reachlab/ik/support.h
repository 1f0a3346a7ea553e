// Where the body stands: the feet both solvers keep between frames (from the foot goals), the
// support polygon of the planted feet and the balance target inside it. Shared so that the
// analytic and the numeric IK balance over the same support.
#pragma once

#include <Eigen/Core>
#include <array>
#include <optional>

#include "reachlab/ik/goals.h"
#include "reachlab/ik/skeleton.h"

namespace reachlab::ik {

// The feet as a solver knows them: the last foot goal per side (the calibration stance until
// the first), whether each is planted, and their headings. Indexed by Side. No allocation.
struct FeetState {
  std::array<Eigen::Vector3d, 2> ankle_W{};
  std::array<bool, 2> planted{true, true};
  std::array<double, 2> yaw{};        // radians about +z, 0 = the calibration forward
  std::array<double, 2> heel_lift{};  // radians, the heel raised about the ball (FootGoal)
  // The pelvis heading the feet imply (radians about +z, relative to the calibration): the
  // mean of the feet's yaws when the goals give them, else the turn of the line between the
  // ankles from its calibration direction, within ±kMaxPelvisYaw.
  double pelvis_yaw = 0.0;

  static FeetState standing(const Skeleton& skeleton);
  // Whether foot `side` (by Side) carries the body: planted, or either when neither is.
  bool supports(int side) const { return planted[side] || !(planted[0] || planted[1]); }
  // Takes the present foot goals (absent ones keep their foot where it was).
  void update(const Skeleton& skeleton, const EffectorGoals& goals);
};
inline constexpr double kMaxPelvisYaw = 1.05;  // 60 degrees

// A foot on the floor, seen from above: heel 0.036 H behind the ankle, toes 0.116 H ahead of it
// (foot length 0.152 H), 0.055 H wide (Drillis & Contini's foot length and breadth). The ball of
// the foot (the metatarsal heads, what a raised heel stands on) lies 0.73 of the foot's length
// from the heel (ANSUR II ball-of-foot length / foot length), 0.075 H ahead of the ankle, which
// stands 0.039 H above the floor (Drillis & Contini).
struct FootPrint {
  double heel = 0.036;
  double toe = 0.116;
  double half_width = 0.0275;
  double ball = 0.075;
  double ankle_height = 0.039;
};

// How far ahead of a foot's ankle its support begins and ends (along the foot's heading, share of
// the stature): heel to toes when flat; with the heel raised by `heel_lift` radians about the
// ball, the forefoot alone, measured from the raised ankle (which moved toward the ball).
struct FootSupportSpan {
  double from = 0.0, to = 0.0;
};
FootSupportSpan footSupportSpan(double heel_lift, const FootPrint& print = {});

// The heel lift (radians about the ball, in [0, kMaxHeelLift]) that raises the ankle by `rise`
// metres for a subject of `subject_height` whose flat ankle stands `ankle_height` m above the
// floor; 0 for rise <= 0.
double heelLiftForRise(double rise, double subject_height, double ankle_height, const FootPrint& print = {});
// The ankle of a foot whose heel is raised by `heel_lift` about its ball, from the flat foot's
// ankle `flat_ankle_W` (standing ankle_height above the floor) and the foot's horizontal unit
// heading `forward`: the ball stays on the floor, the ankle turns up and toward it.
Eigen::Vector3d raisedAnkle(const Eigen::Vector3d& flat_ankle_W, const Eigen::Vector3d& forward,
                            double heel_lift, double subject_height, double ankle_height,
                            const FootPrint& print = {});

// The convex hull of the planted feet's footprints (floor plane, world x, y), counter-clockwise.
struct SupportPolygon {
  std::array<Eigen::Vector2d, 8> vertex{};
  int count = 0;
  // The point's signed distance inside the polygon (negative outside), metres.
  double depth(const Eigen::Vector2d& p) const;
  // The nearest point at least `margin` inside (the centroid when the polygon is narrower).
  Eigen::Vector2d clamp(const Eigen::Vector2d& p, double margin) const;
  Eigen::Vector2d centroid() const;
};
SupportPolygon supportPolygon(const FeetState& feet, double subject_height, const FootPrint& print = {});

// How balance places the CoM (horizontal): the calibration stance's CoM offset from the planted
// ankles' mid-point (turned with the pelvis), moved toward the measured CoG by `cog_weight` per
// world axis (x = depth from the frontal cameras: the silhouette centroid's depth is poor;
// y = lateral), then kept `margin` inside the support polygon. Sideways the CoG is followed fully
// (chosen on the tuning subset, 0.25 / 0.5 / 0.75 / 1): half way made the model's CoM lag the
// person's on a sideways reach by half its shift, and balance pushed the hips the wrong way
// (lateral-reach right shoulder 24 -> 32 mm with exact clicks; 16 mm at 1).
struct BalanceTargetSettings {
  Eigen::Vector2d cog_weight = Eigen::Vector2d(0.0, 1.0);
  double margin = 0.02;  // metres inside the support polygon's edge
  // The head leads the CoM forward (numeric IK on legs). The standing support point is a prior;
  // the support polygon and the head goal (measured to 2-3 mm) are not. When balance, first,
  // holds the CoM where the trunk cannot reach the head goal, the head's forward miss after a
  // frame's solve moves the next frame's target along the heading by head_lead_gain of it, and
  // head_lead_leak of the shift goes each frame (back to the prior when the head is met). The
  // target stays `margin` inside the polygon, and so does the shift (no wind-up). 0 / 0: off.
  // 0.5 / 0.1 chosen on the tuning subset, ten click seeds (docs/results-history.md): gain and
  // leak in the ratio 5 were flat there (22.32-22.39 mm against 24.75 off); 0.25 / 0.02 22.88.
  double head_lead_gain = 0.5;
  double head_lead_leak = 0.1;
  // A measured pelvis (EffectorGoals::pelvis_W, vision's hip band) moves the target along the
  // heading this share of the way to where that pelvis puts the CoM (PikSolver::standOnFeet);
  // 0: off. The hip band's depth is measured to ~1 cm where the centroid's is 2-6 cm off. Off by
  // default: the tuning subset prefers 1 (PIK5 17.96 mm against 18.50, ten seeds), but coming
  // back from a fast lean the PIK's elbows flip (overhead-tiptoe: elbows 80 -> 169 mm), and its
  // shoulders feed vision's wrist line: issue 21's room wrists on that clip went 25.7 -> 43.8 and
  // 55.0 mm (office, seeds 2 and 3). docs/results-history.md, 2026-12-25 afternoon.
  double pelvis_weight = 0.0;
};
// A balance goal's forward lead, shared by both solvers: the standing support point is a prior,
// and a measurement the posture missed after a frame's solve (the PIK's head, the analytic's
// planted ankles) moves the next frame's goal along the heading, a leaky integrator of that miss.
struct ForwardLead {
  double shift = 0.0;  // metres along the heading
  // `target` moved by the shift along the heading `yaw`, kept `margin` inside the support; the
  // shift is trimmed to what the polygon allows (no wind-up).
  Eigen::Vector2d apply(const Eigen::Vector2d& target, const SupportPolygon& support, double yaw,
                        double margin);
  // After the solve: `gain` of the forward miss (metres) added, `leak` of the shift gone.
  void update(double miss, double gain, double leak) { shift = (1.0 - leak) * shift + gain * miss; }
};
// The horizontal unit vector of a heading (radians about z from world x).
Eigen::Vector2d headingDirection(double yaw);

// A supporting foot (planted, or any when none is) stands on its ball: its heel is raised.
bool onTheBalls(const FeetState& feet);
// Where balance puts the CoM on the balls of the feet: `target` moved along the feet's heading
// to the middle of the forefeet, across them left where it was (clamp it into the support after).
// On so short a base (7 cm) a person balances over its middle: the margin inside its edge would
// leave the CoM just in front of the balls, where the least sway tips the body back onto the
// heels. Unchanged off the balls.
Eigen::Vector2d overTheBalls(const FeetState& feet, const Eigen::Vector2d& target, double subject_height,
                             const FootPrint& print = {});
// standing_offset_xy: calibration CoM minus the mid-point of the calibration ankles, (x, y).
Eigen::Vector2d balanceTarget(const FeetState& feet, const SupportPolygon& support,
                              const Eigen::Vector2d& standing_offset_xy,
                              const std::optional<Eigen::Vector3d>& cog_W,
                              const BalanceTargetSettings& settings, double subject_height);

}  // namespace reachlab::ik
