// The prioritized IK's costliest loop for the 15-dof body (PrioritizedIk<15>): a row of a level's
// Jacobian made orthogonal to the higher levels' basis. Two forms that compute the same bits:
// Eigen's SSE2 code (any x86-64) and an AVX2 one, used where the CPU has AVX2 (3 % of the legged
// PIK iteration). Internal to reachlab::ik.
#pragma once

namespace reachlab::ik::detail {

inline constexpr int kBasisRowLength = 15;

// row −= Σ_r (row · basis_r) basis_r over the first `rank` rows of `basis` (15 doubles each,
// contiguous): every coefficient from the unprojected row (classical Gram–Schmidt against an
// orthonormal basis), each dot product summed in the order Eigen's unrolled SSE2 dot sums 15
// doubles, the span summed over r from 0. `row` must not overlap `basis`.
void removeBasisSpan(const double* basis, int rank, double* row);

// The forms themselves, for the test that they agree bit for bit. The AVX2 ones must only be
// called when cpuHasAvx2() (false on other CPUs and compilers).
bool cpuHasAvx2();
void removeBasisSpanSse2(const double* basis, int rank, double* row);
void removeBasisSpanAvx2(const double* basis, int rank, double* row);

}  // namespace reachlab::ik::detail
