// Hion trainer — Levenberg–Marquardt on a dense Jacobian with the CPU's BLAS (solver "lm_blas").
//
// The same trust-region iteration as Ceres' LEVENBERG_MARQUARDT with DENSE_NORMAL_CHOLESKY
// (damping diag(JᵀJ)/radius, the same radius updates and step acceptance), with three changes
// that make an iteration several times cheaper at the trainer's sizes (bench/README.md):
//
//  1. JᵀJ and Jᵀr are formed by OpenBLAS (dense_blas.h) on the configured threads, with this
//     CPU's vector kernels, instead of Eigen's generic code on one thread;
//  2. a rejected step re-factors the damped normal matrix from the JᵀJ already formed, instead of
//     forming it again: a rejected trial costs a Cholesky and a residual evaluation;
//  3. optionally (Precision::kMixed) JᵀJ and its Cholesky are in single precision, twice as fast
//     again, and the step is refined in double against the double Jacobian (iterative
//     refinement: r ← b − (JᵀJ + D)δ with J in double, δ += solve₃₂(r)).
//
// The residuals and their Jacobian come from the round's ceres::CostFunction blocks (the PMP or
// PINC cost functions, with ceres::Jet derivatives), each block on one thread; block b's rows
// follow block b − 1's. Every sum is in a fixed order, so the result depends on the thread count
// only through OpenBLAS (tests/trainer/levenberg_marquardt_test.cpp measures whether it does).
#ifndef HION_TRAIN_LEVENBERG_MARQUARDT_H_
#define HION_TRAIN_LEVENBERG_MARQUARDT_H_

#include <functional>
#include <string>
#include <vector>

#include <ceres/cost_function.h>

namespace hion::train {

/// Options of SolveLevenbergMarquardt.
struct LevenbergMarquardtOptions {
  enum class Precision { kDouble, kMixed };
  int max_iterations = 50;       ///< trial steps, accepted or rejected (as Ceres counts them)
  double initial_radius = 1e4;   ///< trust-region radius: the damping is diag(JᵀJ) / radius
  double max_radius = 1e16;
  double min_radius = 1e-32;     ///< stop (converged) when a rejection takes the radius below
  int threads = 2;               ///< residual blocks evaluated at once, and OpenBLAS' threads
  Precision precision = Precision::kDouble;
  int refinements = 2;           ///< kMixed: refinement steps in double after the float solve
  /// After iteration 0 (the start) and every trial: iteration, cost ½|r|² at the current
  /// (accepted) weights, the radius, whether this trial's step was accepted.
  std::function<void(int iteration, double cost, double radius, bool accepted)> on_iteration;
};

/// What a solve did, and where its time went.
struct LevenbergMarquardtSummary {
  double initial_cost = 0.0, final_cost = 0.0;
  int iterations = 0;           ///< trials
  int accepted = 0;             ///< trials whose step was taken
  double radius = 0.0;          ///< at the end: carry it into the next solve
  bool failed = false;          ///< the residuals could not be evaluated at the start
  std::string message;          ///< why it stopped
  double jacobian_seconds = 0.0;  ///< residuals and Jacobian at accepted points
  double normal_seconds = 0.0;    ///< JᵀJ and Jᵀr
  double solve_seconds = 0.0;     ///< damped Cholesky, solves, refinement, model decrease
  double residual_seconds = 0.0;  ///< residuals at trial points
  double total_seconds = 0.0;

  /// A few lines: costs, iterations, the time split.
  std::string Report() const;
};

/// Minimises ½ Σ_b |r_b(x)|² over `x` (`params` values; every block has the one parameter block
/// x), from `x`, which holds the result. The blocks are not owned.
void SolveLevenbergMarquardt(const std::vector<const ceres::CostFunction*>& blocks, int params,
                             double* x, const LevenbergMarquardtOptions& options,
                             LevenbergMarquardtSummary* summary);

}  // namespace hion::train

#endif  // HION_TRAIN_LEVENBERG_MARQUARDT_H_
