#include "gui/retunable_solver.h"

namespace reachlab::app {

RetunableSolver::RetunableSolver(const ik::Skeleton& skeleton, const ik::AnalyticSettings& settings)
    : m_kind(ik::SolverKind::Analytic),
      m_skeleton(skeleton),
      m_analytic_settings(settings),
      m_solver(std::make_unique<ik::AnalyticSolver>(skeleton, settings)) {}

RetunableSolver::RetunableSolver(const ik::Skeleton& skeleton, const ik::PikSettings& settings)
    : m_kind(ik::SolverKind::Numeric),
      m_skeleton(skeleton),
      m_pik_settings(settings),
      m_solver(std::make_unique<ik::PikSolver>(skeleton, settings)) {}

void RetunableSolver::setPikSteps(int steps) {
  if (m_kind != ik::SolverKind::Numeric) return;
  if (steps < 1) throw std::invalid_argument("PIK steps must be at least 1");
  m_pik_settings.steps = steps;
  static_cast<ik::PikSolver&>(*m_solver).setSteps(steps);
}

void RetunableSolver::setPikWristDamping(double damping_m) {
  if (m_kind != ik::SolverKind::Numeric || damping_m == m_pik_settings.wrist.damping) return;
  ik::PikSettings settings = m_pik_settings;
  settings.wrist.damping = damping_m;
  rebuildPik(settings);
}

void RetunableSolver::setPikHierarchy(ik::PikHierarchy hierarchy) {
  if (m_kind != ik::SolverKind::Numeric || hierarchy == m_pik_settings.hierarchy) return;
  ik::PikSettings settings = m_pik_settings;
  settings.hierarchy = hierarchy;
  rebuildPik(settings);
}

void RetunableSolver::setPikBody(ik::BodyLayout layout) {
  if (m_kind != ik::SolverKind::Numeric || layout == m_pik_settings.body.layout) return;
  ik::PikSettings settings = m_pik_settings;
  settings.body.layout = layout;
  rebuildPik(settings);
}

void RetunableSolver::rebuildPik(const ik::PikSettings& settings) {
  auto next = std::make_unique<ik::PikSolver>(m_skeleton, settings);  // throws for a bad value
  // Continue from where the old solver was, so the posture does not jump back to rest. Not across
  // bodies: their first dofs mean different things (the foot's tilts, the pelvis' translations),
  // so a new body starts standing.
  const auto& previous = static_cast<const ik::PikSolver&>(*m_solver);
  if (next->model().layout() == previous.model().layout()) next->setJointAngles(previous.jointAngles());
  m_pik_settings = settings;
  m_solver = std::move(next);
}

void RetunableSolver::setTrunkHandWeight(double weight) {
  if (m_kind != ik::SolverKind::Analytic || weight == m_analytic_settings.trunk_hand_weight) return;
  ik::AnalyticSettings settings = m_analytic_settings;
  settings.trunk_hand_weight = weight;
  rebuildAnalytic(settings);
}

void RetunableSolver::setAnalyticTrunkModel(ik::AnalyticTrunkModel model) {
  if (m_kind != ik::SolverKind::Analytic || model == m_analytic_settings.trunk_model) return;
  ik::AnalyticSettings settings = m_analytic_settings;
  settings.trunk_model = model;
  rebuildAnalytic(settings);
}

void RetunableSolver::rebuildAnalytic(const ik::AnalyticSettings& settings) {
  const std::string problem = ik::validateAnalyticSettings(settings);
  if (!problem.empty()) throw std::invalid_argument(problem);
  m_solver = std::make_unique<ik::AnalyticSolver>(m_skeleton, settings);
  m_analytic_settings = settings;
}

}  // namespace reachlab::app
