// Runs the analytic solver, the numeric (PIK) one or both on the same goals each frame, so
// reanalysis, evaluation and the GUI get the two postures side by side from one call.
#pragma once

#include <memory>

#include "reachlab/ik/analytic_solver.h"
#include "reachlab/ik/pik_solver.h"
#include "reachlab/ik/posture_solver.h"

namespace reachlab::ik {

// Which solvers run. The values match pipeline::SolverMode's (which adds None = 0).
enum class SolverSelection : int { Analytic = 1, Numeric = 2, Both = 3 };

struct DualSolverSettings {
  SolverSelection selection = SolverSelection::Both;
  AnalyticSettings analytic;
  PikSettings numeric;
};

class DualSolver {
 public:
  // Builds an AnalyticSolver and a PikSolver for the skeleton. Throws std::invalid_argument
  // (from either solver, naming the field) for bad settings. Allocates here only.
  explicit DualSolver(const Skeleton& skeleton, const DualSolverSettings& settings = {});
  // Any two solvers in the two slots (either may be null: that slot never runs).
  DualSolver(std::unique_ptr<PostureSolver> analytic, std::unique_ptr<PostureSolver> numeric,
             SolverSelection selection = SolverSelection::Both);

  // Takes effect from the next solve(). A solver switched back on resumes from its last posture.
  void setSelection(SolverSelection selection) { m_selection = selection; }
  SolverSelection selection() const { return m_selection; }
  bool runs(SolverKind slot) const;

  void reset();
  // Runs the selected solvers on the goals (world frame, metres). Never throws; no allocation
  // beyond what the solvers do (neither of ours allocates after construction).
  void solve(const EffectorGoals& goals);

  // The slot's posture of the last solve(); when the slot did not run: valid == false and
  // stats.status == NotRun.
  const Posture& analytic() const { return *m_analytic_out; }
  const Posture& numeric() const { return *m_numeric_out; }
  // The solvers themselves (may be null), e.g. to change PIK steps between frames.
  PostureSolver* analyticSolver() { return m_analytic.get(); }
  PostureSolver* numericSolver() { return m_numeric.get(); }

 private:
  std::unique_ptr<PostureSolver> m_analytic, m_numeric;
  SolverSelection m_selection;
  Posture m_not_run_analytic, m_not_run_numeric;
  const Posture* m_analytic_out = &m_not_run_analytic;
  const Posture* m_numeric_out = &m_not_run_numeric;
};

}  // namespace reachlab::ik
