#include "reachlab/pipeline/performer_motion.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace reachlab::pipeline {
namespace {

using V = Eigen::Vector3d;
using Eigen::AngleAxisd;

constexpr double kDeg = M_PI / 180.0;

// Elbow (or knee) position of a two-bone chain from `root` toward `target` with segment lengths
// a, b, bending toward `hint`. The target is pulled in when out of reach.
V twoBone(const V& root, V& target, double a, double b, const V& hint) {
  V d = target - root;
  double len = d.norm();
  const V u = len > 1e-9 ? V(d / len) : V(hint.normalized());
  len = std::clamp(len, std::abs(a - b) * 1.0005 + 1e-6, (a + b) * 0.9995);
  target = root + len * u;
  const double cos_a = std::clamp((a * a + len * len - b * b) / (2.0 * a * len), -1.0, 1.0);
  const double sin_a = std::sqrt(1.0 - cos_a * cos_a);
  V v = hint - hint.dot(u) * u;
  v = v.norm() > 1e-9 ? V(v.normalized()) : u.unitOrthogonal();
  return root + a * (cos_a * u + sin_a * v);
}

// The rotation that turns a bone whose frame would be R_ref so its rest direction points along
// `dir`, with the least twist relative to R_ref.
Eigen::Matrix3d alignBone(const Eigen::Matrix3d& R_ref, const V& rest_dir_B, const V& dir_W) {
  return Eigen::Quaterniond::FromTwoVectors(R_ref * rest_dir_B, dir_W).toRotationMatrix() * R_ref;
}

Eigen::Isometry3d frame(const Eigen::Matrix3d& R, const V& p) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = R;
  X.translation() = p;
  return X;
}

PerformerPose buildOnce(const PerformerModel& m, const BodyPosture& q, const Eigen::Vector2d& shift) {
  PerformerPose pose;
  const double h = m.height;
  const Eigen::Matrix3d R_pelvis = AngleAxisd(q.pelvis_yaw, V::UnitZ()).toRotationMatrix();
  V pelvis = m.rest_origin_W[index(Bone::Pelvis)] + V(shift.x(), shift.y(), -q.knee_bend_drop * h);
  // Lower the pelvis when a leg could not reach its foot on the floor.
  double lower = 0.0;
  for (int s = 0; s < 2; ++s) {
    const V hip = pelvis + R_pelvis * m.offset_P[index(Bone::ThighLeft) + s];
    const V ankle = m.rest_origin_W[index(Bone::FootLeft) + s];
    const double reach = 0.995 * (m.length(static_cast<Bone>(index(Bone::ThighLeft) + s)) +
                                  m.length(static_cast<Bone>(index(Bone::ShankLeft) + s)));
    const double dh = (hip - ankle).head<2>().norm();
    if (dh < reach) lower = std::max(lower, hip.z() - (ankle.z() + std::sqrt(reach * reach - dh * dh)));
  }
  pelvis.z() -= lower;
  pose[Bone::Pelvis] = frame(R_pelvis, pelvis);

  const Eigen::Matrix3d half =
      (AngleAxisd(0.5 * q.spine_twist, V::UnitZ()) * AngleAxisd(0.5 * q.spine_flexion, V::UnitY()) *
       AngleAxisd(-0.5 * q.spine_lateral, V::UnitX()))
          .toRotationMatrix();
  const Eigen::Matrix3d R_abdomen = R_pelvis * half;
  pose[Bone::Abdomen] = frame(R_abdomen, pose[Bone::Pelvis] * m.offset_P[index(Bone::Abdomen)]);
  const Eigen::Matrix3d R_chest = R_abdomen * half;
  pose[Bone::Chest] = frame(R_chest, pose[Bone::Abdomen] * m.offset_P[index(Bone::Chest)]);
  // People keep the eyes level: neck and head take back most of the trunk's lean.
  const Eigen::Matrix3d counter =
      (AngleAxisd(-0.35 * q.spine_flexion, V::UnitY()) * AngleAxisd(0.35 * q.spine_lateral, V::UnitX()))
          .toRotationMatrix();
  pose[Bone::Neck] = frame(R_chest * counter, pose[Bone::Chest] * m.offset_P[index(Bone::Neck)]);
  pose[Bone::Head] = frame(R_chest * counter * counter, pose[Bone::Neck] * m.offset_P[index(Bone::Head)]);

  for (int s = 0; s < 2; ++s) {
    const double sign = s == 0 ? 1.0 : -1.0;
    auto bone = [s](Bone left) { return static_cast<Bone>(index(left) + s); };
    const Eigen::Matrix3d R_clav =
        R_chest * AngleAxisd(sign * q.clavicle_elevation[s], V::UnitX()).toRotationMatrix();
    pose[bone(Bone::ClavicleLeft)] =
        frame(R_clav, pose[Bone::Chest] * m.offset_P[index(bone(Bone::ClavicleLeft))]);
    const V shoulder = pose[bone(Bone::ClavicleLeft)] * m.offset_P[index(bone(Bone::UpperArmLeft))];
    const double a = m.length(bone(Bone::UpperArmLeft)), b = m.length(bone(Bone::ForearmLeft));
    const ArmPosture& arm = q.arm[s];
    V wrist, hint;
    if (arm.hang) {
      const V down(0.0, sign * std::sin(0.08), -std::cos(0.08));
      const V fore = AngleAxisd(-10.0 * kDeg, V::UnitY()) * down;  // soft elbow, forearm slightly forward
      wrist = shoulder + a * down + b * fore;
      hint = down - 0.2 * V::UnitX();
    } else {
      wrist = shoulder + R_chest * arm.wrist_C;
      hint = R_chest * arm.elbow_hint_C;
    }
    const V elbow = twoBone(shoulder, wrist, a, b, hint);
    const V rest_upper = m.tip_B[index(bone(Bone::UpperArmLeft))].normalized();
    const V rest_fore = m.tip_B[index(bone(Bone::ForearmLeft))].normalized();
    const Eigen::Matrix3d R_upper = alignBone(R_clav, rest_upper, elbow - shoulder);
    pose[bone(Bone::UpperArmLeft)] = frame(R_upper, shoulder);
    const Eigen::Matrix3d R_fore = alignBone(R_upper, rest_fore, wrist - elbow);
    pose[bone(Bone::ForearmLeft)] = frame(R_fore, elbow);
    pose[bone(Bone::HandLeft)] = frame(R_fore, wrist);

    const V hip = pose[Bone::Pelvis] * m.offset_P[index(bone(Bone::ThighLeft))];
    V ankle = m.rest_origin_W[index(bone(Bone::FootLeft))];
    const double ta = m.length(bone(Bone::ThighLeft)), tb = m.length(bone(Bone::ShankLeft));
    const V knee = twoBone(hip, ankle, ta, tb, R_pelvis * V::UnitX());
    const Eigen::Matrix3d R_thigh =
        alignBone(R_pelvis, m.tip_B[index(bone(Bone::ThighLeft))].normalized(), knee - hip);
    pose[bone(Bone::ThighLeft)] = frame(R_thigh, hip);
    const Eigen::Matrix3d R_shank =
        alignBone(R_thigh, m.tip_B[index(bone(Bone::ShankLeft))].normalized(), ankle - knee);
    pose[bone(Bone::ShankLeft)] = frame(R_shank, knee);
    pose[bone(Bone::FootLeft)] = frame(Eigen::Matrix3d::Identity(), ankle);  // flat on the floor
  }
  return pose;
}

double smooth(double x) {
  x = std::clamp(x, 0.0, 1.0);
  return 0.5 - 0.5 * std::cos(M_PI * x);
}

// Rise over [t0, t1], hold, fall over [t2, t3]: 0..1.
double envelope(double t, double t0, double t1, double t2, double t3) {
  if (t < t2) return smooth((t - t0) / (t1 - t0));
  return 1.0 - smooth((t - t2) / (t3 - t2));
}

double shoulderHalfWidth(const PerformerModel& m) {
  return m.offset_P[index(Bone::UpperArmLeft)].y() + m.offset_P[index(Bone::ClavicleLeft)].y();
}

// An arm posed by directions (chest frame) of the upper arm and forearm.
ArmPosture armFromDirections(const PerformerModel& m, const V& upper_C, const V& fore_C) {
  ArmPosture arm;
  arm.hang = false;
  const double a = m.length(Bone::UpperArmLeft), b = m.length(Bone::ForearmLeft);
  arm.wrist_C = a * upper_C.normalized() + b * fore_C.normalized();
  arm.elbow_hint_C = upper_C.normalized();
  return arm;
}

constexpr int kRight = 1;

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

class ProceduralMotion final : public PerformerMotion {
 public:
  using Posture = BodyPosture (*)(const PerformerModel&, double);
  ProceduralMotion(std::string name, double duration, Posture posture, const PerformerModel& model)
      : m_name(std::move(name)),
        m_duration(duration),
        m_posture(posture),
        m_model(model),
        m_standing_com_xy(standingComXY(m_model)) {}
  std::string name() const override { return m_name; }
  double duration() const override { return m_duration; }
  double subjectHeight() const override { return m_model.height; }
  void evaluate(double t_s, PerformerPose& pose) const override {
    pose = buildPose(m_model, m_posture(m_model, std::clamp(t_s, 0.0, m_duration)), m_standing_com_xy);
  }

 private:
  std::string m_name;
  double m_duration;
  Posture m_posture;
  PerformerModel m_model;
  Eigen::Vector2d m_standing_com_xy;  // the balance target, once per model
};

}  // namespace

PerformerPose buildPose(const PerformerModel& model, const BodyPosture& posture) {
  return posture.balance ? buildPose(model, posture, standingComXY(model))
                         : buildOnce(model, posture, posture.pelvis_shift);
}

PerformerPose buildPose(const PerformerModel& model, const BodyPosture& posture,
                        const Eigen::Vector2d& standing_com_xy) {
  Eigen::Vector2d shift = posture.pelvis_shift;
  PerformerPose pose = buildOnce(model, posture, shift);
  if (!posture.balance) return pose;
  // The CoM moves with most of the body when the pelvis shifts: a few fixed-point steps put it
  // back over where it is in the quiet stance (the ankles stay where they are).
  const Eigen::Vector2d& target = standing_com_xy;
  for (int i = 0; i < 8; ++i) {
    const Eigen::Vector2d off = centreOfMass(model, pose).head<2>() - target;
    if (off.norm() < 1e-4) break;
    shift -= off;
    pose = buildOnce(model, posture, shift);
  }
  return pose;
}

Eigen::Vector2d standingComXY(const PerformerModel& model) {
  return centreOfMass(model, calibrationPose(model)).head<2>();
}

PerformerPose calibrationPose(const PerformerModel& model) {
  // buildPose bends the knees for the default stance; above the legs the rest posture is kept
  // (the default posture's arms hang with soft elbows, a calibration has them straight).
  PerformerPose pose = buildPose(model, BodyPosture{});
  const Eigen::Vector3d down(0.0, 0.0, -kStandingKneeBendDrop * model.height);
  for (std::size_t b = 0; b < kBoneCount; ++b) {
    const Bone bone = static_cast<Bone>(b);
    const bool leg = bone == Bone::ThighLeft || bone == Bone::ThighRight || bone == Bone::ShankLeft ||
                     bone == Bone::ShankRight || bone == Bone::FootLeft || bone == Bone::FootRight;
    if (!leg) pose.X_WB[b] = Eigen::Translation3d(model.rest_origin_W[b] + down);
  }
  return pose;
}

const std::vector<std::string>& builtinMotionNames() {
  static const std::vector<std::string> names = {"arm-flex",        "lateral-reach", "far-lateral-reach",
                                                 "imaginary-box",   "forward-reach", "elbow-sweep",
                                                 "hands-cross-face"};
  return names;
}

const std::vector<std::string>& pendingMotionNames() {
  static const std::vector<std::string> names = {};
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
  std::string known;
  for (const auto* names : {&builtinMotionNames(), &pendingMotionNames()})
    for (const auto& k : *names) known += (known.empty() ? "" : ", ") + k;
  throw std::invalid_argument("unknown motion '" + n + "': the built-in motions are " + known +
                              " (or give a .bvh file)");
}

}  // namespace reachlab::pipeline
