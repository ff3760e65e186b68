// Hion trainer — the dense linear algebra of a Gauss–Newton step on the CPU's own BLAS.
//
// The normal matrix JᵀJ of a dense Jacobian is most of a Levenberg–Marquardt iteration's work
// (bench/README.md). Ceres forms it with Eigen as Debian builds Ceres: generic x86-64 code on one
// thread. These functions hand it to OpenBLAS, which picks this CPU's kernels (AVX2, FMA, …) at
// run time: symmetric rank-k updates and products (?syrk, ?gemm) and LAPACK's Cholesky (?potrf,
// ?potrs), in double and in single precision.
//
// Layout: a Jacobian is row-major, rows = residuals (as the trainer's cost functions write it);
// n × n matrices are column-major and only their upper triangle is read or written.
//
// Determinism: the results do not depend on the thread count. OpenBLAS' own threading does
// change the rounding with the number of threads, so every OpenBLAS call runs on one thread;
// NormalMatrixUpper splits the triangle into column panels, and CholeskyUpper into column
// blocks, that depend on n alone and are computed on `threads` threads
// (tests/trainer/levenberg_marquardt_test.cpp).
#ifndef HION_TRAIN_DENSE_BLAS_H_
#define HION_TRAIN_DENSE_BLAS_H_

#include <string>

namespace hion::train {

/// The library and the kernels it chose for this CPU (OpenBLAS' configuration string).
std::string BlasDescription();

/// `normal` (upper triangle, column-major n × n) = Jᵀ J of the row-major m × n `jacobian`, on
/// `threads` threads; the same bits for any thread count.
void NormalMatrixUpper(const double* jacobian, int m, int n, double* normal, int threads);
void NormalMatrixUpper(const float* jacobian, int m, int n, float* normal, int threads);

/// `gradient` (n) = Jᵀ r of the row-major m × n `jacobian` and `residuals` (m).
void TransposeTimes(const double* jacobian, int m, int n, const double* residuals, double* gradient);

/// `out` (m) = J x of the row-major m × n `jacobian` and `x` (n).
void Times(const double* jacobian, int m, int n, const double* x, double* out);

/// Cholesky factor U (UᵀU = A) of the upper triangle of `a`, in place, on `threads` threads
/// (blocked; the same bits for any thread count). False when A is not positive definite (to
/// working precision).
bool CholeskyUpper(double* a, int n, int threads);
bool CholeskyUpper(float* a, int n, int threads);

/// Solves UᵀU x = b in place of `b`, U from CholeskyUpper.
void CholeskySolveUpper(const double* factor, int n, double* b);
void CholeskySolveUpper(const float* factor, int n, float* b);

}  // namespace hion::train

#endif  // HION_TRAIN_DENSE_BLAS_H_
