// Evaluation of a session (paper §7.3, ALGORITHMS.md §6): Table 2 (wrist goal error per wrist,
// per solver, per PIK step count), Table 3 (per-stage time, median and p95), errors against
// ground truth, reach summary; as JSON, CSV and PNG plots of error over time.
#pragma once

#include <array>
#include <optional>
#include <string>
#include <vector>

#include "reachlab/ik/comparison_metrics.h"
#include "reachlab/ik/reach.h"
#include "reachlab/sessions/session_reader.h"

namespace reachlab::sessions {

// Error statistics of one norm sequence, metres.
struct ErrorSummary {
  std::size_t count = 0;
  double mean = 0, rmse = 0, stddev = 0, max = 0;  // mean is the paper's "RMSE" column (average norm)
};

struct TrackReport {
  std::string name;  // "recorded analytic", "recorded numeric", or "<analysis>/<track>"
  ik::SolverKind solver = ik::SolverKind::Analytic;
  int pik_steps = 0;
  std::size_t valid_frames = 0;
  std::array<ErrorSummary, 2> wrist_goal;  // ‖IK wrist − vision goal‖ per ik::Side
  // Against ground truth (when the session has it), per ik::ComparedPoint.
  std::optional<std::array<ErrorSummary, ik::kComparedPointCount>> truth;
  std::array<std::size_t, 6> status_counts{};  // per ik::SolveStatus
  // Per frame (for plots): wrist goal error per side, NaN when absent.
  std::vector<std::array<double, 2>> wrist_error_series;
};

struct StageTiming {
  std::string stage;
  std::size_t frames = 0;  // frames where the stage ran (time > 0)
  double median_us = 0, p95_us = 0;
};

struct SessionReport {
  std::string path;
  std::size_t frames = 0;
  double duration_s = 0;
  RecordingStatus recording;
  std::vector<TrackReport> tracks;
  std::vector<StageTiming> stages;
  std::optional<std::array<ErrorSummary, 3>> vision_truth;  // goals vs truth: head, wrist L, wrist R
  // The same for the goals of a vision reanalysis (when the report's analysis reran vision).
  std::optional<std::array<ErrorSummary, 3>> analysis_vision_truth;
  std::optional<ik::ReachSummary> reach;  // from /frames/reach when present
  std::vector<double> t_s;
};

// Builds the report for the recorded postures and, when `analysis` is given, every track of
// that analysis (std::invalid_argument when it does not exist).
SessionReport buildReport(const SessionReader& reader,
                          const std::optional<std::string>& analysis = std::nullopt);

std::string reportJson(const SessionReport& report);
// One CSV with a `table` column: table2 rows, truth rows, table3 rows.
std::string reportCsv(const SessionReport& report);
// Writes wrist_error_<track>.png (error over time, both wrists) per track into `dir`;
// returns the files written. Throws IoError when the directory cannot be written.
std::vector<std::string> writeErrorPlots(const SessionReport& report, const std::string& dir);

}  // namespace reachlab::sessions
