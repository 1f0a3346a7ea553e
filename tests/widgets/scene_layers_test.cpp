// Obstacles, targets, reach cloud and envelope in the 3D view; the comparison panel, chart
// and disagreement numbers.
#include <gtest/gtest.h>

#include <QTest>
#include <cmath>

#include "reachlab/ik/comparison_metrics.h"
#include "reachlab/ik/reach.h"
#include "reachlab/ik/skeleton.h"
#include "reachlab/widgets/posture_comparison.h"
#include "reachlab/widgets/rolling_chart.h"
#include "reachlab/widgets/scene_view.h"
#include "reachlab/widgets/solver_stats_panel.h"
#include "scene_view_access.h"

namespace reachlab::widgets {
namespace {

ik::Obstacle box(const std::string& name, const Eigen::Vector3d& p, const Eigen::Vector3d& size) {
  ik::Obstacle o;
  o.name = name;
  o.position_W = p;
  o.size = size;
  return o;
}

TEST(SceneViewLayers, ObstaclesColourWhenCollidingAndTheBoxWidgetEditsThem) {
  SceneView view("3D");
  view.resize(400, 300);
  view.show();
  ASSERT_TRUE(QTest::qWaitForWindowExposed(&view));
  auto mesh = std::make_shared<ik::TriangleMesh>();
  mesh->vertices = {{0, 0, 0}, {0.2, 0, 0}, {0, 0.2, 0}};
  mesh->triangles = {{0, 1, 2}};
  ik::Obstacle m;
  m.name = "mesh";
  m.shape = ik::ObstacleShape::Mesh;
  m.mesh = mesh;
  view.setObstacles({box("a", {0.5, 0, 1}, {0.2, 0.3, 0.4}), box("b", {-0.4, 0, 0.5}, {0.3, 0.3, 0.3}), m});
  EXPECT_EQ(SceneViewAccess::obstacleActorCount(view), 3);
  view.setObstaclesColliding({false, true, false});
  EXPECT_EQ(SceneViewAccess::collidingObstacleCount(view), 1);
  view.render();

  std::vector<std::pair<int, ik::Obstacle>> edits;
  QObject::connect(&view, &SceneView::obstacleEdited,
                   [&](int i, const ik::Obstacle& o) { edits.emplace_back(i, o); });
  view.setEditedObstacle(0);
  EXPECT_EQ(view.editedObstacle(), 0);
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = Eigen::AngleAxisd(0.4, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  X.translation() = Eigen::Vector3d(0.7, 0.1, 0.9);
  SceneViewAccess::simulateWidgetEdit(view, X, {0.25, 0.35, 0.5});
  ASSERT_EQ(edits.size(), 1u);
  EXPECT_EQ(edits[0].first, 0);
  EXPECT_NEAR((edits[0].second.position_W - X.translation()).norm(), 0.0, 1e-9);
  EXPECT_NEAR((edits[0].second.size - Eigen::Vector3d(0.25, 0.35, 0.5)).norm(), 0.0, 1e-9);
  EXPECT_NEAR(edits[0].second.orientation_W.angularDistance(Eigen::Quaterniond(X.linear())), 0.0, 1e-9);
  EXPECT_EQ(edits[0].second.name, "a");
  view.setEditedObstacle(-1);
  EXPECT_EQ(view.editedObstacle(), -1);
}

TEST(SceneViewLayers, ReachCloudPointsAndTheEnvelopeSurface) {
  SceneView view("3D");
  view.resize(400, 300);
  view.show();
  ASSERT_TRUE(QTest::qWaitForWindowExposed(&view));
  ik::ReachCloud cloud(ik::ReachSettings{}, 1024);
  std::vector<ik::ReachSample> samples;
  for (int i = 0; i < 50; ++i) {
    ik::ReachSample s;
    s.valid = i % 10 != 0;  // invalid samples are not drawn
    s.tag = i % 3 == 0 ? ik::ReachTag::Unreachable : ik::ReachTag::Reachable;
    s.position_W = Eigen::Vector3d(0.4 + 0.01 * i, 0.2, 1.2);
    samples.push_back(s);
    cloud.add(s);
  }
  view.addReachSamples(samples);
  EXPECT_EQ(SceneViewAccess::reachPointCount(view), 45);
  view.setEnvelope(cloud.envelope());
  EXPECT_GT(SceneViewAccess::envelopeTriangleCount(view), 0);
  view.render();
  view.clearReachCloud();
  EXPECT_EQ(SceneViewAccess::reachPointCount(view), 0);
  EXPECT_EQ(SceneViewAccess::envelopeTriangleCount(view), 0);
  view.setTargets({{"button", {0.5, 0.2, 1.0}, 0.03}});
  view.setTargetsReached({true});
  view.render();
}

ik::Posture posture(ik::SolverKind kind) {
  ik::Posture p;
  p.solver = kind;
  p.valid = true;
  p.p_W = ik::defaultSkeleton().rest_W;
  p.stats.status = ik::SolveStatus::Converged;
  p.stats.iterations = kind == ik::SolverKind::Numeric ? 7 : 1;
  p.stats.level_count = 2;
  p.stats.level_residual = {0.0012, 0.0034};
  p.stats.clamped_joints = 2;
  p.stats.observer_fired = {true, false};
  return p;
}

TEST(PostureComparison, MeasuresElbowSwivelAndTrunkDisagreement) {
  ik::Posture a = posture(ik::SolverKind::Analytic), n = posture(ik::SolverKind::Numeric);
  n.p_W[ik::index(ik::Joint::ElbowLeft)] += Eigen::Vector3d(0.03, 0.0, 0.04);
  // Tilt the numeric trunk by 10 degrees about the back joint.
  const Eigen::Vector3d back = n.position(ik::Joint::Back);
  const Eigen::Matrix3d R =
      Eigen::AngleAxisd(10.0 * M_PI / 180.0, Eigen::Vector3d::UnitY()).toRotationMatrix();
  n.p_W[ik::index(ik::Joint::Neck)] = back + R * (n.position(ik::Joint::Neck) - back);
  // Right arm bent (elbow 6 cm off the shoulder–wrist line) in both; the numeric elbow then
  // swung 0.2 rad about that line. The solvers' own swivel numbers do not enter (the PIK
  // reports none): a 3.0 rad difference of them must not show.
  using ik::Joint;
  const Eigen::Vector3d sh = a.position(Joint::ShoulderRight), wr = a.position(Joint::WristRight);
  const Eigen::Vector3d u = (wr - sh).normalized();
  const Eigen::Vector3d out = u.cross(Eigen::Vector3d::UnitX()).normalized();
  const Eigen::Vector3d bent = a.position(Joint::ElbowRight) + 0.06 * out;
  a.p_W[ik::index(Joint::ElbowRight)] = bent;
  n.p_W[ik::index(Joint::ElbowRight)] = sh + Eigen::AngleAxisd(0.2, u) * (bent - sh);
  a.stats.swivel_angle = {0.1, 3.1};
  n.stats.swivel_angle = {0.0, 0.0};
  const PostureDisagreement d = comparePostures(a, n);
  ASSERT_TRUE(d.valid);
  EXPECT_NEAR(d.elbow_distance[0], 0.05, 1e-12);
  EXPECT_GT(d.elbow_distance[1], 0.0);
  EXPECT_NEAR(d.swivel_difference[1], 0.2, 1e-9);
  // One metric: the panel's is ik's, signed (it was unsigned, and the panel and `evaluate`
  // printed different swivel numbers).
  EXPECT_DOUBLE_EQ(d.swivel_difference[1], *ik::swivelDifference(a, n, ik::Side::Right));
  EXPECT_NEAR(comparePostures(n, a).swivel_difference[1], -0.2, 1e-9);
  // Nearly straight: elbows 1 cm off the line on opposite sides are not "180 deg apart".
  a.p_W[ik::index(Joint::ElbowRight)] = bent - 0.05 * out;
  n.p_W[ik::index(Joint::ElbowRight)] = bent - 0.07 * out;
  EXPECT_TRUE(std::isnan(comparePostures(a, n).swivel_difference[1]));
  EXPECT_NEAR(d.trunk_axis_angle, 10.0 * M_PI / 180.0, 1e-9);
  n.valid = false;
  EXPECT_FALSE(comparePostures(a, n).valid);
}

TEST(PostureComparison, WristErrorUsesTruthWhenPresentElseGoals) {
  ik::Posture a = posture(ik::SolverKind::Analytic);
  ik::EffectorGoals goals;
  EXPECT_FALSE(wristError(a, goals, std::nullopt).has_value());
  goals.wrist_left_W = a.position(ik::Joint::WristLeft) + Eigen::Vector3d(0.02, 0, 0);
  EXPECT_NEAR(*wristError(a, goals, std::nullopt), 0.02, 1e-12);
  pipeline::GroundTruth truth;
  truth.p_W = a.p_W;
  truth.p_W[ik::index(ik::Joint::WristRight)] += Eigen::Vector3d(0, 0, 0.005);
  EXPECT_NEAR(*wristError(a, goals, truth), 0.005, 1e-12);
}

TEST(SolverStatsPanel, ShowsEachSolversStatisticsAndTheDisagreement) {
  SolverStatsPanel panel;
  ik::Posture a = posture(ik::SolverKind::Analytic), n = posture(ik::SolverKind::Numeric);
  n.p_W[ik::index(ik::Joint::ElbowRight)] += Eigen::Vector3d(0, 0.012, 0);
  panel.showPostures(a, n, 0.004, std::nullopt);
  EXPECT_EQ(panel.cellText("status", 0), "converged");
  EXPECT_EQ(panel.cellText("iterations", 1), "7");
  EXPECT_EQ(panel.cellText("residual / level (mm)", 1), "1.2 · 3.4");
  EXPECT_EQ(panel.cellText("clamped joints", 0), "2");
  EXPECT_EQ(panel.cellText("observer L / R", 0), "fired / –");
  EXPECT_EQ(panel.cellText("wrist error (mm)", 0), "4.0");
  EXPECT_EQ(panel.cellText("wrist error (mm)", 1), "–");
  EXPECT_EQ(panel.cellText("elbow distance (mm)", 1), "12.0");
  n.valid = false;
  n.stats.status = ik::SolveStatus::NotRun;
  panel.showPostures(a, n, std::nullopt, std::nullopt);
  EXPECT_EQ(panel.cellText("status", 1), "not_run");
  EXPECT_EQ(panel.cellText("iterations", 1), "–");
  EXPECT_EQ(panel.cellText("elbow distance (mm)", 1), "–");
}

TEST(RollingChart, KeepsTheLastWindowOfSamples) {
  RollingChart chart("wrist error", "frame", "mm",
                     {{"analytic", colours::kAnalytic}, {"numeric", colours::kNumeric}}, 20);
  chart.resize(300, 200);
  chart.show();
  ASSERT_TRUE(QTest::qWaitForWindowExposed(&chart));
  EXPECT_EQ(chart.seriesCount(), 2);
  for (int i = 0; i < 50; ++i) chart.append(i, {1.0 * i, i % 5 == 0 ? std::nan("") : 2.0 * i});
  chart.render();
  EXPECT_EQ(chart.sampleCount(), 20);
  chart.append(3, {1.0, 1.0});  // the source restarted
  EXPECT_EQ(chart.sampleCount(), 1);
  chart.render();
}

// One spike (a first frame, a solver rebuild) must not flatten the rest of the chart.
TEST(RollingChart, LeavesARareSpikeOffTheScaleAndSaysSo) {
  RollingChart chart("solve time", "frame", "µs",
                     {{"analytic", colours::kAnalytic}, {"numeric", colours::kNumeric}}, 100);
  chart.resize(300, 200);
  chart.show();
  ASSERT_TRUE(QTest::qWaitForWindowExposed(&chart));
  for (int i = 0; i < 60; ++i) chart.append(i, {10.0 + i % 3, 20.0 + i % 4});
  chart.render();
  EXPECT_GE(chart.valueAxisMaximum(), 23.0) << "every value on the scale";
  EXPECT_LT(chart.valueAxisMaximum(), 40.0) << "and the scale not much higher";
  EXPECT_EQ(chart.titleText(), "solve time");
  chart.append(60, {8000.0, 20.0});
  chart.render();
  EXPECT_LT(chart.valueAxisMaximum(), 100.0);
  EXPECT_EQ(chart.titleText(), "solve time · max 8000 µs off scale");
}

}  // namespace
}  // namespace reachlab::widgets
