// The paper's Table 2 (imaginary box, 320x240, IK wrist error to its own vision goal, mm),
// printed beside our numbers by `evaluate` and `report`. By the paper's text its "RMSE"
// column is the average error norm (our `mean`).
#pragma once

#include <cstdlib>
#include <optional>

namespace reachlab::cli {

struct PaperRow {
  const char* solver;  // "analytic", "pik1", "pik5", "pik10", "pik20"
  int side;            // ik::Side (0 left, 1 right)
  double mean, stddev;
};

inline constexpr PaperRow kPaperTable2[] = {
    {"pik1", 1, 103.4, 133.3},  {"pik1", 0, 108.3, 142.5},  {"pik5", 1, 4.8, 12.0},  {"pik5", 0, 5.1, 12.3},
    {"pik10", 1, 2.6, 11.0},    {"pik10", 0, 2.3, 9.5},     {"pik20", 1, 2.5, 10.9}, {"pik20", 0, 2.3, 9.5},
    {"analytic", 1, 2.2, 10.9}, {"analytic", 0, 2.2, 10.0},
};

// The paper's row for a solver ("analytic" or PIK with `steps`) and side, when it has one.
inline std::optional<PaperRow> paperRow(bool analytic, int steps, int side) {
  for (const PaperRow& row : kPaperTable2) {
    const bool match = analytic ? row.solver[0] == 'a'
                                : row.solver[0] == 'p' && steps > 0 && std::atoi(row.solver + 3) == steps;
    if (match && row.side == side) return row;
  }
  return std::nullopt;
}

}  // namespace reachlab::cli
