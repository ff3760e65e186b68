// Hion model — the plain data of a training config and of a weights file.
//
// These structs are what the JSON files (docs/formats.md) hold, after validation; json_io.h
// reads and writes them. Nothing here depends on the system's type: the trainer dispatches on
// ProblemSpec::system at run time.
#ifndef HION_MODEL_SPEC_H_
#define HION_MODEL_SPEC_H_

#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace hion::model {

/// Version of both file formats written by this build; readers accept exactly this version.
inline constexpr int kFormatVersion = 1;

/// A scalar distribution: uniform on [a, b), or normal with mean a and standard deviation b.
struct Distribution {
  enum class Kind { kUniform, kNormal };
  Kind kind = Kind::kUniform;
  double a = 0.0;
  double b = 1.0;
};

/// Where training draws (x_o, x_r) from (paper §3.1): x_o[i] ~ observed[i];
/// x_r[j] = x_o[referenced[j]] + reference_noise[j].
struct SamplingSpec {
  std::vector<Distribution> observed;
  std::vector<Distribution> reference_noise;
};

/// The quadratic Lagrangian (runtime/include/hion/cost.h, QuadraticCost).
struct CostSpec {
  std::vector<int> referenced;         ///< state index targeted by each x_r entry
  std::vector<double> state_weight;    ///< per state
  std::vector<double> error_weight;    ///< per reference
  std::vector<double> control_weight;  ///< per control
  /// Where the control terms are measured from (QuadraticCost::control_origin): 0, or the
  /// input that holds the system at rest on the reference.
  enum class ControlOrigin { kZero, kEquilibrium } control_origin = ControlOrigin::kZero;
};

/// The optimal-control problem a model solves: system, cost, horizon, mask, input distribution.
struct ProblemSpec {
  std::string system;                       ///< System::kName
  std::map<std::string, double> constants;  ///< System::VisitConstants names -> values
  CostSpec cost;
  double horizon = 1.0;                     ///< t_f
  std::vector<bool> invariant;              ///< invariant mask, per primitive
  SamplingSpec sampling;
  /// Bounds on the controls (u_min <= u <= u_max, runtime/include/hion/control_box.h), one per
  /// control, ±infinity where a side is unbounded; both empty: an unbounded problem (the file
  /// has no "control_bounds").
  std::vector<double> control_min, control_max;

  bool HasControlBounds() const { return !control_min.empty(); }
};

/// Architecture of one generator network (runtime/include/hion/mlp.h).
struct NetworkSpec {
  int width = 20;
  int depth = 2;
  int blocks = 1;
};

/// Weight of each PMP residual group in the loss (paper Eq. 22; docs/method.md §3).
struct ResidualWeights {
  double terminal_state = 1.0;     ///< x_h^r(t_f) - x_r
  double costate = 1.0;            ///< lambda_h' + dH/dx
  double terminal_costate = 1.0;   ///< lambda_h^{not r}(t_f)
  double stationarity = 1.0;       ///< dH/du
  /// > 0: each point's residuals relative to how far its x_o is from rest on its reference,
  /// that distance floored at this value (train::PmpScales::AtPoint). 0: absolute residuals.
  double relative_to_rest = 0.0;
};

/// One stage of the optimisation schedule: `rounds` solves of `iterations` each, with fresh
/// collocation points drawn before every round.
struct StageSpec {
  /// kLbfgs: Ceres' line search with L-BFGS directions ("lbfgs"); kLevenbergMarquardt: Ceres'
  /// Levenberg–Marquardt with its dense normal Cholesky ("lm"); kLevenbergMarquardtBlas: the
  /// trainer's own Levenberg–Marquardt on the CPU's BLAS ("lm_blas", levenberg_marquardt.h).
  enum class Solver { kLbfgs, kLevenbergMarquardt, kLevenbergMarquardtBlas };
  /// Of the normal equations of "lm_blas": double, or single precision refined in double.
  enum class Precision { kDouble, kMixed };
  Solver solver = Solver::kLevenbergMarquardt;
  int rounds = 1;
  int iterations = 50;
  int points = 1000;
  /// Elapsed times are drawn as t̂ = t_f U^time_power, U ~ U(0, 1): 1 is uniform; larger values
  /// put more points near t̂ = 0, where the optimal control of a singular problem changes fastest
  /// (density ∝ t̂^(1/time_power − 1)).
  double time_power = 1.0;
  Precision precision = Precision::kDouble;  ///< "lm_blas" only
  /// A `fraction` of the points moved toward rest on their reference: x_o = x_rest + s (x_o −
  /// x_rest), s log-uniform in [down_to, 1] (x_rest = x_r on the referenced states, 0 on the
  /// others), so that plans from near rest — where a loop observed often spends its time —
  /// are sampled at every scale. fraction 0: none (the problem's distribution as it is).
  struct TowardRest {
    double fraction = 0.0;
    double down_to = 1e-3;
  } toward_rest{};
};

/// The solver's name in configs: "lbfgs", "lm" or "lm_blas".
const char* SolverName(StageSpec::Solver solver);

/// True for the solvers that form a dense normal matrix (parameters² doubles).
inline bool FormsNormalMatrix(StageSpec::Solver solver) {
  return solver != StageSpec::Solver::kLbfgs;
}

/// What a trained controller must reach on held-out samples of its own distribution (the bars
/// of weights/RESULTS.md); each optional. hion-train's held-out check shows them beside its
/// figures, hion-evaluate gives its verdict against them.
struct QualityBars {
  std::optional<double> terminal_error_median;  ///< of max_j |x_h,j(t_f) − x_r,j|
  std::optional<double> terminal_error_p95;
  /// On the median of J_h / J_lim where the problem has a closed-form limit, else of J_h / J*
  std::optional<double> cost_ratio_median;
  bool empty() const { return !terminal_error_median && !terminal_error_p95 && !cost_ratio_median; }
};

/// A training run (`hion-train CONFIG.json`).
struct TrainingConfig {
  ProblemSpec problem;
  NetworkSpec state_network;
  NetworkSpec costate_network;
  ResidualWeights weights;
  std::vector<StageSpec> schedule;
  std::uint64_t seed = 1;
  int threads = 2;
  double checkpoint_seconds = 60.0;  ///< at most this long between checkpoints
  QualityBars bars;                  ///< written only when one is set
};

/// RMS of each residual group on the last collocation set.
struct ResidualReport {
  double terminal_state = 0.0;
  double costate = 0.0;
  double terminal_costate = 0.0;
  double stationarity = 0.0;
};

/// Where a weights file came from.
struct Provenance {
  TrainingConfig config;      ///< the config of the run that wrote the file
  std::string parent;         ///< weights the run started from (--init), or empty
  int iterations = 0;         ///< Ceres iterations over all stages
  // No wall time here: the same config and seed must give the same bytes.
  ResidualReport residuals;
};

/// A trained T-mano model (`weights/*.json`).
struct WeightsFile {
  ProblemSpec problem;
  NetworkSpec state_network;
  NetworkSpec costate_network;
  std::vector<double> state_params;    ///< flat layout of runtime/include/hion/mlp.h
  std::vector<double> costate_params;
  Provenance provenance;
};

/// Both generators' parameters in the flat order T-mano reads them: state generator first.
inline std::vector<double> FlatParams(const WeightsFile& w) {
  std::vector<double> params = w.state_params;
  params.insert(params.end(), w.costate_params.begin(), w.costate_params.end());
  return params;
}

}  // namespace hion::model

#endif  // HION_MODEL_SPEC_H_
