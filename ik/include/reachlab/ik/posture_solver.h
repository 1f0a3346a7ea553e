// The interface both IK solvers implement (analytic, numeric prioritized), so the pipeline,
// reanalysis and the GUI can run either, or both side by side, through one call per frame.
#pragma once

#include "reachlab/ik/goals.h"
#include "reachlab/ik/posture.h"

namespace reachlab::ik {

class PostureSolver {
 public:
  virtual ~PostureSolver() = default;
  virtual SolverKind kind() const = 0;
  // Back to the calibration posture of the solver's skeleton (start of a clip, after a loss).
  virtual void reset() = 0;
  // One frame: goals (world frame, metres; any may be absent) → posture, starting from the
  // previous frame's posture. Never throws: expected failures are in posture.stats.status and
  // the last valid posture is kept. No heap allocation after construction and the first call.
  // Sets posture.stats.solve_time_us: the pipeline's stage time is this measurement.
  virtual const Posture& solve(const EffectorGoals& goals) = 0;
  // The posture of the last solve (or the calibration posture after reset()).
  virtual const Posture& posture() const = 0;
};

}  // namespace reachlab::ik
