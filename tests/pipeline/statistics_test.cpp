// The one median and 95th percentile every report uses (issue 19: collide and the error
// summaries took the upper middle element, bench and evaluate the mean of the two middle ones).
#include "reachlab/pipeline/evaluation/statistics.h"

#include <gtest/gtest.h>

#include "reachlab/pipeline/evaluation/speed_benchmark.h"
#include "reachlab/pipeline/evaluation/tracking_evaluation.h"

namespace reachlab::pipeline {
namespace {

TEST(Statistics, MedianIsTheMiddleOrTheMeanOfTheTwoMiddles) {
  EXPECT_EQ(medianOf({}), 0.0);
  EXPECT_EQ(medianOf({7.0}), 7.0);
  EXPECT_EQ(medianOf({3.0, 1.0, 2.0}), 2.0);
  EXPECT_EQ(medianOf({4.0, 1.0, 3.0, 2.0}), 2.5);  // the upper middle would say 3
  EXPECT_EQ(medianOfSorted({1.0, 2.0, 10.0, 20.0}), 6.0);
}

TEST(Statistics, P95IsTheNearestRank) {
  std::vector<double> v;
  for (int i = 1; i <= 100; ++i) v.push_back(i);
  EXPECT_EQ(p95OfSorted(v), 95.0);
  EXPECT_EQ(p95OfSorted({1.0, 2.0}), 2.0);
  EXPECT_EQ(p95OfSorted({}), 0.0);
}

TEST(Statistics, EveryReportUsesTheSameDefinition) {
  const std::vector<double> even = {4.0, 1.0, 3.0, 2.0};
  EXPECT_EQ(summarizeTimings(even).median, 2.5);
  EXPECT_EQ(summarise(even).median, 2.5);
  EXPECT_EQ(summarizeTimings(even).p95, summarise(even).p95);
}

}  // namespace
}  // namespace reachlab::pipeline
