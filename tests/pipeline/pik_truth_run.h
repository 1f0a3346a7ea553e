// Shared by the PIK truth-goal tests: a built-in motion played through one PikSolver fed the
// performer's true head, wrists, CoM and ankles (no rendering, no vision), scored against its joints.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <memory>
#include <string>

#include "evaluation/truth_goals.h"
#include "reachlab/ik/comparison_metrics.h"
#include "reachlab/ik/pik_solver.h"
#include "reachlab/pipeline/performer/performer_model.h"
#include "reachlab/pipeline/performer/performer_motion.h"
#include "reachlab/pipeline/performer/simulated_operator.h"
#include "reachlab/pipeline/performer/synthetic_source.h"

namespace reachlab::testing {

using ik::ComparedPoint;

struct MotionErrors {
  ik::PointErrorStatistics truth;
  ik::ErrorStatistics wrist_goal;            // both wrists, to the (true) goal
  ik::ErrorStatistics wrist_goal_reachable;  // the same over frames not reported Unreachable
  double max_thorax_twist = 0.0;             // |thorax twist|, radians
  int invalid_postures = 0;                  // frames whose posture could not be scored
};

// The goals the live pipeline measures, taken from the truth (pipeline::goalsFromTruth, as
// `evaluate --truth-goals` has them): no elbow goals; the tests below say where an elbow
// observation would be needed.

// The solvers' skeleton as each hierarchy's protocol has it. Paper: the performer's true
// calibration stance resting as clicked (§6.3: the subject stands symmetric with the arms along
// the body; the skeleton Table 2's reproduction was measured with). ReachLab: what the product's
// calibration makes of exact clicks on the clip's first frame (SkeletonClicks: the back from
// proportions, the lengths estimated, no height typed in, resting standing), as
// `evaluate --truth-goals --click-noise 0` calibrates.
inline ik::Skeleton calibratedSkeleton(const pipeline::SyntheticSource& source, ik::PikHierarchy hierarchy) {
  if (hierarchy == ik::PikHierarchy::Paper) return pipeline::trueSkeleton(source.model());
  pipeline::OperatorOptions clicks;
  clicks.click_noise_px = 0.0;
  return pipeline::clickCalibration(source, clicks).skeleton;
}

// Plays `motion` at 30 fps through one PikSolver (5 steps per frame, the live budget) fed
// pipeline::goalsFromTruth, as `evaluate --truth-goals` feeds the solvers.
inline MotionErrors runMotion(const std::string& motion, const ik::PikSettings& settings) {
  pipeline::SyntheticSourceOptions options;
  options.motion = motion;
  const pipeline::SyntheticSource source(options);
  const pipeline::PerformerMotion* clip = &source.motion();
  const pipeline::PerformerModel& model = source.model();
  ik::PikSolver solver(calibratedSkeleton(source, settings.hierarchy), settings);
  MotionErrors out;
  const auto frames = static_cast<int>(std::floor(clip->duration() * 30.0 + 1e-9)) + 1;
  pipeline::PerformerPose pose;
  std::array<double, 2> first_ankle_z{};
  for (int f = 0; f < frames; ++f) {
    clip->evaluate(f / 30.0, pose);
    ik::ReferenceJoints truth;
    truth.p_W = pipeline::jointCentres(model, pose);
    truth.com_W = pipeline::centreOfMass(model, pose);
    if (f == 0) first_ankle_z = pipeline::ankleHeights(truth);
    const ik::EffectorGoals goals = pipeline::goalsFromTruth(truth, first_ankle_z);
    const ik::Posture& posture = solver.solve(goals);
    const std::optional<ik::PointErrors> errors = ik::pointErrors(posture, truth);
    if (!errors) {
      ++out.invalid_postures;
      continue;
    }
    out.truth.add(*errors);
    for (ik::Side side : {ik::Side::Left, ik::Side::Right})
      if (const std::optional<double> e = ik::wristGoalError(posture, goals, side)) {
        out.wrist_goal.add(*e);
        if (posture.stats.status != ik::SolveStatus::Unreachable) out.wrist_goal_reachable.add(*e);
      }
    out.max_thorax_twist = std::max(out.max_thorax_twist,
                                    std::abs(solver.jointAngles()[ik::dofIndex(ik::BodyDof::ThoraxTwist)]));
  }
  return out;
}

inline double rmsMm(const MotionErrors& e, ComparedPoint p) {
  return 1e3 * e.truth.of(p).rmse();
}

inline void printRow(const std::string& motion, const std::string& label, const MotionErrors& e) {
  std::printf("  %-18s %-8s", motion.c_str(), label.c_str());
  for (ComparedPoint p : {ComparedPoint::Head, ComparedPoint::WristLeft, ComparedPoint::WristRight,
                          ComparedPoint::ElbowLeft, ComparedPoint::ElbowRight, ComparedPoint::ShoulderLeft,
                          ComparedPoint::ShoulderRight, ComparedPoint::Com})
    std::printf(" %6.1f", rmsMm(e, p));
  std::printf(" | %5.2f %5.2f (%zu)\n", 1e3 * e.wrist_goal.rmse(), 1e3 * e.wrist_goal_reachable.rmse(),
              e.wrist_goal_reachable.count());
}

}  // namespace reachlab::testing
