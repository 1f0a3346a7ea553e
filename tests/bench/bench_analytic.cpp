// Cost of one full analytic solve (paper §5: trunk from head/CoG/hands, both arms with the
// coarse+fine swivel search) on a cycle of varied reachable and unreachable goal sets.
#include <benchmark/benchmark.h>

#include <random>
#include <vector>

#include "reachlab/ik/analytic_solver.h"

namespace {

using namespace reachlab::ik;

std::vector<EffectorGoals> goalCycle(const Skeleton& sk, const Eigen::Vector3d& rest_com) {
  std::mt19937 rng(17);
  std::uniform_real_distribution<double> box(-0.55, 0.55), small(-0.08, 0.08);
  std::vector<EffectorGoals> frames(256);
  for (EffectorGoals& g : frames) {
    g.head_W = sk.rest(Joint::Head) + Eigen::Vector3d(small(rng), small(rng), small(rng));
    g.cog_W = rest_com + Eigen::Vector3d(small(rng), small(rng), 0.3 * small(rng));
    g.wrist_left_W = sk.rest(Joint::ShoulderLeft) + Eigen::Vector3d(box(rng) + 0.2, box(rng), box(rng));
    g.wrist_right_W = sk.rest(Joint::ShoulderRight) + Eigen::Vector3d(box(rng) + 0.2, box(rng), box(rng));
  }
  return frames;
}

void runSolves(benchmark::State& state, const AnalyticSettings& settings) {
  const Skeleton sk = defaultSkeleton(1.75);
  AnalyticSolver solver(sk, settings);
  const std::vector<EffectorGoals> frames = goalCycle(sk, solver.posture().com_W);
  std::size_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(solver.solve(frames[i]).p_W[index(Joint::WristLeft)]);
    i = (i + 1) % frames.size();
  }
}

void BM_AnalyticSolve(benchmark::State& state) {
  runSolves(state, AnalyticSettings{});
}
BENCHMARK(BM_AnalyticSolve)->Repetitions(9)->ReportAggregatesOnly(true);

// The paper's search: only the best coarse sample refined (83 candidates per arm).
void BM_AnalyticSolvePaperSearch(benchmark::State& state) {
  AnalyticSettings settings;
  settings.swivel_refined_minima = 1;
  runSolves(state, settings);
}
BENCHMARK(BM_AnalyticSolvePaperSearch)->Repetitions(9)->ReportAggregatesOnly(true);

// Hand attraction only: no trunk orientation from the CoG.
void BM_AnalyticSolveWithoutCog(benchmark::State& state) {
  AnalyticSettings settings;
  settings.use_cog = false;
  runSolves(state, settings);
}
BENCHMARK(BM_AnalyticSolveWithoutCog)->Repetitions(9)->ReportAggregatesOnly(true);

}  // namespace

namespace {
// Everything but the swivel search (two coarse samples, no refinement): the fixed cost.
void BM_AnalyticSolveNoSwivelSearch(benchmark::State& state) {
  reachlab::ik::AnalyticSettings settings;
  settings.swivel_coarse_step = 3.14159;
  settings.swivel_fine_step = 0.01;
  settings.swivel_fine_half_range = 0.0;
  settings.swivel_refined_minima = 1;
  runSolves(state, settings);
}
BENCHMARK(BM_AnalyticSolveNoSwivelSearch)->Repetitions(9)->ReportAggregatesOnly(true);
}  // namespace
