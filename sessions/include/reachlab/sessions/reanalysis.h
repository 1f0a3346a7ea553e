// Offline reanalysis: rerun the IK solvers (analytic, PIK with any step counts and settings)
// on a session's stored goals into a new named group /analyses/<name>; the recording itself
// is never modified.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "reachlab/ik/analytic_solver.h"
#include "reachlab/ik/pik_solver.h"
#include "reachlab/sessions/session_reader.h"

namespace reachlab::sessions {

struct ReanalysisOptions {
  std::string name;            // analysis group name: letters, digits, '-', '_', '.'
  bool analytic = false;       // one "analytic" track
  std::vector<int> pik_steps;  // one "pik_<n>" track per entry (n ≥ 1)
  ik::AnalyticSettings analytic_settings;
  ik::PikSettings pik_settings;  // `steps` is replaced by each entry of pik_steps
  bool overwrite = false;        // replace an existing analysis of that name
};

// Called every few hundred frames with the fraction done in [0, 1]; return false to cancel.
using ProgressCallback = std::function<bool(double fraction)>;

struct ReanalysisResult {
  Analysis analysis;         // settings and tracks computed (all frames unless cancelled)
  bool cancelled = false;    // nothing is written when cancelled
  double solve_seconds = 0;  // wall time of the solver loop (all tracks)
  std::size_t frames = 0;
};

// Runs the solvers over the reader's stored goals (no file access). Throws
// std::invalid_argument for bad options (naming the option) and FormatError when the
// session has no skeleton to build the solvers from.
ReanalysisResult computeIkReanalysis(const SessionReader& reader, const ReanalysisOptions& options,
                                     const ProgressCallback& progress = {});

// Writes `analysis` into /analyses/<name> of `path` (opened read-write only for this).
// Throws IoError when the file cannot be written (e.g. a crashed recording still marked open:
// the message says to run `h5clear -s`), std::invalid_argument when the name exists and not
// `overwrite`.
void writeAnalysis(const std::string& path, const Analysis& analysis, bool overwrite);

// Both steps: read and validate `path`, compute, write (unless cancelled).
ReanalysisResult reanalyze(const std::string& path, const ReanalysisOptions& options,
                           const ProgressCallback& progress = {});

}  // namespace reachlab::sessions
