// Built-in motions drawn from standing work (issue 17): a weight shift on bending knees, a side
// step before a reach, a bow from the hips to a low shelf, a squat to the floor, an overhead
// reach on tiptoe, a turn to a side table and a reach across a deep bench onto the balls of the
// feet. Each starts from a stance of its own (feet apart, weight on one leg, a lean, bent elbows),
// never the calibration posture, and balances its CoM over the feet that carry it. World targets
// scale with the height (k = height / 1.75 m).
#include <array>
#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include "motion_building.h"

namespace reachlab::pipeline::motion {
namespace {

using V = Eigen::Vector3d;

// How a person happens to stand before the task starts.
struct Stance {
  double spread = 0.0;              // each ankle this far outside its rest place, metres at 1.75 m
  double stagger = 0.0;             // the right foot this far ahead of the left one, metres at 1.75 m
  std::array<double, 2> toe_out{};  // each foot turned outward, radians
  double weight_left = 0.5;         // share of the weight on the left foot
  double lean_forward = 0.0;        // spine flexion, radians
  double lean_side = 0.0;           // spine lateral bend toward +y, radians
  std::array<double, 2> elbow{};    // hanging elbows' flexion, radians
  double knees = kStandingKneeBendDrop;
};

// Weight carried by the left leg; the pelvis drops a little on the unloaded side, as in a relaxed
// stance over one leg.
void carry(BodyPosture& q, double weight_left) {
  q.weight_left = weight_left;
  q.pelvis_roll = (0.5 - weight_left) * 6.0 * kDeg;
}

BodyPosture standIn(const PerformerModel& m, const Stance& s) {
  const double k = m.height / 1.75;
  BodyPosture q;
  q.balance = true;
  q.knee_bend_drop = s.knees;
  q.spine_flexion = s.lean_forward;
  q.spine_lateral = s.lean_side;
  for (int side = 0; side < 2; ++side) {
    const double out = side == kLeft ? 1.0 : -1.0;
    q.foot[side].shift = Eigen::Vector2d(-out * 0.5 * s.stagger * k, out * s.spread * k);
    q.foot[side].yaw = out * s.toe_out[side];
    q.arm[side].hang_elbow_flexion = s.elbow[side];
  }
  carry(q, s.weight_left);
  return q;
}

// Both wrists toward a world place (the hands `apart` metres across `facing`), elbows down and out.
void handsTo(BodyPosture& q, double amount, const V& centre_W, double apart, double facing = 0.0) {
  const V across(-std::sin(facing), std::cos(facing), 0.0);
  for (int side = 0; side < 2; ++side) {
    const double sign = side == kLeft ? 1.0 : -1.0;
    q.arm[side].reach_world = amount;
    q.arm[side].wrist_W = centre_W + sign * 0.5 * apart * across;
    q.arm[side].elbow_hint_W = V(-0.3, 0.0, -1.0) + sign * 0.5 * across;
  }
}

// Weight from one leg to the other and back while the knees bend, the hands working at a bench.
BodyPosture weightShiftKneeBend(const PerformerModel& m, double t) {
  Stance s;
  s.spread = 0.04;
  s.toe_out = {8.0 * kDeg, 12.0 * kDeg};
  s.weight_left = 0.35;
  s.lean_forward = 4.0 * kDeg;
  s.lean_side = -2.0 * kDeg;
  s.elbow = {25.0 * kDeg, 35.0 * kDeg};
  BodyPosture q = standIn(m, s);
  const double k = m.height / 1.75;
  const double w = t < 4.0   ? ramp(t, 0.5, 2.5, 0.35, 0.78)
                   : t < 6.5 ? ramp(t, 4.0, 6.0, 0.78, 0.22)
                             : ramp(t, 6.5, 8.0, 0.22, 0.35);
  carry(q, w);
  q.knee_bend_drop = kStandingKneeBendDrop + 0.07 * envelope(t, 1.5, 3.5, 5.5, 7.0);
  q.spine_flexion += 8.0 * kDeg * envelope(t, 1.5, 3.5, 5.5, 7.0);
  q.spine_lateral += (w - 0.5) * 6.0 * kDeg;  // the trunk stays over the loaded leg
  // The hands on a workpiece at the bench from the first second on.
  handsTo(q, envelope(t, 0.3, 1.5, 7.0, 8.0),
          V(0.42 * k, 0.0, 0.92 * k - 0.06 * envelope(t, 1.5, 3.5, 5.5, 7.0)), 0.30 * k);
  return q;
}

// Onto the left leg, the right foot steps out to the side, then the right hand reaches a shelf.
BodyPosture sideStepReach(const PerformerModel& m, double t) {
  Stance s;
  s.spread = -0.01;
  s.weight_left = 0.55;
  s.lean_forward = 3.0 * kDeg;
  s.elbow = {15.0 * kDeg, 12.0 * kDeg};
  BodyPosture q = standIn(m, s);
  const double k = m.height / 1.75;
  const double step = smooth((t - 1.6) / 1.0);  // the right foot's travel
  const double swing = std::sin(M_PI * std::clamp((t - 1.6) / 1.0, 0.0, 1.0));
  FootPlacement& right = q.foot[kRight];
  right.shift = Eigen::Vector2d(0.03 * k * step, -0.01 * k - 0.24 * k * step);
  right.lift = 0.06 * k * swing;
  right.yaw = -10.0 * kDeg * step;
  const double reach = envelope(t, 3.6, 5.4, 6.2, 7.8);
  const double w = t < 2.5 ? ramp(t, 0.4, 1.5, 0.55, 1.0) : ramp(t, 2.5, 3.4, 1.0, 0.45) - 0.2 * reach;
  carry(q, w);
  q.spine_lateral = -12.0 * kDeg * reach;
  q.clavicle_elevation[kRight] = 12.0 * kDeg * reach;
  ArmPosture& arm = q.arm[kRight];
  arm.reach_world = reach;
  arm.wrist_W = V(0.22 * k, -0.98 * k, 1.38 * k);
  arm.elbow_hint_W = V(0.0, -0.3, -1.0);
  return q;
}

// A bow from the hips (trunk flexion past 70 degrees) to put both hands on a low shelf.
BodyPosture bendLowShelf(const PerformerModel& m, double t) {
  Stance s;
  s.spread = 0.02;
  s.toe_out = {10.0 * kDeg, 6.0 * kDeg};
  s.weight_left = 0.6;
  s.lean_side = 3.0 * kDeg;
  s.elbow = {12.0 * kDeg, 18.0 * kDeg};
  BodyPosture q = standIn(m, s);
  const double k = m.height / 1.75;
  const double bow = envelope(t, 0.6, 3.0, 4.2, 6.6);
  q.pelvis_pitch = 58.0 * kDeg * bow;
  q.spine_flexion = 26.0 * kDeg * bow;
  q.knee_bend_drop = kStandingKneeBendDrop + 0.05 * bow;
  carry(q, ramp(t, 0.6, 2.0, 0.6, 0.5));
  q.spine_lateral *= 1.0 - bow;
  handsTo(q, envelope(t, 1.2, 3.0, 4.2, 6.0), V(0.52 * k, 0.0, 0.38 * k), 0.34 * k);
  return q;
}

// A squat with the trunk forward to take a box from the floor, then up with it to the waist.
BodyPosture squatPick(const PerformerModel& m, double t) {
  Stance s;
  s.spread = 0.06;
  s.toe_out = {15.0 * kDeg, 15.0 * kDeg};
  s.lean_forward = 5.0 * kDeg;
  s.weight_left = 0.45;
  s.elbow = {20.0 * kDeg, 15.0 * kDeg};
  BodyPosture q = standIn(m, s);
  const double k = m.height / 1.75;
  const double down = envelope(t, 0.6, 3.0, 4.0, 6.5);
  q.knee_bend_drop = kStandingKneeBendDrop + 0.24 * down;
  q.pelvis_pitch = 38.0 * kDeg * down;
  q.spine_flexion = 5.0 * kDeg + 26.0 * kDeg * down;
  carry(q, ramp(t, 0.6, 2.0, 0.45, 0.5));
  // The box's handles on the floor in front of the feet, then carried at the waist.
  const V floor_box(0.38 * k, 0.0, 0.16 * k), carried(0.34 * k, 0.0, 0.88 * k);
  const double lift = smooth((t - 4.0) / 2.5);
  handsTo(q, smooth((t - 1.0) / 2.0), floor_box + lift * (carried - floor_box), 0.32 * k);
  return q;
}

// Up on the balls of both feet, both hands to a high shelf overhead, and back down.
BodyPosture overheadTiptoe(const PerformerModel& m, double t) {
  Stance s;
  s.stagger = 0.08;
  s.toe_out = {4.0 * kDeg, 10.0 * kDeg};
  s.weight_left = 0.75;
  s.lean_side = 5.0 * kDeg;
  s.elbow = {10.0 * kDeg, 20.0 * kDeg};
  BodyPosture q = standIn(m, s);
  const double k = m.height / 1.75;
  const double up = envelope(t, 0.8, 2.6, 3.6, 5.4);
  // Onto the balls of the feet first, then the heels rise (and they are down again before the
  // weight goes back onto them).
  const double forward = envelope(t, 0.9, 1.6, 4.4, 5.0);
  const double toes = envelope(t, 1.6, 2.6, 3.6, 4.4);
  for (FootPlacement& f : q.foot) {
    f.on_ball = forward;
    f.heel_lift = 22.0 * kDeg * toes;
  }
  carry(q, ramp(t, 0.5, 1.5, 0.75, 0.5));
  q.spine_lateral *= 1.0 - up;
  q.spine_flexion = -5.0 * kDeg * up;  // a slight extension under the raised arms
  q.clavicle_elevation = {15.0 * kDeg * up, 15.0 * kDeg * up};
  const V shelf(0.26 * k, 0.0, 1.98 * k);
  handsTo(q, up, shelf, 0.30 * k);
  // Elbows forward and out under the raised hands.
  q.arm[kLeft].elbow_hint_W = V(0.2, 0.6, -1.0);
  q.arm[kRight].elbow_hint_W = V(0.2, -0.6, -1.0);
  return q;
}

// The right hand to the far edge of a deep bench, the left one on its near edge: the trunk leans
// and the weight rolls forward onto the balls of the feet with the heels down, so the CoM goes
// well ahead of where the person stood (nearly 10 cm), over the same feet.
BodyPosture reachDeepBench(const PerformerModel& m, double t) {
  Stance s;
  s.spread = 0.03;
  s.stagger = -0.05;  // the left foot ahead
  s.toe_out = {7.0 * kDeg, 5.0 * kDeg};
  s.weight_left = 0.55;
  s.lean_forward = 3.0 * kDeg;
  s.elbow = {20.0 * kDeg, 15.0 * kDeg};
  BodyPosture q = standIn(m, s);
  const double k = m.height / 1.75;
  const double reach = envelope(t, 0.8, 3.0, 4.4, 6.6);
  const double lean = envelope(t, 1.2, 3.0, 4.4, 6.2);
  for (FootPlacement& f : q.foot) f.on_ball = 0.6 * lean;
  q.pelvis_pitch = 16.0 * kDeg * lean;
  q.spine_flexion = 3.0 * kDeg + 20.0 * kDeg * lean;
  carry(q, ramp(t, 0.6, 2.0, 0.55, 0.5));
  ArmPosture& far = q.arm[kRight];
  far.reach_world = reach;
  far.wrist_W = V(0.72 * k, -0.12 * k, 0.96 * k);
  far.elbow_hint_W = V(0.0, -0.4, -1.0);
  ArmPosture& near = q.arm[kLeft];
  near.reach_world = envelope(t, 0.6, 2.0, 5.2, 6.8);
  near.wrist_W = V(0.40 * k, 0.20 * k, 0.92 * k);
  near.elbow_hint_W = V(-0.3, 0.5, -1.0);
  return q;
}

// A turn of 45 degrees to the left, pivoting on the feet, both hands to a side table.
BodyPosture turnSideTable(const PerformerModel& m, double t) {
  Stance s;
  s.spread = 0.03;
  s.stagger = 0.06;
  s.toe_out = {6.0 * kDeg, 9.0 * kDeg};
  s.weight_left = 0.3;
  s.lean_forward = 6.0 * kDeg;
  s.elbow = {18.0 * kDeg, 14.0 * kDeg};
  BodyPosture q = standIn(m, s);
  const double k = m.height / 1.75;
  const double turn = envelope(t, 0.6, 3.0, 4.2, 6.6);
  q.pelvis_yaw = 30.0 * kDeg * turn;
  q.spine_twist = 15.0 * kDeg * turn;
  q.spine_flexion = 6.0 * kDeg + 11.0 * kDeg * turn;
  q.foot[kLeft].yaw += 28.0 * kDeg * turn;  // the left foot turns on its heel
  q.foot[kLeft].pivot = FootPivot::Heel;
  q.foot[kRight].yaw += 22.0 * kDeg * turn;  // the right one on its ball, the heel swinging out
  q.foot[kRight].pivot = FootPivot::Ball;
  carry(q, ramp(t, 0.6, 2.6, 0.3, 0.6));
  const double facing = 45.0 * kDeg;
  handsTo(q, envelope(t, 1.2, 3.0, 4.2, 6.2),
          V(0.48 * k * std::cos(facing), 0.48 * k * std::sin(facing), 0.90 * k), 0.32 * k, facing);
  return q;
}

struct Entry {
  const char* name;
  double duration;
  ProceduralMotion::Posture posture;
};

constexpr std::array<Entry, 7> kMotions = {{{"weight-shift-knee-bend", 8.0, weightShiftKneeBend},
                                            {"side-step-reach", 8.0, sideStepReach},
                                            {"bend-low-shelf", 7.0, bendLowShelf},
                                            {"squat-pick", 7.5, squatPick},
                                            {"overhead-tiptoe", 6.0, overheadTiptoe},
                                            {"turn-side-table", 7.0, turnSideTable},
                                            {"reach-deep-bench", 7.0, reachDeepBench}}};

}  // namespace

const std::vector<std::string>& standingWorkMotionNames() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> n;
    for (const Entry& e : kMotions) n.emplace_back(e.name);
    return n;
  }();
  return names;
}

std::unique_ptr<PerformerMotion> makeStandingWorkMotion(std::string_view name, const PerformerModel& model) {
  for (const Entry& e : kMotions)
    if (name == e.name) return std::make_unique<ProceduralMotion>(e.name, e.duration, e.posture, model);
  return nullptr;
}

}  // namespace reachlab::pipeline::motion
