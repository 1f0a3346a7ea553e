// The analytic solver against the synthetic performer's ground truth, fed the true head, wrists
// and whole-body CoM (no rendering: this isolates the IK model from the vision errors). Bounds
// per built-in motion, and the behind-cube collision (paper §7.4) recovered from the solver's
// body.
#include <gtest/gtest.h>

#include <cmath>
#include <optional>
#include <string>

#include "reachlab/ik/analytic_solver.h"
#include "reachlab/ik/body_geometry.h"
#include "reachlab/ik/collision.h"
#include "reachlab/pipeline/performer/performer_model.h"
#include "reachlab/pipeline/performer/performer_motion.h"
#include "reachlab/pipeline/scene/scene_file.h"

namespace reachlab::pipeline {
namespace {

struct TruthRun {
  std::array<double, ik::kJointCount> rms_m{};
  int frames = 0;
  int true_collisions = 0, detected = 0, true_positives = 0;
};

TruthRun runOnTruth(const std::string& motion_name, ik::AnalyticTrunkModel model,
                    const ik::Scene* scene = nullptr, std::optional<double> support_weight = std::nullopt,
                    ik::AnalyticSettings settings = {}) {
  const PerformerModel performer = makePerformerModel(1.75);
  const auto motion = makeBuiltinMotion(motion_name, performer);
  const ik::Skeleton skeleton = trueSkeleton(performer);
  settings.trunk_model = model;
  if (support_weight) settings.support_weight = settings.lateral_support_weight = *support_weight;
  ik::AnalyticSolver solver(skeleton, settings);
  const ik::BodySizes sizes = ik::bodySizesFor(skeleton);
  std::optional<ik::CollisionWorld> world;
  if (scene) world.emplace(*scene);
  ik::CollisionReport truth_report, solver_report;
  TruthRun run;
  std::array<double, ik::kJointCount> sum{};
  for (int frame = 0;; ++frame) {
    const double t = frame / 30.0;
    if (t > motion->duration()) break;
    PerformerPose pose;
    motion->evaluate(t, pose);
    const auto truth = jointCentres(performer, pose);
    ik::EffectorGoals goals;
    goals.head_W = truth[ik::index(ik::Joint::Head)];
    goals.wrist_left_W = truth[ik::index(ik::Joint::WristLeft)];
    goals.wrist_right_W = truth[ik::index(ik::Joint::WristRight)];
    goals.cog_W = centreOfMass(performer, pose);
    const ik::Posture& p = solver.solve(goals);
    for (std::size_t j = 0; j < ik::kJointCount; ++j) sum[j] += (p.p_W[j] - truth[j]).squaredNorm();
    ++run.frames;
    if (world) {
      world->query(ik::bodyGeometryOf(truth, sizes), truth_report);
      world->query(ik::bodyGeometryOf(p, sizes), solver_report);
      run.true_collisions += truth_report.colliding();
      run.detected += solver_report.colliding();
      run.true_positives += truth_report.colliding() && solver_report.colliding();
    }
  }
  for (std::size_t j = 0; j < ik::kJointCount; ++j) run.rms_m[j] = std::sqrt(sum[j] / run.frames);
  return run;
}

double rms(const TruthRun& r, ik::Joint j) {
  return r.rms_m[ik::index(j)];
}

// Issue 10's shoulder target (30 mm RMS) on the motions whose shoulders the paper's rigid trunk
// (axis head − CoG) misses by 7–13 cm even with true goals: an arm's mass tilts that axis.
TEST(AnalyticOnTruthGoals, BalancedTrunkKeepsTheShouldersWithinTheTarget) {
  for (const char* motion : {"arm-flex", "forward-reach", "elbow-sweep", "imaginary-box", "lateral-reach"}) {
    SCOPED_TRACE(motion);
    // The live setting: the CoM target pulled toward the foot (arm-flex, lateral-reach and
    // elbow-sweep do not balance: their true CoM stands 2 cm ahead of the foot, hence the back).
    const TruthRun live = runOnTruth(motion, ik::AnalyticTrunkModel::Balanced);
    EXPECT_LT(rms(live, ik::Joint::ShoulderLeft), 0.030);
    EXPECT_LT(rms(live, ik::Joint::ShoulderRight), 0.030);
    // lateral-reach's performer does not balance sideways either (its true CoM moves 4 cm
    // toward the reach), while the live setting pulls the CoM toward the foot both ways: 37 mm.
    EXPECT_LT(rms(live, ik::Joint::Back), 0.040);
    // With the true CoM trusted as it is, the shoulders are within the target; and with the
    // performer's own split of a lean (these motions bend the spine alone, no hip flexion) the
    // trunk itself is exact to a centimetre. The model's hip flexion (pelvis_flexion_share of a
    // bow, for bows and squats) puts forward-reach's thorax joint 22 mm off.
    const TruthRun trusted = runOnTruth(motion, ik::AnalyticTrunkModel::Balanced, nullptr, 0.0);
    EXPECT_LT(rms(trusted, ik::Joint::ShoulderLeft), 0.030);
    EXPECT_LT(rms(trusted, ik::Joint::ShoulderRight), 0.030);
    EXPECT_LT(rms(trusted, ik::Joint::Thorax), 0.025);
    ik::AnalyticSettings spine_alone;
    spine_alone.pelvis_flexion_share = 0.0;
    const TruthRun exact = runOnTruth(motion, ik::AnalyticTrunkModel::Balanced, nullptr, 0.0, spine_alone);
    EXPECT_LT(rms(exact, ik::Joint::Back), 0.010);
    EXPECT_LT(rms(exact, ik::Joint::Thorax), 0.010);
  }
  // The far lateral reach raises the right clavicle by 20°; the balanced trunk's clavicle
  // elevation (the in-vivo rhythm, 7° there) takes the shoulder error from 26 to 17 mm (from 34
  // to 24 with the neck leaning 0.45 of the trunk's lean, before neck_lean was chosen).
  const TruthRun far = runOnTruth("far-lateral-reach", ik::AnalyticTrunkModel::Balanced);
  EXPECT_LT(rms(far, ik::Joint::ShoulderLeft), 0.030);
  EXPECT_LT(rms(far, ik::Joint::ShoulderRight), 0.028);
  ik::AnalyticSettings rigid_shoulders;
  rigid_shoulders.clavicle_elevation_ratio = 0.0;
  const TruthRun rigid = runOnTruth("far-lateral-reach", ik::AnalyticTrunkModel::Balanced, nullptr,
                                    std::nullopt, rigid_shoulders);
  EXPECT_GT(rms(rigid, ik::Joint::ShoulderRight), rms(far, ik::Joint::ShoulderRight) + 0.006)
      << rms(rigid, ik::Joint::ShoulderRight) << " " << rms(far, ik::Joint::ShoulderRight);
  EXPECT_LT(rms(far, ik::Joint::Back), 0.010);
}

// The paper's trunk stays selectable and keeps its behaviour (reproducing the paper): on the
// arm flexion it leans with the arm's mass.
TEST(AnalyticOnTruthGoals, PaperTrunkIsStillThePapers) {
  const TruthRun paper = runOnTruth("arm-flex", ik::AnalyticTrunkModel::Paper);
  EXPECT_GT(rms(paper, ik::Joint::ShoulderRight), 0.060);
  const TruthRun balanced = runOnTruth("arm-flex", ik::AnalyticTrunkModel::Balanced);
  EXPECT_LT(rms(balanced, ik::Joint::ShoulderRight), 0.5 * rms(paper, ik::Joint::ShoulderRight));
}

// Issue 8, paper §7.4: during the forward reach the hips move back into the cube behind the
// user. The balanced lower body tilts back with them; the paper's rigid trunk rotates about the
// head and swings the hips the other way.
TEST(AnalyticOnTruthGoals, BehindCubeCollisionIsFoundOnTheFramesItHappens) {
  const ik::Scene scene = loadScene("behind-cube");
  const TruthRun r = runOnTruth("forward-reach", ik::AnalyticTrunkModel::Balanced, &scene);
  ASSERT_GT(r.true_collisions, 40);
  const double recall = double(r.true_positives) / r.true_collisions;
  const double precision = r.detected ? double(r.true_positives) / r.detected : 0.0;
  EXPECT_GT(recall, 0.9) << r.true_positives << " / " << r.true_collisions;
  // The model's hip flexion swings the hips back a little further than this performer's (who
  // bends the spine alone): 73 of 89 detections are true (0.82; 0.95 with vision goals, where the
  // recall is 1.0: `evaluate --motion forward-reach --scene behind-cube`).
  EXPECT_GT(precision, 0.8) << r.true_positives << " / " << r.detected;
}

}  // namespace
}  // namespace reachlab::pipeline
