// The PIK projection's AVX2 form must compute the bits of Eigen's SSE2 form (the solver's results
// may not depend on the CPU), and both must project.
#include <gtest/gtest.h>

#include <Eigen/Core>
#include <Eigen/QR>
#include <array>
#include <cstring>
#include <random>

#include "basis_projection.h"

namespace reachlab::ik::detail {
namespace {

using Basis = Eigen::Matrix<double, kBasisRowLength, kBasisRowLength, Eigen::RowMajor>;
using Row = Eigen::Matrix<double, 1, kBasisRowLength>;

// An orthonormal basis (rows) of a random matrix, as the solver's Gram–Schmidt makes them.
Basis randomBasis(std::mt19937& rng) {
  std::normal_distribution<double> n(0.0, 1.0);
  Eigen::Matrix<double, kBasisRowLength, kBasisRowLength> m;
  for (int i = 0; i < m.size(); ++i) m.data()[i] = n(rng);
  const Eigen::HouseholderQR<decltype(m)> qr(m);
  return Basis(qr.householderQ());
}

// A task row as the solver gathers them: mixed magnitudes, some columns exactly zero (the arm
// columns of a trunk task, a clamped joint), a negative zero.
Row randomRow(std::mt19937& rng) {
  std::normal_distribution<double> n(0.0, 1.0);
  std::uniform_int_distribution<int> kind(0, 5);
  Row row;
  for (int j = 0; j < kBasisRowLength; ++j) {
    const int k = kind(rng);
    row[j] = k == 0 ? 0.0 : k == 1 ? -0.0 : k == 2 ? 1e-9 * n(rng) : n(rng);
  }
  return row;
}

TEST(BasisProjection, Avx2FormGivesTheBitsOfTheSse2Form) {
  if (!cpuHasAvx2()) GTEST_SKIP() << "this CPU (or compiler) has no AVX2: only the SSE2 form runs";
  std::mt19937 rng(7);
  int compared = 0;
  for (int trial = 0; trial < 200; ++trial) {
    const Basis basis = randomBasis(rng);
    for (int rank = 0; rank <= kBasisRowLength; ++rank) {
      const Row row = randomRow(rng);
      Row sse2 = row, avx2 = row;
      removeBasisSpanSse2(basis.data(), rank, sse2.data());
      removeBasisSpanAvx2(basis.data(), rank, avx2.data());
      ASSERT_EQ(std::memcmp(sse2.data(), avx2.data(), sizeof(double) * kBasisRowLength), 0)
          << "trial " << trial << ", rank " << rank << "\nSSE2 " << sse2 << "\nAVX2 " << avx2;
      ++compared;
    }
  }
  EXPECT_EQ(compared, 200 * (kBasisRowLength + 1));
}

TEST(BasisProjection, RemovesTheSpanOfTheBasisRows) {
  std::mt19937 rng(11);
  for (int rank : {1, 7, 14}) {
    const Basis basis = randomBasis(rng);
    const Row row = randomRow(rng);
    Row projected = row;
    removeBasisSpan(basis.data(), rank, projected.data());
    for (int r = 0; r < rank; ++r) EXPECT_NEAR(projected.dot(basis.row(r)), 0.0, 1e-14 * row.norm());
    // What is left is the row's part outside the span: the rest of the basis keeps it.
    for (int r = rank; r < kBasisRowLength; ++r)
      EXPECT_NEAR(projected.dot(basis.row(r)), row.dot(basis.row(r)), 1e-14 * row.norm());
  }
}

TEST(BasisProjection, FullRankLeavesRoundingOnly) {
  std::mt19937 rng(13);
  const Basis basis = randomBasis(rng);
  Row row = randomRow(rng);
  const double norm = row.norm();
  removeBasisSpan(basis.data(), kBasisRowLength, row.data());
  EXPECT_LT(row.norm(), 1e-14 * norm);
}

}  // namespace
}  // namespace reachlab::ik::detail
