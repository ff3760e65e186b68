// Tests of the trainer's own Levenberg–Marquardt (trainer/include/hion/train/levenberg_marquardt.h)
// against Ceres' LEVENBERG_MARQUARDT with DENSE_NORMAL_CHOLESKY, the iteration it re-implements:
// on a nonlinear curve fit of several residual blocks, the same costs iteration by iteration
// and the same weights at the end, to rounding; on Rosenbrock's valley, where rejections follow
// accepted steps, the same trust-region radius after every iteration. Mixed precision reaches the double solve's
// minimum; the thread count does not change the bits; failures are reported, not hidden.
#include "hion/train/levenberg_marquardt.h"

#include <cmath>
#include <cstdio>
#include <limits>
#include <memory>
#include <vector>

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <ceres/ceres.h>
#include <gtest/gtest.h>

#include "hion/train/dense_blas.h"

namespace hion::train {
namespace {

constexpr int kParams = 6;

/// Residuals y_i − (a e^{b x_i} + c sin(d x_i) + e x_i + f) of one block of samples.
struct CurveFit {
  std::vector<double> x, y;
  bool poison_beyond = false;  ///< non-finite residuals where d > 2.05 (the fit's d is 2.3)
  template <class T>
  bool operator()(T const* const* p, T* r) const {
    const T* w = p[0];
    for (std::size_t i = 0; i < x.size(); ++i) {
      r[i] = T(y[i]) - (w[0] * exp(w[1] * x[i]) + w[2] * sin(w[3] * x[i]) + w[4] * x[i] + w[5]);
      if (poison_beyond && w[3] > T(2.05))
        r[i] = r[i] * std::numeric_limits<double>::quiet_NaN();
    }
    return true;
  }
};

/// Blocks of `per_block` samples of the curve with weights (0.8, −0.6, 1.5, 2.3, 0.4, −0.2) and
/// a deterministic wiggle, so the minimum is not a zero residual.
std::vector<std::unique_ptr<ceres::CostFunction>> Blocks(int blocks, int per_block,
                                                         bool poison = false) {
  std::vector<std::unique_ptr<ceres::CostFunction>> out;
  for (int b = 0; b < blocks; ++b) {
    auto* f = new CurveFit;
    f->poison_beyond = poison;
    for (int i = 0; i < per_block; ++i) {
      const double x = -2.0 + 4.0 * (b * per_block + i) / (blocks * per_block - 1.0);
      f->x.push_back(x);
      f->y.push_back(0.8 * std::exp(-0.6 * x) + 1.5 * std::sin(2.3 * x) + 0.4 * x - 0.2 +
                     0.05 * std::cos(17.0 * x));
    }
    auto* cost = new ceres::DynamicAutoDiffCostFunction<CurveFit, 4>(f);
    cost->AddParameterBlock(kParams);
    cost->SetNumResiduals(per_block);
    out.emplace_back(cost);
  }
  return out;
}

std::vector<const ceres::CostFunction*> Pointers(
    const std::vector<std::unique_ptr<ceres::CostFunction>>& blocks) {
  std::vector<const ceres::CostFunction*> p;
  for (const auto& b : blocks) p.push_back(b.get());
  return p;
}

const std::vector<double> kStart = {0.5, -0.3, 1.0, 2.0, 0.0, 0.0};

struct CeresRun {
  std::vector<double> x, costs;  ///< Ceres reports a rejected trial's own cost
  std::vector<bool> accepted;
  std::vector<double> radii;     ///< the trust-region radius after each iteration
  double radius = 0.0;
};

/// Ceres' LM with the options the trainer's "lm" stages use.
CeresRun RunCeres(const std::vector<std::unique_ptr<ceres::CostFunction>>& blocks, int iterations,
                  double radius, const std::vector<double>& start = kStart) {
  CeresRun run;
  run.x = start;
  ceres::Problem::Options po;
  po.cost_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  ceres::Problem problem(po);
  for (const auto& b : blocks) problem.AddResidualBlock(b.get(), nullptr, run.x.data());
  struct Recorder : ceres::IterationCallback {
    CeresRun* run;
    ceres::CallbackReturnType operator()(const ceres::IterationSummary& it) override {
      run->costs.push_back(it.cost);
      run->accepted.push_back(it.iteration > 0 && it.step_is_successful);
      run->radii.push_back(it.trust_region_radius);
      run->radius = it.trust_region_radius;
      return ceres::SOLVER_CONTINUE;
    }
  } recorder;
  recorder.run = &run;
  ceres::Solver::Options options;
  options.minimizer_type = ceres::TRUST_REGION;
  options.trust_region_strategy_type = ceres::LEVENBERG_MARQUARDT;
  options.linear_solver_type = ceres::DENSE_NORMAL_CHOLESKY;
  options.max_num_iterations = iterations;
  options.function_tolerance = options.gradient_tolerance = options.parameter_tolerance = 0.0;
  options.initial_trust_region_radius = radius;
  options.max_trust_region_radius = 1e16;
  options.num_threads = 1;
  options.logging_type = ceres::SILENT;
  options.update_state_every_iteration = true;
  options.callbacks.push_back(&recorder);
  ceres::Solver::Summary summary;
  ceres::Solve(options, &problem, &summary);
  return run;
}

struct OwnRun {
  std::vector<double> x, costs;
  std::vector<bool> accepted;
  std::vector<double> radii;
  LevenbergMarquardtSummary summary;
};

OwnRun RunOwn(const std::vector<std::unique_ptr<ceres::CostFunction>>& blocks, int iterations,
              double radius, int threads,
              LevenbergMarquardtOptions::Precision precision =
                  LevenbergMarquardtOptions::Precision::kDouble,
              const std::vector<double>& start = kStart) {
  OwnRun run;
  run.x = start;
  LevenbergMarquardtOptions options;
  options.max_iterations = iterations;
  options.initial_radius = radius;
  options.threads = threads;
  options.precision = precision;
  options.on_iteration = [&](int, double cost, double radius, bool accepted) {
    run.costs.push_back(cost);
    run.accepted.push_back(accepted);
    run.radii.push_back(radius);
  };
  SolveLevenbergMarquardt(Pointers(blocks), static_cast<int>(run.x.size()), run.x.data(), options,
                          &run.summary);
  return run;
}

/// Rosenbrock's valley in pairs of weights: 10 (x_{2i+1} − x_{2i}²), 1 − x_{2i} for pair `pair`.
struct Valley {
  int pair = 0;
  template <class T>
  bool operator()(T const* const* p, T* r) const {
    const T* w = p[0];
    r[0] = T(10.0) * (w[2 * pair + 1] - w[2 * pair] * w[2 * pair]);
    r[1] = T(1.0) - w[2 * pair];
    return true;
  }
};

std::vector<std::unique_ptr<ceres::CostFunction>> ValleyBlocks(int pairs) {
  std::vector<std::unique_ptr<ceres::CostFunction>> out;
  for (int i = 0; i < pairs; ++i) {
    auto* cost = new ceres::DynamicAutoDiffCostFunction<Valley, 4>(new Valley{i});
    cost->AddParameterBlock(2 * pairs);
    cost->SetNumResiduals(2);
    out.emplace_back(cost);
  }
  return out;
}

TEST(LevenbergMarquardtTest, FollowsCeresIterationByIteration) {
  // 25 iterations: to convergence, before rounding alone decides whether a step of 1e-16 is
  // accepted.
  const auto blocks = Blocks(3, 40);
  for (double radius : {1e4, 1e-2}) {  // rejections first, then none
    const CeresRun ceres_run = RunCeres(blocks, 25, radius);
    const OwnRun own = RunOwn(blocks, 25, radius, 1);
    ASSERT_EQ(own.costs.size(), ceres_run.costs.size()) << "radius " << radius;
    int rejected = 0;
    for (std::size_t i = 0; i < own.costs.size(); ++i) {
      EXPECT_EQ(own.accepted[i], ceres_run.accepted[i]) << "iteration " << i << ", radius " << radius;
      rejected += i > 0 && !own.accepted[i];
      // A rejected trial keeps the weights, so its cost is the last accepted one; Ceres
      // reports the rejected candidate's.
      if (i == 0 || own.accepted[i]) {
        EXPECT_NEAR(own.costs[i], ceres_run.costs[i], 1e-10 * ceres_run.costs[0])
            << "iteration " << i << ", radius " << radius;
      }
    }
    if (radius == 1e4) {
      EXPECT_GE(rejected, 3);  // the rejection path was followed too
    }
    for (int k = 0; k < kParams; ++k) EXPECT_NEAR(own.x[k], ceres_run.x[k], 1e-8) << "weight " << k;
    EXPECT_NEAR(std::log(own.summary.radius), std::log(ceres_run.radius), 1e-6);
    EXPECT_GT(own.summary.accepted, 15);
    EXPECT_LT(own.summary.final_cost, 0.01 * own.summary.initial_cost);
  }
}

// On Rosenbrock's valley the radius grows on good steps and shrinks on the rejections that come
// after them, so the trust region's bookkeeping on that path (the decrease factor starts again at
// 2 after every accepted step, and doubles with every rejection in a row) is exercised: the
// radius after every iteration is Ceres' own, and so is every step's fate.
TEST(LevenbergMarquardtTest, RadiusFollowsCeresWhenRejectionsFollowAcceptedSteps) {
  const std::vector<double> start = {-1.2, 1.0, -1.5, 2.0};
  const auto blocks = ValleyBlocks(2);
  constexpr int kIterations = 30;
  const CeresRun ceres_run = RunCeres(blocks, kIterations, 1e4, start);
  const OwnRun own = RunOwn(blocks, kIterations, 1e4, 1,
                            LevenbergMarquardtOptions::Precision::kDouble, start);
  ASSERT_EQ(own.radii.size(), ceres_run.radii.size());
  ASSERT_EQ(own.radii.size(), static_cast<std::size_t>(kIterations + 1));
  int after_accepted = 0, second_after_accepted = 0;
  for (std::size_t i = 0; i < own.radii.size(); ++i) {
    EXPECT_EQ(own.accepted[i], ceres_run.accepted[i]) << "iteration " << i;
    EXPECT_NEAR(own.radii[i], ceres_run.radii[i], 1e-9 * ceres_run.radii[i]) << "iteration " << i;
    if (i == 0 || own.accepted[i]) {
      EXPECT_NEAR(own.costs[i], ceres_run.costs[i], 1e-10 * ceres_run.costs[0]) << "iteration " << i;
    }
    if (i >= 2 && !own.accepted[i] && own.accepted[i - 1]) ++after_accepted;
    if (i >= 3 && !own.accepted[i] && !own.accepted[i - 1] && own.accepted[i - 2])
      ++second_after_accepted;
  }
  std::printf("%d rejections right after an accepted step, %d of them followed by another\n",
              after_accepted, second_after_accepted);
  // Measured: 7 rejections right after an accepted step, 4 of them followed by another.
  EXPECT_GE(after_accepted, 5);
  EXPECT_GE(second_after_accepted, 3);
}

TEST(LevenbergMarquardtTest, RejectedStepsAreCountedAndDoNotMoveTheWeights) {
  const auto blocks = Blocks(2, 30);
  const OwnRun own = RunOwn(blocks, 30, 1e-2, 2);
  int rejected = 0;
  for (std::size_t i = 1; i < own.costs.size(); ++i) {
    if (!own.accepted[i]) {
      ++rejected;
      EXPECT_EQ(own.costs[i], own.costs[i - 1]);
    } else {
      EXPECT_LT(own.costs[i], own.costs[i - 1]);
    }
  }
  EXPECT_EQ(own.summary.iterations, 30);
  EXPECT_EQ(own.summary.accepted + rejected, 30);
}

TEST(LevenbergMarquardtTest, MixedPrecisionReachesTheDoubleMinimum) {
  const auto blocks = Blocks(3, 40);
  const OwnRun exact = RunOwn(blocks, 60, 1e4, 2);
  const OwnRun mixed = RunOwn(blocks, 60, 1e4, 2, LevenbergMarquardtOptions::Precision::kMixed);
  EXPECT_NEAR(mixed.summary.final_cost, exact.summary.final_cost, 1e-9 * exact.summary.initial_cost);
  for (int k = 0; k < kParams; ++k) EXPECT_NEAR(mixed.x[k], exact.x[k], 1e-5) << "weight " << k;
}

TEST(LevenbergMarquardtTest, OneAndTwoThreadsGiveTheSameBits) {
  // Blocks are evaluated one per thread into their own rows and every sum runs in a fixed
  // order; OpenBLAS' product is the only part whose threads could change the rounding.
  const auto blocks = Blocks(2, 200);
  for (auto precision : {LevenbergMarquardtOptions::Precision::kDouble,
                         LevenbergMarquardtOptions::Precision::kMixed}) {
    const OwnRun one = RunOwn(blocks, 25, 1e4, 1, precision);
    const OwnRun two = RunOwn(blocks, 25, 1e4, 2, precision);
    EXPECT_EQ(one.x, two.x);
    EXPECT_EQ(one.costs, two.costs);
  }
}

TEST(LevenbergMarquardtTest, NonFiniteTrialIsRejectedNotTaken) {
  // Residuals are NaN where d > 2.05, between the start (d = 2) and the fit (d = 2.3): every
  // trial that crosses it must be rejected like a bad step, and the solve go on below it.
  const OwnRun unpoisoned = RunOwn(Blocks(2, 30), 1, 1.0, 1);
  ASSERT_TRUE(unpoisoned.accepted[1]);
  ASSERT_GT(unpoisoned.x[3], 2.05);  // the first step crosses the poisoned region's edge
  const OwnRun own = RunOwn(Blocks(2, 30, /*poison=*/true), 30, 1.0, 1);
  EXPECT_FALSE(own.accepted[1]);
  EXPECT_GT(own.summary.accepted, 0);
  for (double w : own.x) EXPECT_TRUE(std::isfinite(w));
  EXPECT_LE(own.x[3], 2.05);
  EXPECT_TRUE(std::isfinite(own.summary.final_cost));
  EXPECT_LT(own.summary.final_cost, own.summary.initial_cost);
  EXPECT_FALSE(own.summary.failed);
}

TEST(LevenbergMarquardtTest, FailsWhenTheStartCannotBeEvaluated) {
  const auto blocks = Blocks(2, 10, /*poison=*/true);
  OwnRun run;
  run.x = kStart;
  run.x[3] = 3.0;
  LevenbergMarquardtOptions options;
  LevenbergMarquardtSummary summary;
  SolveLevenbergMarquardt(Pointers(blocks), kParams, run.x.data(), options, &summary);
  EXPECT_TRUE(summary.failed);
  EXPECT_NE(summary.message.find("could not be evaluated"), std::string::npos);
  EXPECT_EQ(run.x[3], 3.0);
}

TEST(DenseBlasTest, NormalMatrixAndCholeskyAgreeWithEigen) {
  const int m = 37, n = 11;
  Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> j(m, n);
  for (int r = 0; r < m; ++r)
    for (int c = 0; c < n; ++c) j(r, c) = std::sin(1.0 + r * 0.37 + c * 1.91) + (r == c ? 2.0 : 0.0);
  Eigen::MatrixXd normal(n, n);
  NormalMatrixUpper(j.data(), m, n, normal.data(), 2);
  const Eigen::MatrixXd expected = j.transpose() * j;
  for (int c = 0; c < n; ++c)
    for (int r = 0; r <= c; ++r) EXPECT_NEAR(normal(r, c), expected(r, c), 1e-12 * expected.norm());

  Eigen::VectorXd b = Eigen::VectorXd::LinSpaced(n, -1.0, 2.0), x = b;
  Eigen::MatrixXd factor = normal;
  ASSERT_TRUE(CholeskyUpper(factor.data(), n, 2));
  CholeskySolveUpper(factor.data(), n, x.data());
  EXPECT_LT((expected * x - b).norm(), 1e-10 * b.norm());

  Eigen::VectorXd r = Eigen::VectorXd::LinSpaced(m, 0.5, -0.5), g(n), jx(m);
  TransposeTimes(j.data(), m, n, r.data(), g.data());
  EXPECT_LT((g - j.transpose() * r).norm(), 1e-12 * g.norm());
  Times(j.data(), m, n, x.data(), jx.data());
  EXPECT_LT((jx - j * x).norm(), 1e-12 * jx.norm());

  Eigen::MatrixXd indefinite = -Eigen::MatrixXd::Identity(n, n);
  EXPECT_FALSE(CholeskyUpper(indefinite.data(), n, 2));
  EXPECT_NE(BlasDescription().find("OpenBLAS"), std::string::npos);
}

// At a size with several panels (n = 700: 8 of them), the panels assemble the whole upper
// triangle, and one, two and three threads give the same bits, in both precisions.
TEST(DenseBlasTest, NormalMatrixPanelsAreCompleteAndThreadIndependent) {
  const int m = 300, n = 700;
  Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> j(m, n);
  for (int r = 0; r < m; ++r)
    for (int c = 0; c < n; ++c) j(r, c) = std::sin(0.3 + r * 1.37 + c * 0.071);
  const Eigen::MatrixXd expected = j.transpose() * j;
  Eigen::MatrixXd one(n, n), other(n, n);
  NormalMatrixUpper(j.data(), m, n, one.data(), 1);
  for (int c = 0; c < n; ++c)
    for (int r = 0; r <= c; ++r)
      ASSERT_NEAR(one(r, c), expected(r, c), 1e-11 * m) << r << ", " << c;
  for (int threads : {2, 3}) {
    NormalMatrixUpper(j.data(), m, n, other.data(), threads);
    EXPECT_EQ(one.triangularView<Eigen::Upper>().toDenseMatrix(),
              other.triangularView<Eigen::Upper>().toDenseMatrix()) << threads << " threads";
  }
  const Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> jf = j.cast<float>();
  Eigen::MatrixXf one32(n, n), two32(n, n);
  NormalMatrixUpper(jf.data(), m, n, one32.data(), 1);
  NormalMatrixUpper(jf.data(), m, n, two32.data(), 2);
  EXPECT_EQ(one32.triangularView<Eigen::Upper>().toDenseMatrix(),
            two32.triangularView<Eigen::Upper>().toDenseMatrix());
  for (int c = 0; c < n; ++c)
    for (int r = 0; r <= c; ++r)
      ASSERT_NEAR(one32(r, c), expected(r, c), 1e-4 * m) << r << ", " << c;
}

// The blocked Cholesky at a size of several blocks (n = 700, blocks of 192): its factor
// reproduces A (UᵀU = A to rounding, against Eigen's own product), solves as LAPACK's would,
// gives the same bits on one, two and three threads in both precisions, and refuses a matrix
// whose first blocks are positive definite but whose trailing part is not.
TEST(DenseBlasTest, BlockedCholeskyFactorsAndIsThreadIndependent) {
  const int m = 900, n = 700;
  Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> j(m, n);
  for (int r = 0; r < m; ++r)
    for (int c = 0; c < n; ++c) j(r, c) = std::sin(0.7 + r * 0.91 + c * 0.137);
  Eigen::MatrixXd a = j.transpose() * j;
  a.diagonal().array() += 1.0;
  Eigen::MatrixXd one = a, other(n, n);
  ASSERT_TRUE(CholeskyUpper(one.data(), n, 1));
  const Eigen::MatrixXd u = one.triangularView<Eigen::Upper>();
  EXPECT_LT((u.transpose() * u - a).cwiseAbs().maxCoeff(), 1e-10 * a.cwiseAbs().maxCoeff());
  const Eigen::LLT<Eigen::MatrixXd, Eigen::Upper> llt(a);
  const Eigen::VectorXd b = Eigen::VectorXd::LinSpaced(n, 1.0, -1.0);
  Eigen::VectorXd x = b;
  CholeskySolveUpper(one.data(), n, x.data());
  EXPECT_LT((x - llt.solve(b)).norm(), 1e-9 * x.norm());
  for (int threads : {2, 3}) {
    other = a;
    ASSERT_TRUE(CholeskyUpper(other.data(), n, threads));
    EXPECT_EQ(Eigen::MatrixXd(one.triangularView<Eigen::Upper>()),
              Eigen::MatrixXd(other.triangularView<Eigen::Upper>())) << threads << " threads";
  }
  Eigen::MatrixXf one32 = a.cast<float>(), two32 = one32;
  ASSERT_TRUE(CholeskyUpper(one32.data(), n, 1));
  ASSERT_TRUE(CholeskyUpper(two32.data(), n, 2));
  EXPECT_EQ(Eigen::MatrixXf(one32.triangularView<Eigen::Upper>()),
            Eigen::MatrixXf(two32.triangularView<Eigen::Upper>()));

  Eigen::MatrixXd indefinite = a;
  indefinite(n - 5, n - 5) = -1.0;  // in the last block: found only after the updates
  EXPECT_FALSE(CholeskyUpper(indefinite.data(), n, 2));
}

}  // namespace
}  // namespace hion::train
