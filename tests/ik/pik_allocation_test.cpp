// No heap allocation inside PikSolver::solve after warm-up: this binary's global operator new
// counts allocations while a flag is set (other tests in the binary are unaffected).
#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <new>
#include <random>

#include "pik_test_support.h"
#include "reachlab/ik/pik_solver.h"

namespace {
std::atomic<bool> g_counting{false};
std::atomic<long> g_allocations{0};
}  // namespace

void* operator new(std::size_t size) {
  if (g_counting.load(std::memory_order_relaxed)) g_allocations.fetch_add(1, std::memory_order_relaxed);
  if (void* p = std::malloc(size == 0 ? 1 : size)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t size) {
  return operator new(size);
}
void operator delete(void* p) noexcept {
  std::free(p);
}
void operator delete[](void* p) noexcept {
  std::free(p);
}
void operator delete(void* p, std::size_t) noexcept {
  std::free(p);
}
void operator delete[](void* p, std::size_t) noexcept {
  std::free(p);
}

namespace reachlab::ik {
namespace {

TEST(PikAllocation, SolveDoesNotAllocateAfterWarmUp) {
  PikSettings settings;
  settings.extra_tasks.push_back(PikExtraTask{});  // head task too
  PikSolver solver(defaultSkeleton(1.75), settings);
  std::mt19937 rng(41);
  std::vector<EffectorGoals> goals;
  for (int c = 0; c < 50; ++c) {
    BodyKinematics kin;
    forwardKinematics(solver.model(), testing::randomBalancedAngles(solver.model(), rng), kin);
    goals.push_back(testing::wristGoalsOf(kin));
    if (c % 5 == 0) goals.back().wrist_right_W.reset();
    if (c % 7 == 0) goals.back().head_W.reset();
  }
  goals.front().wrist_left_W->x() = std::numeric_limits<double>::quiet_NaN();  // invalid path too
  solver.solve(goals[1]);                                                      // warm-up

  // Sanity: the counter works.
  g_allocations = 0;
  g_counting = true;
  auto* probe = new int(3);
  g_counting = false;
  delete probe;
  ASSERT_EQ(g_allocations.load(), 1);

  g_allocations = 0;
  g_counting = true;
  int iterations = 0;
  for (int round = 0; round < 4; ++round)
    for (const EffectorGoals& g : goals) iterations += solver.solve(g, 10).stats.iterations;
  g_counting = false;
  EXPECT_EQ(g_allocations.load(), 0) << "over " << iterations << " iterations";
  EXPECT_GT(iterations, 200);
}

}  // namespace
}  // namespace reachlab::ik
