// A PostureSolver whose settings the GUI can change live: it owns the analytic or numeric
// solver and, when a setting that the solver fixes at construction changes (PIK damping and
// task hierarchy, analytic trunk weight and trunk model), builds a new one on the worker,
// carrying the joint state over.
#pragma once

#include <memory>

#include "reachlab/ik/analytic_solver.h"
#include "reachlab/ik/pik_solver.h"
#include "reachlab/ik/posture_solver.h"
#include "reachlab/ik/skeleton.h"

namespace reachlab::app {

class RetunableSolver final : public ik::PostureSolver {
 public:
  RetunableSolver(const ik::Skeleton& skeleton, const ik::AnalyticSettings& settings);
  RetunableSolver(const ik::Skeleton& skeleton, const ik::PikSettings& settings);

  ik::SolverKind kind() const override { return m_kind; }
  void reset() override { m_solver->reset(); }
  const ik::Posture& solve(const ik::EffectorGoals& goals) override { return m_solver->solve(goals); }
  const ik::Posture& posture() const override { return m_solver->posture(); }

  // Worker thread only (from a Runner command). Steps change in place; damping and trunk
  // weight rebuild the solver (allocates, between frames). Throw std::invalid_argument for
  // values the solver rejects, keeping the current solver.
  void setPikSteps(int steps);
  void setPikWristDamping(double damping_m);
  void setTrunkHandWeight(double weight);
  // The model variants (CLI --pik-hierarchy, --analytic-trunk): rebuild the solver, the PIK
  // continuing from its joint angles.
  void setPikHierarchy(ik::PikHierarchy hierarchy);
  void setPikBody(ik::BodyLayout layout);  // the ReachLab PIK's body (virtual foot or legs)
  void setAnalyticTrunkModel(ik::AnalyticTrunkModel model);

  const ik::AnalyticSettings& analyticSettings() const { return m_analytic_settings; }
  const ik::PikSettings& pikSettings() const { return m_pik_settings; }

 private:
  void rebuildPik(const ik::PikSettings& settings);
  void rebuildAnalytic(const ik::AnalyticSettings& settings);
  ik::SolverKind m_kind;
  ik::Skeleton m_skeleton;
  ik::AnalyticSettings m_analytic_settings;
  ik::PikSettings m_pik_settings;
  std::unique_ptr<ik::PostureSolver> m_solver;
};

}  // namespace reachlab::app
