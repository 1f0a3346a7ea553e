#include "basis_projection.h"

#include <Eigen/Core>

#if defined(__GNUC__) && defined(__x86_64__) && !defined(__AVX__)  // an AVX build: Eigen is AVX already
#define REACHLAB_AVX2_BASIS 1
#include <immintrin.h>
#endif

namespace reachlab::ik::detail {

using BasisRow = Eigen::Matrix<double, 1, kBasisRowLength>;

void removeBasisSpanSse2(const double* basis, int rank, double* row_data) {
  Eigen::Map<BasisRow> row(row_data);
  const BasisRow copy = row;  // in registers across the rank's dot products
  BasisRow span = BasisRow::Zero();
  for (int r = 0; r < rank; ++r) {
    const Eigen::Map<const BasisRow> q(basis + kBasisRowLength * r);
    span.noalias() += copy.dot(q) * q;
  }
  row -= span;
}

#ifdef REACHLAB_AVX2_BASIS

bool cpuHasAvx2() {
  static const bool has = [] {
    __builtin_cpu_init();
    return __builtin_cpu_supports("avx2") != 0;
  }();
  return has;
}

namespace {

// Rows are read and written 16 bytes at a time, as Eigen's SSE2 code writes them (a 32-byte load
// of two 16-byte stores still in flight waits for them), and the last three columns without
// masked moves (slow on some CPUs). A register holds four columns: [0..3], [4..7], [8..11],
// [12, 13, 14, 0].
struct Row4 {
  __m256d c0, c1, c2, c3;
};

__attribute__((target("avx2"))) inline __m256d loadPairs(const double* p) {
  return _mm256_insertf128_pd(_mm256_castpd128_pd256(_mm_loadu_pd(p)), _mm_loadu_pd(p + 2), 1);
}

__attribute__((target("avx2"))) inline Row4 loadRow(const double* p) {
  const __m256d last =
      _mm256_insertf128_pd(_mm256_castpd128_pd256(_mm_loadu_pd(p + 12)), _mm_load_sd(p + 14), 1);
  return {loadPairs(p), loadPairs(p + 4), loadPairs(p + 8), last};
}

__attribute__((target("avx2"))) inline void storePairs(double* p, __m256d x) {
  _mm_storeu_pd(p, _mm256_castpd256_pd128(x));
  _mm_storeu_pd(p + 2, _mm256_extractf128_pd(x, 1));
}

__attribute__((target("avx2"))) inline void storeRow(double* p, const Row4& x) {
  storePairs(p, x.c0);
  storePairs(p + 4, x.c1);
  storePairs(p + 8, x.c2);
  _mm_storeu_pd(p + 12, _mm256_castpd256_pd128(x.c3));
  _mm_store_sd(p + 14, _mm256_extractf128_pd(x.c3, 1));
}

// a · b as Eigen's unrolled SSE2 dot sums 15 products (Redux.h): the pairs P_k = (p_2k, p_2k+1)
// as (P0 + (P1 + P2)) + ((P3 + P4) + (P5 + P6)), then the two halves of that pair, then p_14.
// Here A = [P0 P1], B = [P2 P3], C = [P4 P5], D = [P6 p14 0]. No FMA: every product and sum is
// the SSE2 code's, so the bits are.
__attribute__((target("avx2"))) inline double dotInEigenOrder(const Row4& a, const Row4& b) {
  const __m256d A = _mm256_mul_pd(a.c0, b.c0), B = _mm256_mul_pd(a.c1, b.c1), C = _mm256_mul_pd(a.c2, b.c2),
                D = _mm256_mul_pd(a.c3, b.c3);
  // [P1 + P2, P3 + P4] and P5 + P6, then [P0 + (P1 + P2), (P3 + P4) + (P5 + P6)].
  const __m256d X = _mm256_add_pd(_mm256_permute2f128_pd(A, B, 0x31), _mm256_permute2f128_pd(B, C, 0x20));
  const __m128d W = _mm_add_pd(_mm256_extractf128_pd(C, 1), _mm256_castpd256_pd128(D));
  const __m256d Z = _mm256_add_pd(_mm256_blend_pd(A, X, 0xC), _mm256_insertf128_pd(X, W, 1));
  const __m128d S = _mm_add_pd(_mm256_castpd256_pd128(Z), _mm256_extractf128_pd(Z, 1));
  const __m128d halves = _mm_add_sd(S, _mm_unpackhi_pd(S, S));
  return _mm_cvtsd_f64(_mm_add_sd(halves, _mm256_extractf128_pd(D, 1)));
}

// x + d b, per column (as Eigen's x += d * b).
__attribute__((target("avx2"))) inline Row4 addScaled(const Row4& x, __m256d d, const Row4& b) {
  return {_mm256_add_pd(x.c0, _mm256_mul_pd(d, b.c0)), _mm256_add_pd(x.c1, _mm256_mul_pd(d, b.c1)),
          _mm256_add_pd(x.c2, _mm256_mul_pd(d, b.c2)), _mm256_add_pd(x.c3, _mm256_mul_pd(d, b.c3))};
}

__attribute__((target("avx2"))) inline Row4 subtract(const Row4& x, const Row4& y) {
  return {_mm256_sub_pd(x.c0, y.c0), _mm256_sub_pd(x.c1, y.c1), _mm256_sub_pd(x.c2, y.c2),
          _mm256_sub_pd(x.c3, y.c3)};
}

}  // namespace

__attribute__((target("avx2"))) void removeBasisSpanAvx2(const double* basis, int rank, double* row) {
  const Row4 copy = loadRow(row);
  const __m256d zero = _mm256_setzero_pd();
  Row4 span{zero, zero, zero, zero};
  for (int r = 0; r < rank; ++r) {
    const double* p = basis + kBasisRowLength * r;
    // A basis row is read once per projected row; 32-byte loads are fine for it.
    const Row4 q{_mm256_loadu_pd(p), _mm256_loadu_pd(p + 4), _mm256_loadu_pd(p + 8),
                 _mm256_insertf128_pd(_mm256_castpd128_pd256(_mm_loadu_pd(p + 12)), _mm_load_sd(p + 14), 1)};
    span = addScaled(span, _mm256_set1_pd(dotInEigenOrder(copy, q)), q);
  }
  storeRow(row, subtract(copy, span));
}

void removeBasisSpan(const double* basis, int rank, double* row) {
  if (cpuHasAvx2())
    removeBasisSpanAvx2(basis, rank, row);
  else
    removeBasisSpanSse2(basis, rank, row);
}

#else

bool cpuHasAvx2() {
  return false;
}
void removeBasisSpanAvx2(const double* basis, int rank, double* row) {
  removeBasisSpanSse2(basis, rank, row);
}
void removeBasisSpan(const double* basis, int rank, double* row) {
  removeBasisSpanSse2(basis, rank, row);
}

#endif

}  // namespace reachlab::ik::detail
