#include "reachlab/ik/dual_solver.h"

namespace reachlab::ik {

DualSolver::DualSolver(const Skeleton& skeleton, const DualSolverSettings& settings)
    : DualSolver(std::make_unique<AnalyticSolver>(skeleton, settings.analytic),
                 std::make_unique<PikSolver>(skeleton, settings.numeric), settings.selection) {}

DualSolver::DualSolver(std::unique_ptr<PostureSolver> analytic, std::unique_ptr<PostureSolver> numeric,
                       SolverSelection selection)
    : m_analytic(std::move(analytic)), m_numeric(std::move(numeric)), m_selection(selection) {
  m_not_run_analytic.solver = SolverKind::Analytic;
  m_not_run_numeric.solver = SolverKind::Numeric;
}

bool DualSolver::runs(SolverKind slot) const {
  if (slot == SolverKind::Analytic)
    return m_analytic && (m_selection == SolverSelection::Analytic || m_selection == SolverSelection::Both);
  return m_numeric && (m_selection == SolverSelection::Numeric || m_selection == SolverSelection::Both);
}

void DualSolver::reset() {
  if (m_analytic) m_analytic->reset();
  if (m_numeric) m_numeric->reset();
  m_analytic_out = &m_not_run_analytic;
  m_numeric_out = &m_not_run_numeric;
}

void DualSolver::solve(const EffectorGoals& goals) {
  m_analytic_out = runs(SolverKind::Analytic) ? &m_analytic->solve(goals) : &m_not_run_analytic;
  m_numeric_out = runs(SolverKind::Numeric) ? &m_numeric->solve(goals) : &m_not_run_numeric;
}

}  // namespace reachlab::ik
