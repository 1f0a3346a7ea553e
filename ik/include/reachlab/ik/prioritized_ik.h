// A general prioritized IK step (Baerlocher & Boulic 2004): any number of tasks on strict
// priority levels, damped least squares per level, a joint-space vector last, joint limits.
#pragma once

#include <Eigen/Core>
#include <array>
#include <limits>
#include <utility>
#include <vector>

namespace reachlab::ik {

inline constexpr int kMaxIkLevels = 8;

struct IkTaskConfig {
  int level = 0;          // 0 = highest priority; < kMaxIkLevels
  int rows = 3;           // task dimension, 1..MaxLevelRows
  double damping = 0.01;  // λ of the damped inverse, in the task's units (m); must be > 0
  // Validity domain of the linearisation (paper §6.2): the error is scaled down to this norm.
  double max_error_norm = std::numeric_limits<double>::infinity();
};

struct IkStepReport {
  int clamp_passes = 0;        // prioritized solutions computed (1 = no joint hit a limit)
  int clamped_count = 0;       // joints held at a limit in the returned step
  bool limits_forced = false;  // the clamping loop ran out of passes and Δθ was cut to the limits
  int level_count = 0;         // non-empty levels solved
  std::array<int, kMaxIkLevels> level_rows{};  // active rows per level (priority order)
  std::array<int, kMaxIkLevels> level_rank{};  // rank of the projected level Jacobian
};

// One solver instance per thread. Dofs is the joint count at compile time (15 for the body;
// Eigen::Dynamic for any chain, sized at construction). Instantiated for 15 and Dynamic.
//
// Per iteration the caller writes each active task's Jacobian (rows x dofs, task units per
// radian) and error (goal − current, task units), the joint-space optimisation vector z
// (radians, already scaled: Δθ gets P z), then calls step(). A level's damped solution is
//   Ĵ = J P,  Δθ += Ĵᵀ (Ĵ Ĵᵀ + Λ²)⁻¹ (e − J Δθ),   P −= (orthonormal basis of Ĵ's rows)ᵀ(·)
// where P is kept implicitly as D − QᵀQ (D: free-joint mask, Q: orthonormal rows found so
// far by pivoted modified Gram–Schmidt with a rank threshold). The projectors are exact for
// the numerical rank; only the step is damped. Cost: linear in dofs, quadratic in rows.
// Clamping loop: a joint whose θ + Δθ would leave its range is fixed at the limit (its column
// removed from every level) and all levels are solved again, until no new joint violates.
template <int Dofs, int MaxLevelRows = 12>
class PrioritizedIk {
 public:
  using Vector = Eigen::Matrix<double, Dofs, 1>;
  using TaskJacobian = Eigen::Matrix<double, Eigen::Dynamic, Dofs, Eigen::RowMajor, MaxLevelRows, Dofs>;
  using TaskError = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, MaxLevelRows, 1>;

  // dofs must equal Dofs when Dofs is fixed. Limits start at ±infinity. Allocates.
  explicit PrioritizedIk(int dofs = Dofs);

  // Setup only (allocates). Throws std::invalid_argument on a bad level, rows or damping,
  // or when a level would exceed MaxLevelRows. Returns the task id. Tasks start active.
  int addTask(const IkTaskConfig& config);
  int taskCount() const { return static_cast<int>(m_tasks.size()); }
  int dofs() const { return m_dofs; }
  const IkTaskConfig& taskConfig(int task) const { return m_tasks[task].config; }

  // The caller's per-iteration inputs; sizes fixed at addTask (rows x dofs, rows).
  TaskJacobian& jacobian(int task) { return m_tasks[task].J; }
  TaskError& error(int task) { return m_tasks[task].e; }
  // An inactive task's rows are dropped (e.g. a wrist the vision lost).
  void setActive(int task, bool active) { m_tasks[task].active = active; }
  bool active(int task) const { return m_tasks[task].active; }
  Vector& optimisation() { return m_z; }

  // Per-dof weights w > 0 (default 1): the levels are solved in coordinates θ = W φ, so a
  // dof with a small weight takes a smaller share of every task (weighted least squares).
  void setWeights(const Vector& weights);
  // Radians. lower <= upper per dof; infinities allowed. Not checked per step.
  void setLimits(const Vector& lower, const Vector& upper);
  // Rows whose component outside the higher levels' row space is below this fraction of
  // their own norm count as dependent (rank deficiency).
  void setRankTolerance(double relative) { m_rank_tol = relative; }

  // Computes Δθ (radians) from the current θ: θ + Δθ stays within the limits (clamped
  // joints land exactly on theirs, up to rounding). No allocation for fixed Dofs; no throw.
  const IkStepReport& step(const Vector& theta, Vector& delta);
  // The same, solving only levels 0..deepest_level and leaving out the optimisation vector
  // (e.g. to re-satisfy the top level after a step). Other levels' inputs are not read.
  const IkStepReport& stepLevels(const Vector& theta, Vector& delta, int deepest_level);

  const IkStepReport& report() const { return m_report; }
  // 1 for joints free in the last step, 0 for joints the clamping loop held at a limit.
  const Vector& freeMask() const { return m_mask; }

 private:
  using LevelMatrix = Eigen::Matrix<double, MaxLevelRows, Dofs, Eigen::RowMajor>;
  using LevelVector = Eigen::Matrix<double, MaxLevelRows, 1>;
  using Gram = Eigen::Matrix<double, MaxLevelRows, MaxLevelRows>;
  using Basis = Eigen::Matrix<double, Dofs, Dofs, Eigen::RowMajor>;
  using Row = Eigen::Matrix<double, 1, Dofs>;

  struct Task {
    IkTaskConfig config;
    TaskJacobian J;
    TaskError e;
    bool active = true;
  };

  const IkStepReport& stepLevels(const Vector& theta, Vector& delta, int deepest_level,
                                 bool with_optimisation);
  int gatherLevel(int level, const Vector& delta);
  void solveLevels(Vector& delta, int deepest_level, bool with_optimisation);
  void projectOutBasis(int row);
  void appendBasis(int rows);
  void choleskySolve(int m);  // (Ĵ Ĵᵀ + Λ²) y = e for the level's m rows, into m_y
  template <int M>
  void choleskySolveFixed();
  template <std::size_t... M>
  static constexpr auto choleskySolvers(std::index_sequence<M...>);

  int m_dofs;
  std::vector<Task> m_tasks;
  std::array<std::vector<int>, kMaxIkLevels> m_level_tasks;
  Vector m_lower, m_upper, m_z, m_mask, m_weight, m_scale, m_fixed_delta, m_scratch;
  double m_rank_tol = 1e-6;
  LevelMatrix m_Jh;            // the level's rows: scaled, projected, then orthogonalised in place
  Row m_row_copy, m_row_span;  // projectOutBasis' scratch rows when Dofs is Dynamic
  LevelVector m_e, m_lambda2, m_row_norm2;
  // Small coefficient vectors (level rows or basis size): max(Dofs, MaxLevelRows) long.
  Eigen::Matrix<double, Eigen::Dynamic, 1, 0,
                (Dofs == Eigen::Dynamic ? Eigen::Dynamic : (Dofs > MaxLevelRows ? Dofs : MaxLevelRows)), 1>
      m_y;
  Gram m_G;
  Basis m_Q;
  int m_rank = 0;
  IkStepReport m_report;
};

}  // namespace reachlab::ik
