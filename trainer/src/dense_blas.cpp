// Hion trainer — dense linear algebra on OpenBLAS. See dense_blas.h.
#include "hion/train/dense_blas.h"

#include <cmath>
#include <vector>

#include "hion/train/parallel_for.h"

// The Fortran interfaces of BLAS and LAPACK (OpenBLAS exports both). The trailing lengths are
// the hidden string-length arguments of gfortran's calling convention.
extern "C" {
void dgemm_(const char* transa, const char* transb, const int* m, const int* n, const int* k,
            const double* alpha, const double* a, const int* lda, const double* b, const int* ldb,
            const double* beta, double* c, const int* ldc, std::size_t, std::size_t);
void sgemm_(const char* transa, const char* transb, const int* m, const int* n, const int* k,
            const float* alpha, const float* a, const int* lda, const float* b, const int* ldb,
            const float* beta, float* c, const int* ldc, std::size_t, std::size_t);
void dsyrk_(const char* uplo, const char* trans, const int* n, const int* k, const double* alpha,
            const double* a, const int* lda, const double* beta, double* c, const int* ldc,
            std::size_t, std::size_t);
void ssyrk_(const char* uplo, const char* trans, const int* n, const int* k, const float* alpha,
            const float* a, const int* lda, const float* beta, float* c, const int* ldc,
            std::size_t, std::size_t);
void dgemv_(const char* trans, const int* m, const int* n, const double* alpha, const double* a,
            const int* lda, const double* x, const int* incx, const double* beta, double* y,
            const int* incy, std::size_t);
void dpotrf_(const char* uplo, const int* n, double* a, const int* lda, int* info, std::size_t);
void spotrf_(const char* uplo, const int* n, float* a, const int* lda, int* info, std::size_t);
void dpotrs_(const char* uplo, const int* n, const int* nrhs, const double* a, const int* lda,
             double* b, const int* ldb, int* info, std::size_t);
void spotrs_(const char* uplo, const int* n, const int* nrhs, const float* a, const int* lda,
             float* b, const int* ldb, int* info, std::size_t);
void dtrsm_(const char* side, const char* uplo, const char* transa, const char* diag, const int* m,
            const int* n, const double* alpha, const double* a, const int* lda, double* b,
            const int* ldb, std::size_t, std::size_t, std::size_t, std::size_t);
void strsm_(const char* side, const char* uplo, const char* transa, const char* diag, const int* m,
            const int* n, const float* alpha, const float* a, const int* lda, float* b,
            const int* ldb, std::size_t, std::size_t, std::size_t, std::size_t);
void openblas_set_num_threads(int threads);
char* openblas_get_config(void);
}

namespace hion::train {
namespace {

// OpenBLAS runs every call on the calling thread only: its own threading splits sums
// differently for different thread counts (measured: one and two threads gave other bits), so
// the trainer parallelises the product itself over a partition that does not depend on them.
const bool kSingleThreadedBlas = [] {
  openblas_set_num_threads(1);
  return true;
}();

// C := alpha op(A) op(B) + beta C, and C := alpha op(A) op(A)ᵀ + beta C on the upper triangle
// (trans "N": A A ᵀ; "T": Aᵀ A), in each precision.
void Gemm(const char* ta, const char* tb, int m, int n, int k, double alpha, const double* a,
          int lda, const double* b, int ldb, double beta, double* c, int ldc) {
  dgemm_(ta, tb, &m, &n, &k, &alpha, a, &lda, b, &ldb, &beta, c, &ldc, 1, 1);
}
void Gemm(const char* ta, const char* tb, int m, int n, int k, float alpha, const float* a,
          int lda, const float* b, int ldb, float beta, float* c, int ldc) {
  sgemm_(ta, tb, &m, &n, &k, &alpha, a, &lda, b, &ldb, &beta, c, &ldc, 1, 1);
}
void Syrk(const char* trans, int n, int k, double alpha, const double* a, int lda, double beta,
          double* c, int ldc) {
  dsyrk_("U", trans, &n, &k, &alpha, a, &lda, &beta, c, &ldc, 1, 1);
}
void Syrk(const char* trans, int n, int k, float alpha, const float* a, int lda, float beta,
          float* c, int ldc) {
  ssyrk_("U", trans, &n, &k, &alpha, a, &lda, &beta, c, &ldc, 1, 1);
}
// B := U⁻ᵀ B and the diagonal block's own factorisation, for the blocked Cholesky.
void TrsmUpperTransposed(int m, int n, const double* u, int ldu, double* b, int ldb) {
  const double one = 1.0;
  dtrsm_("L", "U", "T", "N", &m, &n, &one, u, &ldu, b, &ldb, 1, 1, 1, 1);
}
void TrsmUpperTransposed(int m, int n, const float* u, int ldu, float* b, int ldb) {
  const float one = 1.0f;
  strsm_("L", "U", "T", "N", &m, &n, &one, u, &ldu, b, &ldb, 1, 1, 1, 1);
}
bool Potrf(int n, double* a, int lda) {
  int info = 0;
  dpotrf_("U", &n, a, &lda, &info, 1);
  return info == 0;
}
bool Potrf(int n, float* a, int lda) {
  int info = 0;
  spotrf_("U", &n, a, &lda, &info, 1);
  return info == 0;
}

/// Blocked right-looking Cholesky A = UᵀU of the upper triangle, in place: for each block
/// column k, the diagonal block's own factorisation, the block row to its right solved with
/// it (trsm), and the trailing triangle updated (syrk on its diagonal blocks, gemm above
/// them). Blocks of kBlock columns, fixed by n alone; the trsm and the update run over them on
/// `threads` threads, so the bits do not depend on the thread count.
template <class T>
bool BlockedCholesky(T* a, int n, int threads) {
  constexpr int kBlock = 192;
  if (n <= kBlock) return Potrf(n, a, n);
  const int blocks = (n + kBlock - 1) / kBlock;
  auto at = [&](int row, int col) { return a + std::ptrdiff_t(col) * n + row; };
  for (int kb = 0; kb < blocks; ++kb) {
    const int k0 = kb * kBlock, kw = std::min(kBlock, n - k0);
    if (!Potrf(kw, at(k0, k0), n)) return false;
    const int rest = blocks - kb - 1;
    if (rest == 0) break;
    // The block row right of the diagonal block: U_kkᵀ X = A_kj.
    ParallelFor(rest, threads, [&](int i) {
      const int j0 = (kb + 1 + i) * kBlock, jw = std::min(kBlock, n - j0);
      TrsmUpperTransposed(kw, jw, at(k0, k0), n, at(k0, j0), n);
    });
    // The trailing triangle, block column by block column: A_ij −= U_kiᵀ U_kj.
    const int t0 = (kb + 1) * kBlock;
    ParallelFor(rest, threads, [&](int i) {
      const int j0 = (kb + 1 + i) * kBlock, jw = std::min(kBlock, n - j0);
      Syrk("T", jw, kw, T(-1), at(k0, j0), n, T(1), at(j0, j0), n);
      if (j0 > t0) Gemm("T", "N", j0 - t0, jw, kw, T(-1), at(k0, t0), n, at(k0, j0), n, T(1),
                        at(t0, j0), n);
    });
  }
  return true;
}

/// Column panels of the n × n upper triangle with about equal work (panel [c0, c1) costs
/// ∝ c1² − c0²); a function of n alone.
std::vector<int> PanelBounds(int n) {
  constexpr int kPanels = 8, kMinWidth = 64;
  const int panels = std::max(1, std::min(kPanels, n / kMinWidth));
  std::vector<int> bounds;
  for (int p = 0; p <= panels; ++p)
    bounds.push_back(static_cast<int>(std::lround(n * std::sqrt(double(p) / panels))));
  bounds.back() = n;
  return bounds;
}

// A row-major m × n J is the column-major n × m matrix A = Jᵀ (leading dimension n), so JᵀJ
// is A Aᵀ. Panel [c0, c1) of its upper triangle: the diagonal block by syrk of A's rows
// c0..c1, the block above it, rows 0..c0, by gemm of A's rows 0..c0 and c0..c1.
template <class T>
void NormalMatrixPanels(const T* jacobian, int m, int n, T* normal, int threads) {
  const std::vector<int> bounds = PanelBounds(n);
  ParallelFor(static_cast<int>(bounds.size()) - 1, threads, [&](int p) {
    const int c0 = bounds[p], width = bounds[p + 1] - bounds[p];
    if (width == 0) return;
    Syrk("N", width, m, T(1), jacobian + c0, n, T(0), normal + std::ptrdiff_t(c0) * n + c0, n);
    if (c0 > 0) Gemm("N", "T", c0, width, m, T(1), jacobian, n, jacobian + c0, n, T(0),
                     normal + std::ptrdiff_t(c0) * n, n);
  });
}

}  // namespace

std::string BlasDescription() {
  (void)kSingleThreadedBlas;
  return std::string("OpenBLAS ") + openblas_get_config();
}

void NormalMatrixUpper(const double* jacobian, int m, int n, double* normal, int threads) {
  NormalMatrixPanels(jacobian, m, n, normal, threads);
}

void NormalMatrixUpper(const float* jacobian, int m, int n, float* normal, int threads) {
  NormalMatrixPanels(jacobian, m, n, normal, threads);
}

void TransposeTimes(const double* jacobian, int m, int n, const double* residuals,
                    double* gradient) {
  const double one = 1.0, zero = 0.0;
  const int inc = 1;
  dgemv_("N", &n, &m, &one, jacobian, &n, residuals, &inc, &zero, gradient, &inc, 1);
}

void Times(const double* jacobian, int m, int n, const double* x, double* out) {
  const double one = 1.0, zero = 0.0;
  const int inc = 1;
  dgemv_("T", &n, &m, &one, jacobian, &n, x, &inc, &zero, out, &inc, 1);
}

bool CholeskyUpper(double* a, int n, int threads) { return BlockedCholesky(a, n, threads); }

bool CholeskyUpper(float* a, int n, int threads) { return BlockedCholesky(a, n, threads); }

void CholeskySolveUpper(const double* factor, int n, double* b) {
  int info = 0;
  const int one = 1;
  dpotrs_("U", &n, &one, factor, &n, b, &n, &info, 1);
}

void CholeskySolveUpper(const float* factor, int n, float* b) {
  int info = 0;
  const int one = 1;
  spotrs_("U", &n, &one, factor, &n, b, &n, &info, 1);
}

}  // namespace hion::train
