// The built-in motions of standing work (issue 17) are physically plausible: shoes on or above
// the floor and planted feet not sliding, the CoM over the support polygon of the feet that
// touch the floor, and each motion does what its name says (a bow past 60 degrees, a squat, a
// step, heels up, a turn, a weight shift) starting from a stance of its own.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "reachlab/pipeline/performer/performer_motion.h"
#include "reachlab/pipeline/performer/synthetic_source.h"

namespace reachlab::pipeline {
namespace {

constexpr double kDeg = M_PI / 180.0;

struct Sole {
  Eigen::Vector3d heel, ball;  // shoe sphere centres, world
  double radius = 0.0;
  Eigen::Vector2d forward, lateral;  // the foot's horizontal axes
};

Sole soleOf(const PerformerModel& m, const PerformerPose& pose, int side) {
  const Bone foot = static_cast<Bone>(index(Bone::FootLeft) + side);
  for (const BodyShape& s : m.shapes) {
    if (s.bone != foot || s.material != Material::Shoes) continue;
    const Eigen::Isometry3d& X = pose[foot];
    Sole sole{X * s.centre_a_B, X * s.centre_b_B, s.semi_a.z(), {}, {}};
    sole.forward = X.linear().col(0).head<2>().normalized();
    sole.lateral = Eigen::Vector2d(-sole.forward.y(), sole.forward.x());
    return sole;
  }
  ADD_FAILURE() << "no shoe on " << boneName(foot);
  return {};
}

// Convex hull (counter-clockwise) of points, Andrew's monotone chain.
std::vector<Eigen::Vector2d> hull(std::vector<Eigen::Vector2d> p) {
  std::sort(p.begin(), p.end(),
            [](const auto& a, const auto& b) { return a.x() < b.x() || (a.x() == b.x() && a.y() < b.y()); });
  auto cross = [](const Eigen::Vector2d& o, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
    return (a - o).x() * (b - o).y() - (a - o).y() * (b - o).x();
  };
  std::vector<Eigen::Vector2d> h(2 * p.size());
  std::size_t k = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    while (k >= 2 && cross(h[k - 2], h[k - 1], p[i]) <= 0) --k;
    h[k++] = p[i];
  }
  for (std::size_t i = p.size() - 1, t = k + 1; i-- > 0;) {
    while (k >= t && cross(h[k - 2], h[k - 1], p[i]) <= 0) --k;
    h[k++] = p[i];
  }
  h.resize(k - 1);
  return h;
}

// Signed distance of q inside a counter-clockwise convex polygon (positive inside).
double insideBy(const std::vector<Eigen::Vector2d>& polygon, const Eigen::Vector2d& q) {
  double d = 1e9;
  for (std::size_t i = 0; i < polygon.size(); ++i) {
    const Eigen::Vector2d a = polygon[i], e = (polygon[(i + 1) % polygon.size()] - a).normalized();
    d = std::min(d, e.x() * (q - a).y() - e.y() * (q - a).x());
  }
  return d;
}

constexpr double kContact = 0.002;  // a shoe sphere this close to the floor touches it

// The support polygon: the footprint of every shoe sphere on the floor.
std::vector<Eigen::Vector2d> supportPolygon(const std::array<Sole, 2>& soles) {
  std::vector<Eigen::Vector2d> points;
  for (const Sole& s : soles)
    for (const Eigen::Vector3d& c : {s.heel, s.ball})
      if (c.z() - s.radius < kContact)
        for (const Eigen::Vector2d& d :
             {s.forward, Eigen::Vector2d(-s.forward), s.lateral, Eigen::Vector2d(-s.lateral)})
          points.push_back(c.head<2>() + s.radius * d);
  return points.size() >= 3 ? hull(points) : std::vector<Eigen::Vector2d>{};
}

double trunkFlexion(const PerformerPose& pose) {
  const Eigen::Vector3d d = pose[Bone::Neck].translation() - pose[Bone::Pelvis].translation();
  return std::acos(d.normalized().z());
}

double heading(const Eigen::Isometry3d& X) {
  return std::atan2(X.linear()(1, 0), X.linear()(0, 0));
}

// Every built-in motion, the old seven and standing work alike.
std::vector<std::string> allMotions() {
  std::vector<std::string> names = builtinMotionNames();
  names.insert(names.end(), pendingMotionNames().begin(), pendingMotionNames().end());
  return names;
}

TEST(StandingWorkMotions, AreBuiltInAndPlayByName) {
  const PerformerModel m = makePerformerModel(1.75);
  for (const char* name : {"weight-shift-knee-bend", "side-step-reach", "bend-low-shelf", "squat-pick",
                           "overhead-tiptoe", "turn-side-table", "reach-deep-bench"}) {
    EXPECT_TRUE(isBuiltinMotion(name)) << name;
    const auto motion = makeBuiltinMotion(name, m);
    EXPECT_EQ(motion->name(), name);
    EXPECT_GE(motion->duration(), 5.0) << name;
  }
}

// Shoes never sink into the floor, a planted foot keeps its heel or its ball where it is (it may
// turn or rise about it), something always stands on the floor, and a balanced pose keeps the
// CoM inside the support polygon.
TEST(StandingWorkMotions, FeetStayOnTheFloorAndTheCoMOverTheSupport) {
  for (double height : {1.6, 1.75, 1.9}) {
    const PerformerModel m = makePerformerModel(height);
    for (const std::string& name : allMotions()) {
      SCOPED_TRACE(name + " at " + std::to_string(height) + " m");
      const auto motion = makeBuiltinMotion(name, m);
      PerformerPose pose;
      std::array<Sole, 2> previous{};
      bool have_previous = false;
      double worst_margin = 1e9;
      for (double t = 0.0; t <= motion->duration(); t += 1.0 / 30.0) {
        motion->evaluate(t, pose);
        const std::array<Sole, 2> soles = {soleOf(m, pose, 0), soleOf(m, pose, 1)};
        bool standing = false;
        for (int s = 0; s < 2; ++s) {
          const Sole& sole = soles[s];
          const double lowest = std::min(sole.heel.z(), sole.ball.z()) - sole.radius;
          ASSERT_GT(lowest, -1e-6) << "side " << s << " t=" << t;
          const bool planted = lowest < kContact;
          standing = standing || planted;
          if (planted && have_previous &&
              std::min(previous[s].heel.z(), previous[s].ball.z()) - sole.radius < kContact) {
            const double slide =
                std::min((sole.heel - previous[s].heel).norm(), (sole.ball - previous[s].ball).norm());
            ASSERT_LT(slide, 1e-3) << "planted foot " << s << " slides at t=" << t;
          }
        }
        ASSERT_TRUE(standing) << "nobody on the floor at t=" << t;
        const std::vector<Eigen::Vector2d> support = supportPolygon(soles);
        ASSERT_FALSE(support.empty()) << "t=" << t;
        const Eigen::Vector3d com = centreOfMass(m, pose);
        worst_margin = std::min(worst_margin, insideBy(support, com.head<2>()));
        previous = soles;
        have_previous = true;
      }
      // Inside by at least a few millimetres in every frame, balanced or not: nobody here falls.
      EXPECT_GT(worst_margin, 0.005);
    }
  }
}

TEST(StandingWorkMotions, EachStartsFromAStanceOfItsOwnNotTheCalibrationPosture) {
  const PerformerModel m = makePerformerModel(1.75);
  const auto calibration = jointCentres(m, calibrationPose(m));
  std::vector<std::array<Eigen::Vector3d, ik::kJointCount>> starts;
  for (const std::string& name : pendingMotionNames()) {
    PerformerPose pose;
    makeBuiltinMotion(name, m)->evaluate(0.0, pose);
    const auto p = jointCentres(m, pose);
    double furthest = 0.0;
    for (std::size_t j = 0; j < ik::kJointCount; ++j)
      furthest = std::max(furthest, (p[j] - calibration[j]).norm());
    EXPECT_GT(furthest, 0.03) << name << " starts in the calibration posture";
    for (const auto& other : starts) {
      double apart = 0.0;
      for (std::size_t j = 0; j < ik::kJointCount; ++j) apart = std::max(apart, (p[j] - other[j]).norm());
      EXPECT_GT(apart, 0.02) << name << " starts in the same stance as an earlier motion";
    }
    starts.push_back(p);
  }
}

struct Extremes {
  double max_trunk_flexion = 0.0, lowest_hips = 1e9, highest_wrist = 0.0, max_heel = 0.0;
  double max_com_x = -1e9, min_com_x = 1e9, max_com_y = -1e9, min_com_y = 1e9, max_pelvis_heading = 0.0,
         max_chest_heading = 0.0;
  double max_right_ankle_shift = 0.0, max_right_foot_air = 0.0, min_knee_angle = M_PI;
  double worst_com_off_left_foot_in_swing = 0.0;  // |CoM y - left ankle y| while the right foot is up
};

Extremes extremesOf(const PerformerModel& m, const std::string& name) {
  Extremes e;
  const auto motion = makeBuiltinMotion(name, m);
  PerformerPose pose;
  const Eigen::Vector3d right_rest = m.rest_origin_W[index(Bone::FootRight)];
  for (double t = 0.0; t <= motion->duration(); t += 1.0 / 30.0) {
    motion->evaluate(t, pose);
    const auto p = jointCentres(m, pose);
    e.max_trunk_flexion = std::max(e.max_trunk_flexion, trunkFlexion(pose));
    const double hips =
        0.5 * (pose[Bone::ThighLeft].translation().z() + pose[Bone::ThighRight].translation().z());
    e.lowest_hips = std::min(e.lowest_hips, hips);
    e.highest_wrist = std::max(
        {e.highest_wrist, p[ik::index(ik::Joint::WristLeft)].z(), p[ik::index(ik::Joint::WristRight)].z()});
    for (int s = 0; s < 2; ++s)
      e.max_heel = std::max(e.max_heel, soleOf(m, pose, s).heel.z() - soleOf(m, pose, s).radius);
    const Eigen::Vector3d com = centreOfMass(m, pose);
    e.max_com_x = std::max(e.max_com_x, com.x());
    e.min_com_x = std::min(e.min_com_x, com.x());
    e.max_com_y = std::max(e.max_com_y, com.y());
    e.min_com_y = std::min(e.min_com_y, com.y());
    e.max_pelvis_heading = std::max(e.max_pelvis_heading, heading(pose[Bone::Pelvis]));
    e.max_chest_heading = std::max(e.max_chest_heading, heading(pose[Bone::Chest]));
    const Eigen::Vector3d ankle = pose[Bone::FootRight].translation();
    e.max_right_ankle_shift = std::max(e.max_right_ankle_shift, right_rest.y() - ankle.y());
    e.max_right_foot_air = std::max(e.max_right_foot_air, ankle.z() - right_rest.z());
    if (ankle.z() - right_rest.z() > 0.01)
      e.worst_com_off_left_foot_in_swing = std::max(
          e.worst_com_off_left_foot_in_swing, std::abs(com.y() - pose[Bone::FootLeft].translation().y()));
    for (int s = 0; s < 2; ++s) {
      const Eigen::Vector3d hip = pose.X_WB[index(Bone::ThighLeft) + s].translation();
      const Eigen::Vector3d knee = pose.X_WB[index(Bone::ShankLeft) + s].translation();
      const Eigen::Vector3d ankle_s = pose.X_WB[index(Bone::FootLeft) + s].translation();
      e.min_knee_angle =
          std::min(e.min_knee_angle, std::acos((hip - knee).normalized().dot((ankle_s - knee).normalized())));
    }
  }
  return e;
}

TEST(StandingWorkMotions, DoWhatTheirNamesSay) {
  const PerformerModel m = makePerformerModel(1.75);
  const double h = m.height;
  const Extremes weight = extremesOf(m, "weight-shift-knee-bend");
  const double ankle_y = m.rest_origin_W[index(Bone::FootLeft)].y();
  EXPECT_GT(weight.max_com_y, 0.5 * ankle_y) << "the weight goes over the left foot";
  EXPECT_LT(weight.min_com_y, -0.5 * ankle_y) << "and over the right one";
  EXPECT_LT(weight.lowest_hips, (0.5 - 0.07) * h) << "the knees bend";
  EXPECT_LT(weight.min_knee_angle, 150.0 * kDeg);

  const Extremes step = extremesOf(m, "side-step-reach");
  EXPECT_GT(step.max_right_ankle_shift, 0.2) << "the right foot steps out";
  EXPECT_GT(step.max_right_foot_air, 0.04) << "and swings through the air";
  EXPECT_LT(step.worst_com_off_left_foot_in_swing, 0.01) << "over the left foot while the right one swings";
  const Extremes bow = extremesOf(m, "bend-low-shelf");
  EXPECT_GT(bow.max_trunk_flexion, 60.0 * kDeg);
  EXPECT_LT(bow.highest_wrist, 0.9);

  const Extremes squat = extremesOf(m, "squat-pick");
  EXPECT_LT(squat.lowest_hips, 0.3 * h) << "a squat, hips near the knees";
  EXPECT_LT(squat.min_knee_angle, 90.0 * kDeg);

  const Extremes toes = extremesOf(m, "overhead-tiptoe");
  EXPECT_GT(toes.max_heel, 0.05) << "heels well off the floor";
  EXPECT_GT(toes.highest_wrist, 1.1 * h) << "hands overhead";

  // The tuning subset's one motion whose CoM goes forward (every other tuning motion keeps it
  // within a millimetre of where the person stood, forward): the weight rolls onto the balls.
  const Extremes bench = extremesOf(m, "reach-deep-bench");
  EXPECT_GT(bench.max_com_x - bench.min_com_x, 0.07) << "the CoM goes forward over the feet";
  EXPECT_LT(bench.max_heel, 0.005) << "with the heels down";
  EXPECT_GT(bench.max_trunk_flexion, 25.0 * kDeg);

  const Extremes turn = extremesOf(m, "turn-side-table");
  EXPECT_GT(turn.max_pelvis_heading, 25.0 * kDeg);
  EXPECT_GT(turn.max_chest_heading, 40.0 * kDeg);
}

}  // namespace
}  // namespace reachlab::pipeline
