// PIK acceptance over 2000 seeded reachable cases (issue 3): tracking and cold starts, with
// the distributions printed so the report can quote them.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <vector>

#include "pik_test_support.h"
#include "reachlab/ik/pik_solver.h"

namespace reachlab::ik {
namespace {

using testing::comError;
using testing::randomBalancedAngles;
using testing::withinLimits;
using testing::wristError;
using testing::wristGoalsOf;

constexpr int kCases = 2000;

struct CaseRun {
  int iterations_to_1mm = -1;  // −1: never within the budget
  double com_after_first = 0.0;
  double final_error = 0.0;  // max of wrists and CoM after the budget
};

// Runs one step per solve() call so the error after every iteration can be recorded; the
// solver's own early stop is by tolerance only (stall detection off) to measure the method.
CaseRun runCase(PikSolver& solver, const EffectorGoals& goals, int budget) {
  CaseRun run;
  for (int it = 1; it <= budget; ++it) {
    solver.solve(goals, 1);
    EXPECT_TRUE(withinLimits(solver.model(), solver.jointAngles()));
    const double com = comError(solver.model(), solver.kinematics());
    const double err = std::max(wristError(solver.kinematics(), goals), com);
    if (it == 1) run.com_after_first = com;
    run.final_error = err;
    if (err < 1e-3 && run.iterations_to_1mm < 0) run.iterations_to_1mm = it;
  }
  return run;
}

void printDistribution(const char* name, const std::vector<CaseRun>& runs, int budget) {
  std::vector<int> histogram(budget + 2, 0);
  std::vector<double> com, final_error;
  for (const CaseRun& r : runs) {
    ++histogram[r.iterations_to_1mm < 0 ? budget + 1 : r.iterations_to_1mm];
    com.push_back(r.com_after_first);
    final_error.push_back(r.final_error);
  }
  std::sort(com.begin(), com.end());
  std::sort(final_error.begin(), final_error.end());
  const auto pct = [&](const std::vector<double>& v, double p) {
    return v[std::min(v.size() - 1, std::size_t(p * v.size()))];
  };
  std::printf("[%s] iterations to < 1 mm (wrists and CoM), %zu cases:\n", name, runs.size());
  int cumulative = 0;
  for (int it = 1; it <= budget; ++it) {
    cumulative += histogram[it];
    if (histogram[it] > 0 || it == budget)
      std::printf("  <= %2d: %5d (%6.2f %%)\n", it, cumulative, 100.0 * cumulative / runs.size());
  }
  std::printf("  never: %d\n", histogram[budget + 1]);
  std::printf("  CoM horizontal error after iteration 1: median %.2e m, p99 %.2e m, max %.2e m\n",
              pct(com, 0.5), pct(com, 0.99), com.back());
  std::printf("  error after %d iterations: median %.2e m, p95 %.2e m, p99.5 %.2e m, max %.2e m\n", budget,
              pct(final_error, 0.5), pct(final_error, 0.95), pct(final_error, 0.995), final_error.back());
}

// Issue 3's acceptance is of the paper's method (Table 1 stack); the ReachLab stack is measured
// below with its own bounds.
PikSettings measurementSettings(PikHierarchy hierarchy = PikHierarchy::Paper) {
  PikSettings settings;
  settings.hierarchy = hierarchy;
  settings.stall_threshold = 0.0;
  // The random goal postures are balanced strictly (randomBalancedAngles): measure the strict
  // balance mechanics, not the stance tolerance.
  settings.balance_lateral_tolerance = 0.0;
  return settings;
}

std::vector<CaseRun> trackingRuns(PikSolver& solver) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> perturb(-0.1, 0.1);
  std::vector<CaseRun> runs;
  for (int c = 0; c < kCases; ++c) {
    const BodyVector truth = randomBalancedAngles(solver.model(), rng);
    BodyKinematics kin = testing::standingKinematics(solver.model());
    forwardKinematics(solver.model(), truth, kin);
    const EffectorGoals goals = wristGoalsOf(kin);
    BodyVector start = truth;
    for (int d = 0; d < kBodyDofs; ++d) start[d] += perturb(rng);
    solver.setJointAngles(start);
    runs.push_back(runCase(solver, goals, 5));
  }
  return runs;
}

std::vector<CaseRun> coldRuns(PikSolver& solver) {
  std::mt19937 rng(5);
  std::vector<CaseRun> runs;
  for (int c = 0; c < kCases; ++c) {
    const BodyVector truth = randomBalancedAngles(solver.model(), rng);
    BodyKinematics kin = testing::standingKinematics(solver.model());
    forwardKinematics(solver.model(), truth, kin);
    solver.reset();
    runs.push_back(runCase(solver, wristGoalsOf(kin), 20));
  }
  return runs;
}

std::ptrdiff_t converged(const std::vector<CaseRun>& runs) {
  return std::count_if(runs.begin(), runs.end(), [](const CaseRun& r) { return r.iterations_to_1mm > 0; });
}

// ReachLab adds the true head goal of each random posture (a trunk level below the wrists) and
// the thorax facing. Moving the trunk to a random lean in the wrists' null space costs wrist
// accuracy to second order, so cold starts from the rest posture to extreme trunk postures
// converge more slowly (measured: 99.1 % tracking, 91.3 % cold, against 99.8 / 96.1 % for the
// paper's stack); on the built-in motions the reachable wrists stay within 1 mm
// (tests/pipeline/pik_hierarchy_truth_test.cpp). Its whole-body masses balance before each
// step and leave the arms' share of the CoM to the next one (PikSolver::balanceJacobian), so
// after the first iteration the CoM lags by that share of the first arm motion (measured max:
// 4 mm tracking, 12.7 mm from the rest posture; the paper's stack 0.2 mm). These bounds guard
// those costs.
// The virtual-foot body's mechanics (--pik-body virtual_foot; the default legged body balances
// toward the feet and the measured CoG, not onto the calibration CoM these cases are made for).
TEST(PikConvergence, ReachLabHierarchyTrackingAndColdStart) {
  PikSettings settings = measurementSettings(PikHierarchy::ReachLab);
  settings.body.layout = BodyLayout::VirtualFoot;
  PikSolver solver(defaultSkeleton(1.75), settings);
  const std::vector<CaseRun> tracking = trackingRuns(solver);
  printDistribution("reachlab tracking", tracking, 5);
  EXPECT_GE(converged(tracking), 0.985 * kCases);
  const std::vector<CaseRun> cold = coldRuns(solver);
  printDistribution("reachlab cold", cold, 20);
  EXPECT_GE(converged(cold), 0.90 * kCases);
  for (const CaseRun& r : tracking) EXPECT_LT(r.com_after_first, 6e-3);
  for (const CaseRun& r : cold) EXPECT_LT(r.com_after_first, 0.015);
}

TEST(PikConvergence, TrackingStartReachesOneMillimetreWithinFiveIterations) {
  PikSolver solver(defaultSkeleton(1.75), measurementSettings());
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> perturb(-0.1, 0.1);
  std::vector<CaseRun> runs;
  for (int c = 0; c < kCases; ++c) {
    const BodyVector truth = randomBalancedAngles(solver.model(), rng);
    BodyKinematics kin = testing::standingKinematics(solver.model());
    forwardKinematics(solver.model(), truth, kin);
    const EffectorGoals goals = wristGoalsOf(kin);
    BodyVector start = truth;
    for (int d = 0; d < kBodyDofs; ++d) start[d] += perturb(rng);
    solver.setJointAngles(start);
    runs.push_back(runCase(solver, goals, 5));
  }
  printDistribution("tracking", runs, 5);
  const auto ok =
      std::count_if(runs.begin(), runs.end(), [](const CaseRun& r) { return r.iterations_to_1mm > 0; });
  EXPECT_GE(ok, 0.995 * kCases);
  for (const CaseRun& r : runs) EXPECT_LT(r.com_after_first, 1e-3);
}

TEST(PikConvergence, ColdStartReachesOneMillimetreWithinTwentyIterations) {
  PikSolver solver(defaultSkeleton(1.75), measurementSettings());
  std::mt19937 rng(5);
  std::vector<CaseRun> runs;
  for (int c = 0; c < kCases; ++c) {
    const BodyVector truth = randomBalancedAngles(solver.model(), rng);
    BodyKinematics kin = testing::standingKinematics(solver.model());
    forwardKinematics(solver.model(), truth, kin);
    solver.reset();
    runs.push_back(runCase(solver, wristGoalsOf(kin), 20));
  }
  printDistribution("cold", runs, 20);
  const auto ok =
      std::count_if(runs.begin(), runs.end(), [](const CaseRun& r) { return r.iterations_to_1mm > 0; });
  EXPECT_GE(ok, 0.95 * kCases);
  for (const CaseRun& r : runs) EXPECT_LT(r.com_after_first, 1e-3);
}

}  // namespace
}  // namespace reachlab::ik
