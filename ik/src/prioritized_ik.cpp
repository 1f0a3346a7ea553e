#include "reachlab/ik/prioritized_ik.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <utility>

#include "basis_projection.h"
#include "reachlab/ik/body_model.h"

namespace reachlab::ik {

template <int Dofs, int MaxLevelRows>
PrioritizedIk<Dofs, MaxLevelRows>::PrioritizedIk(int dofs) : m_dofs(dofs) {
  if (dofs <= 0 || (Dofs != Eigen::Dynamic && dofs != Dofs))
    throw std::invalid_argument("PrioritizedIk: dofs must be positive and match the compile-time size");
  const double inf = std::numeric_limits<double>::infinity();
  m_lower.setConstant(dofs, -inf);
  m_upper.setConstant(dofs, inf);
  m_z.setZero(dofs);
  m_mask.setOnes(dofs);
  m_weight.setOnes(dofs);
  m_scale.setOnes(dofs);
  m_fixed_delta.setZero(dofs);
  m_scratch.setZero(dofs);
  m_y.setZero(std::max(dofs, MaxLevelRows));
  m_Jh.setZero(MaxLevelRows, dofs);
  m_row_copy.setZero(dofs);
  m_row_span.setZero(dofs);
  m_Q.setZero(dofs, dofs);
  m_e.setZero();
  m_lambda2.setZero();
  m_row_norm2.setZero();
  m_G.setZero();
}

template <int Dofs, int MaxLevelRows>
int PrioritizedIk<Dofs, MaxLevelRows>::addTask(const IkTaskConfig& config) {
  if (config.level < 0 || config.level >= kMaxIkLevels)
    throw std::invalid_argument("PrioritizedIk: task level " + std::to_string(config.level) + " outside 0.." +
                                std::to_string(kMaxIkLevels - 1));
  if (config.rows < 1 || config.rows > MaxLevelRows)
    throw std::invalid_argument("PrioritizedIk: task rows must be 1.." + std::to_string(MaxLevelRows));
  if (!(config.damping > 0.0) || !std::isfinite(config.damping))
    throw std::invalid_argument("PrioritizedIk: task damping must be a positive finite number");
  if (!(config.max_error_norm > 0.0))
    throw std::invalid_argument("PrioritizedIk: task max_error_norm must be positive (infinity for none)");
  int level_rows = config.rows;
  for (int t : m_level_tasks[config.level]) level_rows += m_tasks[t].config.rows;
  if (level_rows > MaxLevelRows)
    throw std::invalid_argument("PrioritizedIk: level " + std::to_string(config.level) + " would have " +
                                std::to_string(level_rows) + " rows, more than " +
                                std::to_string(MaxLevelRows));
  Task task;
  task.config = config;
  task.J.setZero(config.rows, m_dofs);
  task.e.setZero(config.rows);
  m_tasks.push_back(std::move(task));
  m_level_tasks[config.level].push_back(static_cast<int>(m_tasks.size()) - 1);
  return static_cast<int>(m_tasks.size()) - 1;
}

template <int Dofs, int MaxLevelRows>
void PrioritizedIk<Dofs, MaxLevelRows>::setWeights(const Vector& weights) {
  m_weight = weights;
}

template <int Dofs, int MaxLevelRows>
void PrioritizedIk<Dofs, MaxLevelRows>::setLimits(const Vector& lower, const Vector& upper) {
  m_lower = lower;
  m_upper = upper;
}

// Stacks the level's active tasks straight into the solve's inputs: m_Jh = J W (columns scaled,
// clamped ones zero) and m_e = the error cut to its validity domain minus J Δθ (the residual
// against the step so far, clamped joints included). Row by row, with the arithmetic of the
// whole-level expressions it replaces (no stacked copy of J is needed).
template <int Dofs, int MaxLevelRows>
int PrioritizedIk<Dofs, MaxLevelRows>::gatherLevel(int level, const Vector& delta) {
  int m = 0;
  for (int t : m_level_tasks[level]) {
    const Task& task = m_tasks[t];
    if (!task.active) continue;
    const int r = task.config.rows;
    const double norm = task.e.norm();
    const double scale = norm > task.config.max_error_norm ? task.config.max_error_norm / norm : 1.0;
    for (int i = 0; i < r; ++i) {
      m_Jh.row(m + i) = task.J.row(i).cwiseProduct(m_scale.transpose());
      m_e[m + i] = scale * task.e[i] - task.J.row(i).dot(delta);
    }
    m_lambda2.segment(m, r).setConstant(task.config.damping * task.config.damping);
    m += r;
  }
  return m;
}

// Pivoted modified Gram–Schmidt of the projected rows m_Jh (already orthogonal to Q up to
// rounding): appends an orthonormal basis of their span to Q. Rows left with less than
// m_rank_tol of their unprojected norm are dependent and dropped: this is the rank threshold.
// Works in m_Jh itself (the level's step has been taken from it already).
template <int Dofs, int MaxLevelRows>
void PrioritizedIk<Dofs, MaxLevelRows>::appendBasis(int rows) {
  std::array<double, MaxLevelRows> norm2{};
  std::array<bool, MaxLevelRows> used{};
  for (int i = 0; i < rows; ++i) norm2[i] = m_Jh.row(i).squaredNorm();
  const double tol2 = m_rank_tol * m_rank_tol;
  for (int k = 0; k < rows && m_rank < m_dofs; ++k) {
    int best = -1;
    double best_norm2 = 0.0;
    for (int i = 0; i < rows; ++i) {  // selects, not branches: which row wins is data, unpredictable
      const bool better = !used[i] && norm2[i] > best_norm2;
      best = better ? i : best;
      best_norm2 = better ? norm2[i] : best_norm2;
    }
    if (best < 0) break;
    used[best] = true;
    // The tracked norm drifts by cancellation; decide the rank on the exact one.
    best_norm2 = m_Jh.row(best).squaredNorm();
    if (!(best_norm2 > tol2 * m_row_norm2[best] && best_norm2 > 1e-300)) {
      --k;
      continue;  // dependent on the rows and levels above: no new direction
    }
    auto v = m_Jh.row(best);
    v /= std::sqrt(best_norm2);
    // "Twice is enough": a row that lost most of its norm to the projections carries their
    // rounding (≈ ε / remaining fraction); project it once more against the whole basis.
    if (best_norm2 < 1e-4 * m_row_norm2[best] && m_rank > 0) {
      projectOutBasis(best);
      v.normalize();
    }
    m_Q.row(m_rank) = v;
    ++m_rank;
    // The new direction in registers for the other rows (fixed Dofs; a member when Dynamic).
    Row local_direction;
    Row& direction = Dofs == Eigen::Dynamic ? m_row_copy : local_direction;
    direction = v;
    for (int i = 0; i < rows; ++i) {
      if (used[i]) continue;
      const double d = m_Jh.row(i).dot(direction);
      m_Jh.row(i) -= d * direction;
      norm2[i] -= d * d;
    }
  }
}

// Removes the basis' span from row i of m_Jh: Ĵ_i −= Σ_r (Ĵ_i · Q_r) Q_r, every coordinate
// taken from the unprojected row (classical Gram–Schmidt against the orthonormal Q), each sum
// in the order the block products Ĵ Qᵀ and (Ĵ Qᵀ) Q summed it. Row by row on fixed-size rows
// held in registers: the block products' dynamic inner size (the rank) kept Eigen from
// unrolling them, and this is a third of their instructions.
template <int Dofs, int MaxLevelRows>
void PrioritizedIk<Dofs, MaxLevelRows>::projectOutBasis(int i) {
  if constexpr (Dofs == detail::kBasisRowLength) {  // the body's 15 dofs: the same sums, maybe in AVX2
    detail::removeBasisSpan(m_Q.data(), m_rank, m_Jh.row(i).data());
    return;
  }
  // Fixed Dofs: local rows the compiler keeps in registers; Dynamic: the members (no allocation).
  Row local_copy, local_span;
  Row& copy = Dofs == Eigen::Dynamic ? m_row_copy : local_copy;
  Row& span = Dofs == Eigen::Dynamic ? m_row_span : local_span;
  auto row = m_Jh.row(i);
  copy = row;
  span.setZero();
  for (int r = 0; r < m_rank; ++r) span.noalias() += copy.dot(m_Q.row(r)) * m_Q.row(r);
  row -= span;
}

// Solves (L Lᵀ) y = m_e for the M x M SPD matrix in m_G's lower triangle (overwritten by L);
// y goes to m_y. Hand-written: at M <= 12 Eigen's general LLT costs more in dispatch than in
// flops. M is a template argument (choleskySolve picks it) so the loops unroll; the order of
// every sum is the same for any M.
template <int Dofs, int MaxLevelRows>
template <int M>
void PrioritizedIk<Dofs, MaxLevelRows>::choleskySolveFixed() {
  for (int j = 0; j < M; ++j) {
    double d = m_G(j, j);
    for (int k = 0; k < j; ++k) d -= m_G(j, k) * m_G(j, k);
    d = std::sqrt(std::max(d, 1e-300));
    m_G(j, j) = d;
    for (int i = j + 1; i < M; ++i) {
      double v = m_G(i, j);
      for (int k = 0; k < j; ++k) v -= m_G(i, k) * m_G(j, k);
      m_G(i, j) = v / d;
    }
  }
  for (int i = 0; i < M; ++i) {
    double v = m_e[i];
    for (int k = 0; k < i; ++k) v -= m_G(i, k) * m_y[k];
    m_y[i] = v / m_G(i, i);
  }
  for (int i = M - 1; i >= 0; --i) {
    double v = m_y[i];
    for (int k = i + 1; k < M; ++k) v -= m_G(k, i) * m_y[k];
    m_y[i] = v / m_G(i, i);
  }
}

template <int Dofs, int MaxLevelRows>
template <std::size_t... M>
constexpr auto PrioritizedIk<Dofs, MaxLevelRows>::choleskySolvers(std::index_sequence<M...>) {
  return std::array<void (PrioritizedIk::*)(), sizeof...(M)>{
      &PrioritizedIk::choleskySolveFixed<int(M) + 1>...};
}

template <int Dofs, int MaxLevelRows>
void PrioritizedIk<Dofs, MaxLevelRows>::choleskySolve(int m) {
  static constexpr auto solvers = choleskySolvers(std::make_index_sequence<MaxLevelRows>{});
  (this->*solvers[static_cast<std::size_t>(m - 1)])();
}

template <int Dofs, int MaxLevelRows>
void PrioritizedIk<Dofs, MaxLevelRows>::solveLevels(Vector& delta, int deepest_level,
                                                    bool with_optimisation) {
  delta = m_fixed_delta;
  m_rank = 0;
  m_report.level_count = 0;
  int last_level = -1;
  for (int level = 0; level <= deepest_level; ++level)
    if (!m_level_tasks[level].empty()) last_level = level;
  const bool z_nonzero = with_optimisation && !m_z.isZero(0.0);
  for (int level = 0; level <= deepest_level; ++level) {
    if (m_level_tasks[level].empty()) continue;
    const int m = gatherLevel(level, delta);
    const int slot = m_report.level_count++;
    m_report.level_rows[slot] = m;
    m_report.level_rank[slot] = 0;
    if (m == 0) continue;
    auto Jh = m_Jh.topRows(m);
    // Ĵ = J W P with P = D − QᵀQ, in weighted coordinates φ (θ = W φ): the columns are scaled
    // and the clamped ones zero (gatherLevel); remove the higher levels' span.
    for (int i = 0; i < m; ++i) m_row_norm2[i] = Jh.row(i).squaredNorm();
    if (m_rank > 0)
      for (int i = 0; i < m; ++i) projectOutBasis(i);
    // Damped Gram Ĵ Ĵᵀ + Λ² (SPD since every λ > 0): Cholesky in place, lower triangle.
    for (int i = 0; i < m; ++i) {
      Row local_row;  // row i in registers across its dot products (fixed Dofs)
      Row& row = Dofs == Eigen::Dynamic ? m_row_copy : local_row;
      row = Jh.row(i);
      for (int j = 0; j <= i; ++j) m_G(i, j) = row.dot(Jh.row(j));
    }
    for (int i = 0; i < m; ++i) m_G(i, i) += m_lambda2[i];
    choleskySolve(m);
    // Ĵᵀ y, row by row (each coefficient summed over the rows in order, as the product did).
    m_scratch.setZero();
    for (int i = 0; i < m; ++i) m_scratch.noalias() += m_y[i] * Jh.row(i).transpose();
    delta += m_scratch.cwiseProduct(m_weight);
    const int before = m_rank;
    if (level != last_level || z_nonzero) appendBasis(m);
    m_report.level_rank[slot] = m_rank - before;
  }
  if (!with_optimisation) return;
  // Lowest level: the joint-space vector projected on what the tasks leave free. z is a θ
  // increment, so it enters the weighted coordinates as W⁻¹ z (unchanged when no task acts).
  m_scratch = m_z.cwiseProduct(m_mask).cwiseQuotient(m_weight);
  if (m_rank > 0) {
    m_y.head(m_rank).noalias() = m_Q.topRows(m_rank).lazyProduct(m_scratch);
    // Qᵀ y as a sum of basis rows, in the order the transposed product summed it (over r, from 0):
    // on fixed-size rows in registers; the product's run-time inner size (the rank) was not unrolled.
    Row local_span;
    Row& span = Dofs == Eigen::Dynamic ? m_row_span : local_span;
    span.setZero();
    for (int r = 0; r < m_rank; ++r) span.noalias() += m_y[r] * m_Q.row(r);
    m_scratch -= span.transpose();
  }
  delta += m_scratch.cwiseProduct(m_weight);
}

template <int Dofs, int MaxLevelRows>
const IkStepReport& PrioritizedIk<Dofs, MaxLevelRows>::step(const Vector& theta, Vector& delta) {
  return stepLevels(theta, delta, kMaxIkLevels - 1, true);
}

template <int Dofs, int MaxLevelRows>
const IkStepReport& PrioritizedIk<Dofs, MaxLevelRows>::stepLevels(const Vector& theta, Vector& delta,
                                                                  int deepest_level) {
  return stepLevels(theta, delta, deepest_level, false);
}

template <int Dofs, int MaxLevelRows>
const IkStepReport& PrioritizedIk<Dofs, MaxLevelRows>::stepLevels(const Vector& theta, Vector& delta,
                                                                  int deepest_level, bool with_optimisation) {
  deepest_level = std::clamp(deepest_level, 0, kMaxIkLevels - 1);
  m_mask.setOnes();
  m_scale = m_weight;
  m_fixed_delta.setZero();
  m_report.clamp_passes = 0;
  m_report.clamped_count = 0;
  m_report.limits_forced = false;
  for (;;) {
    solveLevels(delta, deepest_level, with_optimisation);
    ++m_report.clamp_passes;
    int newly = 0;
    for (int j = 0; j < m_dofs; ++j) {
      if (m_mask[j] == 0.0) continue;
      const double next = theta[j] + delta[j];
      if (next > m_upper[j] || next < m_lower[j]) {
        m_mask[j] = 0.0;
        m_scale[j] = 0.0;
        m_fixed_delta[j] = (next > m_upper[j] ? m_upper[j] : m_lower[j]) - theta[j];
        ++newly;
      }
    }
    m_report.clamped_count += newly;
    if (newly == 0) break;
    if (m_report.clamped_count >= m_dofs) {  // every joint held: nothing left to solve
      delta = m_fixed_delta;
      break;
    }
    if (m_report.clamp_passes > m_dofs) {  // cannot happen (each pass fixes a joint); be safe
      m_report.limits_forced = true;
      for (int j = 0; j < m_dofs; ++j)
        delta[j] = std::clamp(theta[j] + delta[j], m_lower[j], m_upper[j]) - theta[j];
      break;
    }
  }
  return m_report;
}

template class PrioritizedIk<kBodyDofs>;
template class PrioritizedIk<Eigen::Dynamic>;

}  // namespace reachlab::ik
