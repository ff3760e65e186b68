// Hion trainer — evaluation of trained controllers. See evaluation.h.
#include "hion/train/evaluation.h"

#include <algorithm>
#include <cmath>
#include <array>
#include <limits>
#include <optional>
#include <vector>

#include "hion/ocp/direct_transcription.h"
#include "hion/rk4.h"
#include "hion/model/setup.h"
#include "hion/train/collocation.h"
#include "hion/train/trainer.h"

namespace hion::train {

Quantiles ComputeQuantiles(std::vector<double> values) {
  values.erase(std::remove_if(values.begin(), values.end(), [](double v) { return std::isnan(v); }),
               values.end());
  Quantiles q;
  q.count = static_cast<int>(values.size());
  if (values.empty()) return q;
  std::sort(values.begin(), values.end());
  auto at = [&](double p) {  // linear interpolation between order statistics
    const double pos = p * (values.size() - 1);
    const std::size_t lo = static_cast<std::size_t>(std::floor(pos));
    const std::size_t hi = std::min(lo + 1, values.size() - 1);
    return values[lo] + (pos - lo) * (values[hi] - values[lo]);
  };
  q.median = at(0.5);
  q.p95 = at(0.95);
  q.max = values.back();
  return q;
}

std::optional<double> CalculusOfVariationsLimit(const model::CostSpec& cost, int primitives, int order,
                                                double q0, double r, double horizon) {
  if (primitives != 1 || order != 2 || cost.state_weight.size() != 2 ||
      cost.error_weight.size() != 1 || cost.referenced != std::vector<int>{0})
    return std::nullopt;
  for (double w : cost.control_weight)
    if (w != 0.0) return std::nullopt;
  if (cost.state_weight[0] != 0.0) return std::nullopt;
  const double a = cost.state_weight[1], b = cost.error_weight[0], e0 = q0 - r;
  if (a == 0.0) return 0.0;
  if (b == 0.0) return a * e0 * e0 / horizon;
  return e0 * e0 * std::sqrt(a * b) / std::tanh(std::sqrt(b / a) * horizon);
}

namespace {
/// max_j |x[referenced j] - x_r[j]|.
template <class Model, class State, class Reference>
double TerminalError(const Model& model, const State& x, const Reference& x_r) {
  double error = 0.0;
  for (int j = 0; j < Model::kReferenced; ++j)
    error = std::max(error, std::abs(x[model.referenced()[j]] - x_r[j]));
  return error;
}
}  // namespace

bool EvaluateWeights(const model::WeightsFile& weights, const EvaluationOptions& options,
                     Evaluation* out, std::string* error) {
  Evaluation result;
  long plan_nodes = 0, bounded_controls = 0;  // for the fraction of the plan beyond a bound
  const bool ok = model::WithSetup(
      weights.problem, weights.state_network, weights.costate_network, error,
      [&](const auto& setup) {
        using S = std::decay_t<decltype(setup)>;
        using Model = typename S::Model;
        using System = std::decay_t<decltype(setup.model->system())>;
        const Model& model = *setup.model;
        const std::vector<double> params = model::FlatParams(weights);
        if (static_cast<int>(params.size()) != model.num_params()) {
          *error = "weights: parameter count does not match the architecture";
          return false;
        }
        const double horizon = weights.problem.horizon;
        ocp::TranscriptionOptions dt_options;
        dt_options.intervals = options.oracle_intervals;
        const ocp::DirectTranscription<System, typename S::Cost> oracle(model.system(), setup.cost,
                                                                    dt_options, setup.box);
        const auto points = DrawCollocationPoints<S::N, 1>(weights.problem, options.samples,
                                                           options.seed);
        const int n = options.quadrature_intervals + options.quadrature_intervals % 2;
        for (const auto& p : points) {
          SampleEvaluation s;
          s.x_o.assign(p.x_o.begin(), p.x_o.end());
          s.x_r.assign(p.x_r.begin(), p.x_r.end());
          // The plan on the Simpson nodes t_i = i t_f / n: J_h by Simpson on L(x_h, u_h), and the
          // plant by RK4 steps of 2 t_f / n whose stages fall on the nodes 2k, 2k+1, 2k+1, 2k+2.
          std::vector<ControlVector<double, S::M>> u(n + 1);
          double sum = 0.0;
          for (int i = 0; i <= n; ++i) {
            const double t = horizon * i / n;
            const auto plan =
                model.template Evaluate<System::kOrder, false>(params.data(), t, p.x_o, p.x_r);
            u[i] = plan.Control();
            for (int c = 0; c < S::M; ++c) {
              if (!setup.box.Bounded(c)) continue;
              const double lo = setup.box.min[c], hi = setup.box.max[c];
              // "Above 1.01 × the bound": beyond each finite bound by 1 % of its magnitude.
              if (u[i][c] > hi + 0.01 * std::abs(hi) || u[i][c] < lo - 0.01 * std::abs(lo))
                ++s.points_beyond_bound;
            }
            const double l = setup.cost(t, plan.State(), p.x_r, u[i]);
            sum += (i == 0 || i == n ? 1.0 : (i % 2 ? 4.0 : 2.0)) * l;
            if (i == n) s.terminal_error = TerminalError(model, plan.State(), p.x_r);
          }
          s.cost = sum * horizon / (3.0 * n);
          // The plant's state with the running cost appended, so that RK4 integrates both.
          std::array<double, S::N + 1> plant{};
          for (int k = 0; k < S::N; ++k) plant[k] = p.x_o[k];
          for (int step = 0; step < n / 2; ++step) {
            int stage = 0;
            plant = Rk4Step(
                [&](double t, const std::array<double, S::N + 1>& y) {
                  static constexpr int kNode[4] = {0, 1, 1, 2};  // Rk4Step's call order
                  const auto& control = u[2 * step + kNode[stage++]];
                  StateVector<double, S::N> x;
                  for (int k = 0; k < S::N; ++k) x[k] = y[k];
                  const auto f = model.system().Dynamics(t, x, control);
                  std::array<double, S::N + 1> dy;
                  for (int k = 0; k < S::N; ++k) dy[k] = f[k];
                  dy[S::N] = setup.cost(t, x, p.x_r, control);
                  return dy;
                },
                horizon * (2 * step) / n, 2.0 * horizon / n, plant);
          }
          StateVector<double, S::N> plant_final;
          for (int k = 0; k < S::N; ++k) plant_final[k] = plant[k];
          s.plant_terminal_error = TerminalError(model, plant_final, p.x_r);
          s.plant_cost = plant[S::N];
          s.oracle_cost = std::numeric_limits<double>::quiet_NaN();
          if (options.oracle) {
            const auto solution = oracle.Solve(p.x_o, p.x_r, horizon);
            if (solution.converged) s.oracle_cost = solution.cost;
            else ++result.oracle_failures;
          }
          // The closed form is of the unbounded problem: no limit of a bounded one.
          const auto limit =
              weights.problem.HasControlBounds()
                  ? std::nullopt
                  : CalculusOfVariationsLimit(weights.problem.cost, System::kPrimitives,
                                              System::kOrder, p.x_o[0], p.x_r[0], horizon);
          s.limit_cost = limit ? *limit : std::numeric_limits<double>::quiet_NaN();
          result.samples.push_back(std::move(s));
          if (options.on_sample)
            options.on_sample(static_cast<int>(result.samples.size()), static_cast<int>(points.size()));
        }
        for (int c = 0; c < S::M; ++c) bounded_controls += setup.box.Bounded(c);
        plan_nodes = n + 1;
        return true;
      });
  if (!ok) return false;
  std::vector<double> terminal, ratio, limit_ratio, oracle_limit, plant_terminal, plant_ratio;
  long beyond = 0;
  for (const auto& s : result.samples) {
    beyond += s.points_beyond_bound;
    terminal.push_back(s.terminal_error);
    plant_terminal.push_back(s.plant_terminal_error);
    plant_ratio.push_back(s.oracle_cost > 0 ? s.plant_cost / s.oracle_cost
                                            : std::numeric_limits<double>::quiet_NaN());
    ratio.push_back(s.oracle_cost > 0 ? s.cost / s.oracle_cost
                                      : std::numeric_limits<double>::quiet_NaN());
    const bool has_limit = std::isfinite(s.limit_cost) && s.limit_cost > 0;
    limit_ratio.push_back(has_limit ? s.cost / s.limit_cost : std::numeric_limits<double>::quiet_NaN());
    oracle_limit.push_back(has_limit ? s.oracle_cost / s.limit_cost
                                     : std::numeric_limits<double>::quiet_NaN());
  }
  const long bounded_points =
      static_cast<long>(result.samples.size()) * plan_nodes * bounded_controls;
  result.fraction_beyond_bound =
      bounded_points > 0 ? static_cast<double>(beyond) / static_cast<double>(bounded_points)
                         : std::numeric_limits<double>::quiet_NaN();
  result.terminal_error = ComputeQuantiles(terminal);
  result.cost_ratio = ComputeQuantiles(ratio);
  result.limit_ratio = ComputeQuantiles(limit_ratio);
  result.oracle_limit_ratio = ComputeQuantiles(oracle_limit);
  result.plant_terminal_error = ComputeQuantiles(plant_terminal);
  result.plant_cost_ratio = ComputeQuantiles(plant_ratio);
  if (options.residual_points > 0 &&
      !EvaluateResiduals(weights, weights.provenance.config.weights, options.residual_points,
                         options.seed + 1, &result.residuals, error))
    return false;
  *out = std::move(result);
  return true;
}

std::vector<BarVerdict> JudgeBars(const model::QualityBars& bars, const Evaluation& e) {
  std::vector<BarVerdict> out;
  auto judge = [&](const char* name, const Quantiles& q, double value,
                   const std::optional<double>& bar) {
    if (!bar || q.count == 0) return;
    out.push_back({name, value, *bar, value <= *bar});
  };
  judge("terminal error median", e.terminal_error, e.terminal_error.median,
        bars.terminal_error_median);
  judge("terminal error p95", e.terminal_error, e.terminal_error.p95, bars.terminal_error_p95);
  if (e.limit_ratio.count > 0)
    judge("J_h / J_lim median", e.limit_ratio, e.limit_ratio.median, bars.cost_ratio_median);
  else
    judge("J_h / J* median", e.cost_ratio, e.cost_ratio.median, bars.cost_ratio_median);
  return out;
}

}  // namespace hion::train
