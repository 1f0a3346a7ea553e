#include "reachlab/pipeline/performer/performer_motion.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "motion_building.h"

namespace reachlab::pipeline {
namespace {

using V = Eigen::Vector3d;
using Eigen::AngleAxisd;
using motion::armFromDirections;
using motion::envelope;
using motion::kDeg;
using motion::kRight;
using motion::ProceduralMotion;
using motion::shoulderHalfWidth;
using motion::smooth;

BodyPosture armFlex(const PerformerModel& m, double t) {
  BodyPosture q;
  const double phi = 145.0 * kDeg * envelope(t, 0.0, 2.0, 2.0, 4.0);
  const V u = V(std::sin(15 * kDeg), -std::sin(8 * kDeg), -std::cos(15 * kDeg)).normalized();
  const V n = u.cross(V::UnitX()).normalized();
  q.arm[kRight] = armFromDirections(m, u, AngleAxisd(phi, n) * u);
  return q;
}

BodyPosture lateralReach(const PerformerModel& m, double t, bool far) {
  BodyPosture q;
  const double raise = envelope(t, 0.0, 2.5, 4.5, 7.0);
  const double reach = envelope(t, 2.5, 4.5, 4.5, 7.0);
  const double theta = (5.0 + 85.0 * raise + (far ? 10.0 : 5.0) * reach) * kDeg;
  const V u = V(0.05, -std::sin(theta), -std::cos(theta)).normalized();
  const V f = AngleAxisd(-5.0 * kDeg, V::UnitZ()) * u;
  q.arm[kRight] = armFromDirections(m, u, f);
  q.spine_lateral = -(far ? 28.0 : 12.0) * kDeg * reach;
  q.clavicle_elevation[kRight] = (far ? 20.0 : 15.0) * kDeg * reach;
  q.balance = far;  // the lower body counter-balances the far reach
  return q;
}

BodyPosture imaginaryBox(const PerformerModel& m, double t) {
  BodyPosture q;
  const double T = 5.5;
  const double w = 2.0 * M_PI * t / T;
  const double psi = 40.0 * kDeg * std::sin(w);
  q.pelvis_yaw = 0.25 * psi;
  q.spine_twist = 0.75 * psi;
  q.spine_lateral = 0.12 * std::sin(w);
  q.spine_flexion = 0.15 + 0.05 * std::sin(2.0 * w);
  const double k = m.height / 1.75;
  const double sw = shoulderHalfWidth(m);
  // The box is held from the first frame; the motion starts and ends facing the cameras, so
  // it loops seamlessly.
  const V box(0.40 * k, 0.0, -0.22 * k - 0.05 * k * std::sin(2.0 * w));
  for (int s = 0; s < 2; ++s) {
    const double sign = s == 0 ? 1.0 : -1.0;
    ArmPosture arm;
    arm.hang = false;
    arm.wrist_C = box + V(-0.03 * k, sign * 0.19 * k, 0.0) - V(0.0, sign * sw, 0.0);
    arm.elbow_hint_C = V(-0.2, sign * 0.6, -0.8);
    q.arm[s] = arm;
  }
  q.balance = true;
  return q;
}

BodyPosture forwardReach(const PerformerModel& m, double t) {
  BodyPosture q;
  const double r = envelope(t, 0.0, 2.5, 3.5, 6.0);
  q.spine_flexion = 35.0 * kDeg * r;
  // The chest's own "down" tilts backward as the trunk leans forward: 120 degrees in the chest
  // frame is about 85 degrees from the vertical in the world, a reach at shoulder height.
  const double e = (5.0 + 115.0 * r) * kDeg;
  const V u = V(std::sin(e), -std::sin(6.0 * kDeg), -std::cos(e)).normalized();
  const V n = u.cross(V::UnitX()).normalized();
  q.arm[kRight] = armFromDirections(m, u, AngleAxisd(10.0 * kDeg, n) * u);
  q.clavicle_elevation[kRight] = 8.0 * kDeg * r;
  q.balance = true;  // the lower body moves back
  return q;
}

BodyPosture elbowSweep(const PerformerModel& m, double t) {
  BodyPosture q;
  const double T = 6.0;
  const double lift = smooth(t / 0.8) * (1.0 - smooth((t - (T - 0.8)) / 0.8));
  const double alpha = (15.0 + 85.0 * (0.5 - 0.5 * std::cos(2.0 * M_PI * t / T))) * kDeg;
  const double beta = (8.0 + 72.0 * lift) * kDeg;
  const V u(std::cos(alpha) * std::sin(beta), -std::sin(alpha) * std::sin(beta), -std::cos(beta));
  const V across(std::sin(alpha), std::cos(alpha), 0.0);
  const V f = (1.0 - lift) * u + lift * across;
  q.arm[kRight] = armFromDirections(m, u, f.norm() > 1e-6 ? f : u);
  q.clavicle_elevation[kRight] = 8.0 * kDeg * lift;
  return q;
}

// Both hands cross in front of the chest (the left forearm in front of the right, so the
// forearms pass at different depths and the right hand goes behind the left one), uncross,
// then the right hand goes to the right ear as if taking a phone call and comes down again:
// the 2D merges of hand with hand and hand with face that vision must survive without swaps.
// Targets are relative to the rest geometry (shoulders, head centre), so the motion scales
// with the performer; the arms go there along straight lines blended from the hanging pose,
// the phone path with a forward arc so the hand passes in front of the body.
BodyPosture handsCrossFace(const PerformerModel& m, double t) {
  BodyPosture q;
  const double k = m.height / 1.75;
  const double cross = envelope(t, 0.5, 2.0, 3.0, 4.4);
  const double phone = envelope(t, 4.8, 6.0, 7.0, 8.4);
  std::array<V, 2> shoulder_W;
  for (int s = 0; s < 2; ++s) shoulder_W[s] = m.rest_origin_W[index(Bone::UpperArmLeft) + s];
  const V head_W = m.rest_origin_W[index(Bone::Head)] + m.head_centre_B;
  const double a = m.length(Bone::UpperArmLeft), b = m.length(Bone::ForearmLeft);
  for (int s = 0; s < 2; ++s) {
    const double sign = s == 0 ? 1.0 : -1.0;
    // The hanging arm of buildOnce, as a wrist target and elbow hint.
    const V down(0.0, sign * std::sin(0.08), -std::cos(0.08));
    const V hang_wrist = a * down + b * (AngleAxisd(-10.0 * kDeg, V::UnitY()) * down);
    const V hang_hint = down - 0.2 * V::UnitX();
    // Crossed: each wrist just past the body's midline, the left one further forward.
    const V mid_W(shoulder_W[s].x(), 0.0, shoulder_W[s].z());
    const V crossed =
        (mid_W - shoulder_W[s]) + k * V(s == 0 ? 0.38 : 0.25, -sign * 0.05, s == 0 ? -0.22 : -0.30);
    const V crossed_hint(0.45, sign * 0.55, -0.7);
    V wrist = hang_wrist + cross * (crossed - hang_wrist);
    V hint = hang_hint + cross * (crossed_hint - hang_hint);
    if (s == kRight && phone > 0.0) {
      // Wrist below and in front of the jaw, elbow forward and down, forearm up and back: the
      // hand lies on the right cheek.
      const V jaw = (head_W - shoulder_W[s]) + k * V(0.11, -0.10, -0.16);
      wrist = hang_wrist + phone * (jaw - hang_wrist) + k * 0.22 * std::sin(M_PI * phone) * V::UnitX();
      hint = hang_hint + phone * (V(0.5, -0.4, -0.75) - hang_hint);
    }
    ArmPosture arm;
    arm.hang = false;
    arm.wrist_C = wrist;
    arm.elbow_hint_C = hint;
    q.arm[s] = arm;
  }
  return q;
}

}  // namespace

const std::vector<std::string>& builtinMotionNames() {
  static const std::vector<std::string> names = {"arm-flex",        "lateral-reach", "far-lateral-reach",
                                                 "imaginary-box",   "forward-reach", "elbow-sweep",
                                                 "hands-cross-face"};
  return names;
}

const std::vector<std::string>& pendingMotionNames() {
  // The motions of standing work (standing_work_motions.cpp) until the pipeline passes them.
  static const std::vector<std::string> names = {
      "weight-shift-knee-bend", "side-step-reach", "bend-low-shelf",  "squat-pick",
      "overhead-tiptoe",        "turn-side-table", "reach-deep-bench"};
  return names;
}

bool isBuiltinMotion(std::string_view name) {
  for (const auto* names : {&builtinMotionNames(), &pendingMotionNames()})
    if (std::find(names->begin(), names->end(), name) != names->end()) return true;
  return false;
}

std::unique_ptr<PerformerMotion> makeBuiltinMotion(std::string_view name, const PerformerModel& model) {
  const std::string n(name);
  if (n == "arm-flex") return std::make_unique<ProceduralMotion>(n, 4.0, armFlex, model);
  if (n == "lateral-reach")
    return std::make_unique<ProceduralMotion>(
        n, 7.0, [](const PerformerModel& m, double t) { return lateralReach(m, t, false); }, model);
  if (n == "far-lateral-reach")
    return std::make_unique<ProceduralMotion>(
        n, 7.0, [](const PerformerModel& m, double t) { return lateralReach(m, t, true); }, model);
  if (n == "imaginary-box") return std::make_unique<ProceduralMotion>(n, 5.5, imaginaryBox, model);
  if (n == "forward-reach") return std::make_unique<ProceduralMotion>(n, 6.0, forwardReach, model);
  if (n == "elbow-sweep") return std::make_unique<ProceduralMotion>(n, 6.0, elbowSweep, model);
  if (n == "hands-cross-face") return std::make_unique<ProceduralMotion>(n, 9.0, handsCrossFace, model);
  if (auto standing = motion::makeStandingWorkMotion(n, model)) return standing;
  throw std::invalid_argument("unknown motion '" + n + "': the built-in motions are " + motionNamesText() +
                              " (or give a .bvh file)");
}

std::string motionNamesText() {
  std::string known;
  for (const auto* names : {&builtinMotionNames(), &pendingMotionNames()})
    for (const auto& k : *names) known += (known.empty() ? "" : ", ") + k;
  return known;
}

}  // namespace reachlab::pipeline
