// Hion trainer — Levenberg–Marquardt with BLAS normal equations. See levenberg_marquardt.h.
#include "hion/train/levenberg_marquardt.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>

#include <Eigen/Core>

#include "hion/train/dense_blas.h"
#include "hion/train/parallel_for.h"

namespace hion::train {
namespace {

using Clock = std::chrono::steady_clock;
using Precision = LevenbergMarquardtOptions::Precision;
using RowMajorMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
using RowMajorMatrixF = Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

double SecondsSince(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

// Ceres' defaults (Solver::Options): the clamp of the damping's diagonal, the least relative
// decrease of an accepted step.
constexpr double kMinDiagonal = 1e-6, kMaxDiagonal = 1e32, kMinRelativeDecrease = 1e-3;

/// The residual blocks stacked: block b's rows follow block b − 1's.
class StackedResiduals {
 public:
  StackedResiduals(const std::vector<const ceres::CostFunction*>& blocks, int threads)
      : blocks_(blocks), threads_(std::max(1, threads)) {
    for (const ceres::CostFunction* block : blocks_) {
      offsets_.push_back(rows_);
      rows_ += block->num_residuals();
    }
  }

  int rows() const { return rows_; }

  /// Residuals (rows()) and, when `jacobian` is not null, the row-major rows() × params
  /// Jacobian at `x`. False when a block fails or gives a non-finite residual.
  bool Evaluate(const double* x, int params, double* residuals, double* jacobian) const {
    std::vector<char> ok(blocks_.size(), 0);
    ParallelFor(static_cast<int>(blocks_.size()), threads_, [&](int b) {
      double* jacobians[1] = {jacobian ? jacobian + std::ptrdiff_t(offsets_[b]) * params : nullptr};
      const double* parameters[1] = {x};
      ok[b] = blocks_[b]->Evaluate(parameters, residuals + offsets_[b],
                                   jacobian ? jacobians : nullptr);
    });
    for (char b : ok)
      if (!b) return false;
    for (int i = 0; i < rows_; ++i)
      if (!std::isfinite(residuals[i])) return false;
    return true;
  }

 private:
  const std::vector<const ceres::CostFunction*>& blocks_;
  const int threads_;
  std::vector<int> offsets_;
  int rows_ = 0;
};

/// ½|r|², summed in row order.
double HalfSquaredNorm(const Eigen::VectorXd& r) {
  double sum = 0.0;
  for (Eigen::Index i = 0; i < r.size(); ++i) sum += r[i] * r[i];
  return 0.5 * sum;
}

}  // namespace

std::string LevenbergMarquardtSummary::Report() const {
  char text[640];
  std::snprintf(text, sizeof text,
                "Levenberg-Marquardt (lm_blas): %s\n"
                "  cost %.6e -> %.6e, %d iterations (%d accepted), radius %.3e\n"
                "  seconds: Jacobian %.3f, normal matrix %.3f, solves %.3f, trial residuals "
                "%.3f, total %.3f\n",
                message.c_str(), initial_cost, final_cost, iterations, accepted, radius,
                jacobian_seconds, normal_seconds, solve_seconds, residual_seconds, total_seconds);
  return text;
}

void SolveLevenbergMarquardt(const std::vector<const ceres::CostFunction*>& blocks, int params,
                             double* x_data, const LevenbergMarquardtOptions& options,
                             LevenbergMarquardtSummary* summary) {
  const auto start = Clock::now();
  *summary = LevenbergMarquardtSummary{};
  const StackedResiduals stacked(blocks, options.threads);
  const int m = stacked.rows(), n = params;
  const bool mixed = options.precision == Precision::kMixed;
  Eigen::Map<Eigen::VectorXd> x(x_data, n);

  RowMajorMatrix jacobian(m, n);
  RowMajorMatrixF jacobian32;
  Eigen::VectorXd residuals(m), trial_residuals(m), trial_x(n);
  Eigen::VectorXd scale(n), gradient(n), diagonal(n), step(n), model(m), correction(n);
  Eigen::MatrixXd normal, damped;     // upper triangles
  Eigen::MatrixXf normal32, damped32;
  Eigen::VectorXf rhs32(n);

  auto timed = [](double* seconds, auto&& f) {
    const auto t = Clock::now();
    f();
    *seconds += SecondsSince(t);
  };

  bool evaluated = false;
  timed(&summary->jacobian_seconds,
        [&] { evaluated = stacked.Evaluate(x.data(), n, residuals.data(), jacobian.data()); });
  if (!evaluated) {
    summary->failed = true;
    summary->message = "the residuals or their Jacobian could not be evaluated at the start";
    summary->radius = options.initial_radius;
    summary->total_seconds = SecondsSince(start);
    return;
  }
  double cost = HalfSquaredNorm(residuals);
  summary->initial_cost = cost;
  double radius = options.initial_radius, decrease_factor = 2.0;
  bool fresh_jacobian = true;  // the Jacobian is at x and its normal matrix is not yet formed
  bool first_jacobian = true;
  if (options.on_iteration) options.on_iteration(0, cost, radius, false);
  summary->message = "the iterations ran out";

  for (int iteration = 1; iteration <= options.max_iterations; ++iteration) {
    if (fresh_jacobian) {
      timed(&summary->normal_seconds, [&] {
        // Jacobi scaling, as Ceres: columns scaled by 1 / (1 + |J_i|) of the solve's first
        // Jacobian, the step solved for in the scaled variables. The damping makes the step
        // independent of the scaling but for rounding and the diagonal's clamp; the scaled
        // normal matrix is far better conditioned.
        diagonal.setZero();  // |J_i|²
        for (int row = 0; row < m; ++row) diagonal += jacobian.row(row).transpose().cwiseAbs2();
        if (first_jacobian) scale = (1.0 + diagonal.array().sqrt()).inverse();
        first_jacobian = false;
        for (int row = 0; row < m; ++row) jacobian.row(row).array() *= scale.transpose().array();
        diagonal = (diagonal.array() * scale.array().square())  // the scaled columns' |J̃_i|²
                       .max(kMinDiagonal).min(kMaxDiagonal).matrix();
        TransposeTimes(jacobian.data(), m, n, residuals.data(), gradient.data());
        if (mixed) {
          jacobian32 = jacobian.cast<float>();
          normal32.resize(n, n);
          NormalMatrixUpper(jacobian32.data(), m, n, normal32.data(), options.threads);
        } else {
          normal.resize(n, n);
          NormalMatrixUpper(jacobian.data(), m, n, normal.data(), options.threads);
        }
      });
      fresh_jacobian = false;
    }

    // The damped step: (J̃ᵀJ̃ + diag / radius) δ̃ = −J̃ᵀr, δ = scale ∘ δ̃.
    bool factored = false;
    timed(&summary->solve_seconds, [&] {
      const Eigen::VectorXd damping = diagonal / radius;
      step = -gradient;
      if (mixed) {
        damped32 = normal32;
        damped32.diagonal() += damping.cast<float>();
        factored = CholeskyUpper(damped32.data(), n, options.threads);
        if (!factored) return;
        rhs32 = step.cast<float>();
        CholeskySolveUpper(damped32.data(), n, rhs32.data());
        step = rhs32.cast<double>();
        for (int k = 0; k < options.refinements; ++k) {
          // r = −J̃ᵀr − (J̃ᵀJ̃ + D) δ̃ in double, J̃ᵀJ̃ δ̃ as J̃ᵀ(J̃ δ̃).
          Times(jacobian.data(), m, n, step.data(), model.data());
          TransposeTimes(jacobian.data(), m, n, model.data(), correction.data());
          correction = -gradient - correction - damping.cwiseProduct(step);
          rhs32 = correction.cast<float>();
          CholeskySolveUpper(damped32.data(), n, rhs32.data());
          step += rhs32.cast<double>();
        }
      } else {
        damped = normal;
        damped.diagonal() += damping;
        factored = CholeskyUpper(damped.data(), n, options.threads);
        if (!factored) return;
        CholeskySolveUpper(damped.data(), n, step.data());
      }
      Times(jacobian.data(), m, n, step.data(), model.data());
    });

    bool accepted = false;
    if (factored && step.allFinite()) {
      // Ceres' model decrease: −(J̃δ̃)ᵀ(r + J̃δ̃ / 2).
      const double model_decrease = -model.dot(residuals + 0.5 * model);
      trial_x = x + scale.cwiseProduct(step);
      bool trial_ok = false;
      timed(&summary->residual_seconds, [&] {
        trial_ok = stacked.Evaluate(trial_x.data(), n, trial_residuals.data(), nullptr);
      });
      if (trial_ok && model_decrease > 0.0) {
        const double trial_cost = HalfSquaredNorm(trial_residuals);
        const double quality = (cost - trial_cost) / model_decrease;
        if (std::isfinite(trial_cost) && quality > kMinRelativeDecrease) {
          accepted = true;
          x = trial_x;
          cost = trial_cost;
          radius = std::min(options.max_radius,
                            radius / std::max(1.0 / 3.0, 1.0 - std::pow(2.0 * quality - 1.0, 3)));
          decrease_factor = 2.0;
        }
      }
    }
    summary->iterations = iteration;
    if (accepted) {
      ++summary->accepted;
      if (iteration < options.max_iterations) {  // the last step needs no Jacobian
        bool ok = false;
        timed(&summary->jacobian_seconds,
              [&] { ok = stacked.Evaluate(x.data(), n, residuals.data(), jacobian.data()); });
        if (!ok) {  // evaluated a moment ago without the Jacobian: a failing cost function
          summary->message = "the Jacobian could not be evaluated at an accepted point";
          if (options.on_iteration) options.on_iteration(iteration, cost, radius, accepted);
          break;
        }
        fresh_jacobian = true;
      }
    } else {
      radius /= decrease_factor;
      decrease_factor *= 2.0;
    }
    if (options.on_iteration) options.on_iteration(iteration, cost, radius, accepted);
    if (radius < options.min_radius) {
      summary->message = "the trust region shrank below its minimum radius";
      break;
    }
  }
  summary->final_cost = cost;
  summary->radius = radius;
  summary->total_seconds = SecondsSince(start);
}

}  // namespace hion::train
