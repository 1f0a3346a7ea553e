// Cost of the numeric prioritized IK: one full PikSolver iteration (FK, Jacobians, 3 levels,
// optimisation, clamping loop, balance corrector), 1/5/10/20 steps per frame, and the general
// solver's step on 15/30/60-dof chains with growing task rows.
#include <benchmark/benchmark.h>

#include <cmath>
#include <random>
#include <vector>

#include "reachlab/ik/pik_solver.h"
#include "reachlab/ik/prioritized_ik.h"

namespace {

using namespace reachlab::ik;

// A smooth reaching motion (every dof a sinusoid inside its limits), sampled at 30 fps, as
// wrist goals: each solve starts from the previous frame's posture, like live tracking.
std::vector<EffectorGoals> trackingGoals(const BodyModel& model, int frames) {
  std::vector<EffectorGoals> goals;
  BodyKinematics kin;
  const JointLimits& lim = model.limits();
  for (int f = 0; f < frames; ++f) {
    BodyVector q;
    for (int d = 0; d < kBodyDofs; ++d) {
      const double mid = 0.5 * (lim.lower[d] + lim.upper[d]), half = 0.25 * (lim.upper[d] - lim.lower[d]);
      q[d] = mid + half * std::sin(0.7 * f / 30.0 * (1.0 + 0.13 * d) + d);
    }
    q.head<2>().setZero();
    forwardKinematics(model, q, kin);
    EffectorGoals g;
    g.wrist_left_W = kin.position(Joint::WristLeft);
    g.wrist_right_W = kin.position(Joint::WristRight);
    g.head_W = kin.position(Joint::Head);  // used by the ReachLab hierarchy only
    goals.push_back(g);
  }
  return goals;
}

// Every step runs: tolerance 0 and no stall test, so `steps` (the first argument) iterations are
// always done, on goals of a motion of the solver's own body.
void runSteps(benchmark::State& state, PikSettings settings) {
  settings.tolerance = 0.0;
  settings.stall_threshold = 0.0;
  PikSolver solver(defaultSkeleton(1.75), settings);
  const std::vector<EffectorGoals> goals = trackingGoals(solver.model(), 300);
  const int steps = static_cast<int>(state.range(0));
  std::size_t frame = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(solver.solve(goals[frame], steps).stats.iterations);
    frame = (frame + 1) % goals.size();
  }
  state.SetItemsProcessed(state.iterations() * steps);  // items = PIK iterations
}

// Second argument: the PikHierarchy (0 paper, 1 ReachLab), both on the virtual foot (the paper's
// body, which the paper hierarchy always uses): since the legs became the default (869c46f) the
// ReachLab rows measured the legged body, the same as BM_PikStepsOnLegs below.
void BM_PikSteps(benchmark::State& state) {
  PikSettings settings;
  settings.hierarchy = static_cast<PikHierarchy>(state.range(1));
  settings.body.layout = BodyLayout::VirtualFoot;
  runSteps(state, settings);
}
BENCHMARK(BM_PikSteps)
    ->ArgsProduct({{1, 5, 10, 20}, {0, 1}})
    ->ArgNames({"steps", "hierarchy"})
    ->Unit(benchmark::kMicrosecond);

// The ReachLab PIK on legs (--pik-body pelvis: the pelvis' translations, two-bone legs, the leg
// extension and reach rows), goals from a motion of that body; issue 17 bounds its iteration at
// 6 us as the virtual foot's.
void BM_PikStepsOnLegs(benchmark::State& state) {
  PikSettings settings;
  settings.body.layout = BodyLayout::Pelvis;
  runSteps(state, settings);
}
BENCHMARK(BM_PikStepsOnLegs)->Arg(1)->Arg(5)->ArgNames({"steps"})->Unit(benchmark::kMicrosecond);

// FK + the three Jacobians alone, for the cost split.
void BM_PikKinematics(benchmark::State& state) {
  const BodyModel model(defaultSkeleton(1.75));
  BodyKinematics kin;
  PointJacobian J;
  BodyVector q = model.restAngles();
  q.setConstant(0.1);
  for (auto _ : state) {
    forwardKinematics(model, q, kin);
    comJacobian(model, kin, J);
    benchmark::DoNotOptimize(J(0, 0));
    for (Joint j : {Joint::WristLeft, Joint::WristRight, Joint::ShoulderLeft, Joint::ShoulderRight}) {
      pointJacobian(model, kin, j, J);
      benchmark::DoNotOptimize(J(0, 0));
    }
    q[3] += 1e-9;
  }
}
BENCHMARK(BM_PikKinematics)->Unit(benchmark::kMicrosecond);

// The general solver's step alone on a chain of `dofs` joints with three levels of `rows`
// rows each (random dense Jacobians, no limit active): how cost grows with dofs and rows.
template <int Dofs>
void chainStep(benchmark::State& state) {
  const int dofs = static_cast<int>(state.range(0));
  const int rows = static_cast<int>(state.range(1));
  PrioritizedIk<Dofs> ik(dofs);
  std::mt19937 rng(1);
  std::normal_distribution<double> n(0.0, 1.0);
  for (int level = 0; level < 3; ++level) {
    IkTaskConfig config;
    config.level = level;
    config.rows = rows;
    config.damping = 0.01;
    const int t = ik.addTask(config);
    for (int i = 0; i < ik.jacobian(t).size(); ++i) ik.jacobian(t).data()[i] = n(rng);
    for (int i = 0; i < rows; ++i) ik.error(t)[i] = 0.01 * n(rng);
  }
  typename PrioritizedIk<Dofs>::Vector theta, delta;
  theta.setZero(dofs);
  delta.setZero(dofs);
  for (int i = 0; i < dofs; ++i) ik.optimisation()[i] = 0.01 * n(rng);
  for (auto _ : state) {
    ik.step(theta, delta);
    benchmark::DoNotOptimize(delta.data());
  }
}
void BM_ChainStepDynamic(benchmark::State& state) {
  chainStep<Eigen::Dynamic>(state);
}
void BM_ChainStepFixed15(benchmark::State& state) {
  chainStep<kBodyDofs>(state);
}
BENCHMARK(BM_ChainStepFixed15)->Args({15, 2})->Args({15, 4})->Args({15, 6})->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_ChainStepDynamic)->ArgsProduct({{15, 30, 60}, {2, 4, 6, 12}})->Unit(benchmark::kMicrosecond);

}  // namespace
