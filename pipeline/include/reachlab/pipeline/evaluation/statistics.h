// The order statistics every report uses, defined once (collide took the upper middle element,
// the evaluation's error summary too, while bench and evaluate averaged the two middle ones).
#pragma once

#include <vector>

namespace reachlab::pipeline {

// Of a sorted sample: the middle element, or the mean of the two middle ones; 0 when empty.
double medianOfSorted(const std::vector<double>& sorted);
// The same of an unsorted sample (sorts its copy).
double medianOf(std::vector<double> values);
// Of a sorted sample: the nearest-rank 95th percentile (the ceil(0.95 n)-th smallest); 0 when empty.
double p95OfSorted(const std::vector<double>& sorted);

}  // namespace reachlab::pipeline
