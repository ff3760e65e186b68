// Hion trainer — how good a trained controller is, judged by what users see.
//
// On held-out (x_o, x_r) drawn from the weights' own distribution: the terminal error of the
// predicted plan, its open-loop cost J_h = ∫_0^{t_f} L(x_h, u_h) dt against the optimum J* of the
// direct-transcription oracle from the same (x_o, x_r), and, where the problem has one, the
// closed-form limit J_lim that J* approaches as its grid is refined (calculus of variations; see
// CalculusOfVariationsLimit). Plus the PMP residual RMS per group.
//
// The plan's x_h and u_h come from the same networks, so J_h and its terminal error say nothing
// about whether u_h drives the plant along x_h (a wrong control definition F_u gives a plan that
// looks optimal and a plant that goes elsewhere). So the plant's own dynamics are also integrated
// under u_h(t), open loop from x_o, and that trajectory's cost and terminal error reported.
#ifndef HION_TRAIN_EVALUATION_H_
#define HION_TRAIN_EVALUATION_H_

#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "hion/model/spec.h"

namespace hion::train {

struct EvaluationOptions {
  int samples = 200;
  std::uint64_t seed = 20261213;  ///< held out: training derives its seeds differently
  int oracle_intervals = 400;     ///< N of the direct-transcription grid
  /// Simpson intervals for J_h; the plant's RK4 takes half as many steps, on the same nodes
  int quadrature_intervals = 8000;
  int residual_points = 2000;     ///< 0: no PMP residual report
  /// false: no direct-transcription solve, so J* and every ratio to it are n/a (NaN); J_h /
  /// J_lim and the terminal errors stay. Two orders of magnitude faster: for progress reports
  /// and time-to-quality curves.
  bool oracle = true;
  /// Called after each held-out sample with the samples done and their number (progress lines
  /// of hion-evaluate); empty: not called.
  std::function<void(int done, int total)> on_sample;
};

/// One held-out sample.
struct SampleEvaluation {
  std::vector<double> x_o, x_r;
  double terminal_error = 0.0;  ///< max_j |x_h[referenced j](t_f) - x_r[j]|
  double cost = 0.0;            ///< J_h
  double oracle_cost = 0.0;     ///< J* (direct transcription); NaN if it did not converge
  double limit_cost = 0.0;      ///< J_lim; NaN where no closed form is known
  /// max_j |x[referenced j](t_f) - x_r[j]| of the plant integrated (RK4) under u_h(t) from x_o
  double plant_terminal_error = 0.0;
  double plant_cost = 0.0;      ///< ∫ L(x, u_h) dt along that plant trajectory
  /// Of the plan's quadrature nodes × bounded controls, how many have u_h beyond a bound by
  /// more than 1 % of its magnitude (0 for an unbounded problem).
  long points_beyond_bound = 0;
};

/// Median and 95th percentile of a quantity over the samples (NaNs excluded; count says how
/// many entered).
struct Quantiles {
  double median = 0.0, p95 = 0.0, max = 0.0;
  int count = 0;
};
Quantiles ComputeQuantiles(std::vector<double> values);

struct Evaluation {
  std::vector<SampleEvaluation> samples;
  Quantiles terminal_error;
  Quantiles cost_ratio;         ///< J_h / J*
  Quantiles limit_ratio;        ///< J_h / J_lim (empty where no limit is known or it is 0)
  Quantiles oracle_limit_ratio; ///< J* / J_lim: how close the oracle's grid is to the limit
  Quantiles plant_terminal_error;  ///< of the plant driven open loop by u_h
  Quantiles plant_cost_ratio;      ///< J_plant / J*
  int oracle_failures = 0;
  model::ResidualReport residuals;
  /// Of the plan points of bounded controls, the fraction beyond a bound by more than 1 % of
  /// it (the runtime clamp then acts); NaN for an unbounded problem.
  double fraction_beyond_bound = 0.0;
};

/// One bar of a config's QualityBars against an evaluation.
struct BarVerdict {
  std::string name;   ///< "terminal error median", "J_h / J_lim median", ...
  double value = 0.0, bar = 0.0;
  bool met = false;   ///< value ≤ bar
};

/// The bars of `bars` that `e` can judge, in the order of QualityBars: the cost bar on the median
/// of J_h / J_lim where the problem has a closed-form limit, else of J_h / J*, and left out when
/// `e` has neither (an evaluation without the oracle of a problem without a limit).
std::vector<BarVerdict> JudgeBars(const model::QualityBars& bars, const Evaluation& e);

/// Evaluates a weights file. False with a message if the file does not describe a known setup.
bool EvaluateWeights(const model::WeightsFile& weights, const EvaluationOptions& options,
                     Evaluation* out, std::string* error);

/// The infimum of J = ∫_0^T L dt over C² paths q with q(0) = q0, q(T) = r and a free initial
/// velocity, for a second-order system whose one control enters q'' with coefficient 1 and is
/// unbounded, and a cost with no control term: L = a q'^2 + b (q - r)^2 (a, b >= 0, no weight on
/// q itself). Then every path is feasible and
///   b = 0:         J = a (r - q0)^2 / T                  (constant speed)
///   a > 0, b > 0:  J = e0^2 sqrt(a b) coth(sqrt(b / a) T)  (e'' = (b/a) e, e = q - r)
///   a = 0:         J = 0 (move infinitely fast)
/// Empty when the cost is not of this form.
std::optional<double> CalculusOfVariationsLimit(const model::CostSpec& cost, int primitives, int order,
                                                double q0, double r, double horizon);

}  // namespace hion::train

#endif  // HION_TRAIN_EVALUATION_H_
