// Hion baselines — PINC: physics-informed neural nets for control (Antonelo, Camponogara, Seman,
// Jordanou, de Souza, Hübner 2024, Neurocomputing), the PINN-MPC of the paper's Table 1.
//
// The model. A network predicts the state over one window of length T_s from the window's
// start state x and a control u held constant over it:
//
//   x̂(t; x, u) = x + (t / T_s) · S · net(t / T_s, (x − c_x) / S, (u − c_u) / S_u),  t ∈ [0, T_s],
//
// where net is the runtime's hion::Mlp (SiLU, residual blocks; runtime/include/hion/mlp.h) with
// 1 + N + M inputs and N outputs, and c, S are the centres and half-widths of the training box
// (PincDomain): every input lies in [−1, 1] on the box, and the output is in units of the box.
// The factor t / T_s makes the initial condition hard, x̂(0) = x for any weights. (Antonelo et
// al. learn it with a soft initial-condition loss; a hard one is the same model class with one
// loss term fewer, a fair improvement, as T-mano's own Taylor operator is.)
//
// Training (hion-train-pinc, docs/formats.md "PINC") minimises the physics residual only —
// no simulated trajectories are used, as in Antonelo et al. without data:
//
//   r(t; x, u) = (dx̂/dt − f(x̂, u)) · T_s / S        at t ~ U(0, T_s), x ~ U(box), u ~ U(box),
//
// with dx̂/dt from hion::Taylor<·, 1> (the network is evaluated on a degree-1 Taylor series in
// t, the runtime's one Taylor operator; no finite differences).
//
// The controller (PincMpc). At each observation the MPC chains the network over `Moves` windows
// (x_{k+1} = x̂(T_s; x_k, u_k)) and chooses the zero-order-hold moves u_0..u_{Moves−1} that
// minimise
//
//   Σ_k Σ_q T_s w_q L(x̂(T_s τ_q; x_k, u_k), x_r, u_k) + ρ |x_Moves[referenced] − x_r|²
//
// (the running cost ∫L by Gauss–Legendre quadrature with 4 nodes τ_q per window, exact for
// polynomials of degree 7 in t; the terminal condition as a heavy quadratic penalty ρ, default
// 1e4, which holds it to ~1e-7 here — Antonelo et al. use soft constraints too), within the
// box's control range (Ceres bounds), with Ceres' Levenberg–Marquardt on the least-squares form
// of that sum (each quadratic term of L is a residual; Jets through the network give the
// Jacobian). Each solve is warm-started from the previous moves shifted by the windows elapsed. Move k is played over [t_o + k T_s,
// t_o + (k + 1) T_s).
//
// Host only (heap, Ceres). Functions returning bool never throw.
#ifndef HION_BASELINES_PINC_H_
#define HION_BASELINES_PINC_H_

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <functional>
#include <limits>
#include <map>
#include <string>
#include <type_traits>
#include <vector>

#include <ceres/ceres.h>

#include "hion/controller.h"
#include "hion/finite.h"
#include "hion/mlp.h"
#include "hion/system.h"
#include "hion/taylor.h"
#include "hion/train/mlp_reverse.h"
#include "hion/train/trainer.h"
#include "hion/model/spec.h"

namespace hion::baselines {

/// Value of the "format" field of a PINC training config and of a PINC weights file.
inline constexpr const char* kPincConfigFormat = "hion-pinc-config";
inline constexpr const char* kPincWeightsFormat = "hion-pinc-weights";
/// Version of both formats written by this build; readers accept exactly this version.
inline constexpr int kPincFormatVersion = 1;

/// Bounds of a PINC window T_s in seconds (configs, weights, CheckPincModel()): PincMpc's
/// horizon is 5 windows, held to model::kMinHorizon..kMaxHorizon like every horizon.
inline constexpr double kPincMinWindow = 2e-4;
inline constexpr double kPincMaxWindow = 2e3;
/// PincMpc predicts at most this many windows ahead of its plan's start (the held last move
/// rolled out window by window, one network evaluation each); later times get the last move
/// and a NaN prediction, with kStatusBeyondHorizon.
inline constexpr int kPincMaxRolloutWindows = 100000;

/// A closed interval [lo, hi], lo < hi.
struct PincInterval {
  double lo = -1.0;
  double hi = 1.0;
  double center() const { return 0.5 * (lo + hi); }
  double half_width() const { return 0.5 * (hi - lo); }
};

/// The training box: where window start states and moves are drawn from, and what scales the
/// network's inputs and outputs. The MPC limits its moves to `control`.
struct PincDomain {
  std::vector<PincInterval> state;    ///< one per state
  std::vector<PincInterval> control;  ///< one per control
};

/// A trained PINC model: everything the prediction needs.
struct PincModel {
  std::string system;                       ///< System::kName
  std::map<std::string, double> constants;  ///< the system's constants it was trained for
  double window = 0.5;                      ///< T_s
  PincDomain domain;
  model::NetworkSpec network;               ///< width, depth, blocks of the hion::Mlp
  std::vector<double> params;               ///< flat layout of runtime/include/hion/mlp.h
};

/// Reads a "hion-pinc-weights" file (docs/formats.md), strictly; messages start with `path`.
/// A failed load leaves `*model` unchanged.
bool LoadPincModel(const std::string& path, PincModel* model, std::string* error);

// ---- the network ------------------------------------------------------------------------------

/// PINC's prediction for a system with N states and M controls (see file comment).
template <int N, int M>
class PincNetwork {
 public:
  static constexpr int kStates = N;
  static constexpr int kControls = M;
  static constexpr int kInputs = 1 + N + M;
  using Net = Mlp<kInputs, N, Eigen::Dynamic>;

  /// The network of `model`'s architecture and box (sizes must be N and M: CheckPincModel()).
  explicit PincNetwork(const PincModel& model)
      : net_(model.network.width, model.network.depth, model.network.blocks),
        window_(model.window) {
    for (int i = 0; i < N; ++i) {
      x_center_[i] = model.domain.state[i].center();
      x_scale_[i] = model.domain.state[i].half_width();
    }
    for (int j = 0; j < M; ++j) {
      u_center_[j] = model.domain.control[j].center();
      u_scale_[j] = model.domain.control[j].half_width();
    }
  }

  const Net& net() const { return net_; }
  int num_params() const { return net_.num_params(); }
  double window() const { return window_; }
  /// S: the half-widths of the state box, the unit of the network's output.
  const std::array<double, N>& state_scale() const { return x_scale_; }

  /// The network's input as degree-K Taylor series in t: (t / T_s, scaled x, scaled u); only
  /// the time row has a derivative.
  template <int K, class T>
  SeriesMatrix<T, kInputs, K> Input(const T& t, const std::array<T, N>& x,
                                    const std::array<T, M>& u) const {
    SeriesMatrix<T, kInputs, K> in;
    in.setConstant(Constant<T>(0));
    in(0, 0) = t / Constant<T>(window_);
    if constexpr (K >= 1) in(0, 1) = Constant<T>(1.0 / window_);
    for (int i = 0; i < N; ++i)
      in(1 + i, 0) = (x[i] - Constant<T>(x_center_[i])) / Constant<T>(x_scale_[i]);
    for (int j = 0; j < M; ++j)
      in(1 + N + j, 0) = (u[j] - Constant<T>(u_center_[j])) / Constant<T>(u_scale_[j]);
    return in;
  }

  /// x̂ = x + (t / T_s) S y as degree-K series in t, from the network's output series y.
  template <int K, class T>
  std::array<Taylor<T, K>, N> StateFromOutput(const T& t, const std::array<T, N>& x,
                                              const SeriesMatrix<T, N, K>& y) const {
    Taylor<T, K> tau(t / Constant<T>(window_));
    if constexpr (K >= 1) tau.c[1] = Constant<T>(1.0 / window_);
    std::array<Taylor<T, K>, N> state;
    for (int i = 0; i < N; ++i) {
      Taylor<T, K> yi;
      for (int m = 0; m <= K; ++m) yi.c[m] = y(i, m);
      state[i] = tau * yi * Constant<T>(x_scale_[i]) + x[i];
    }
    return state;
  }

  /// x̂(t; x, u) and its first K time derivatives (normalised Taylor coefficients).
  template <int K, class T>
  std::array<Taylor<T, K>, N> StateSeries(const T* params, const T& t, const std::array<T, N>& x,
                                          const std::array<T, M>& u) const {
    return StateFromOutput<K>(t, x, net_.template Forward<K>(params, Input<K>(t, x, u)));
  }

  /// x̂(t; x, u).
  template <class T>
  std::array<T, N> State(const T* params, const T& t, const std::array<T, N>& x,
                         const std::array<T, M>& u) const {
    const auto s = StateSeries<0>(params, t, x, u);
    std::array<T, N> out;
    for (int i = 0; i < N; ++i) out[i] = s[i].c[0];
    return out;
  }

  /// The physics residual (dx̂/dt − f(x̂, u)) T_s / S of a degree-1 prediction.
  template <class System, class T>
  std::array<T, N> PhysicsResidual(const System& system, const T& t,
                                   const std::array<Taylor<T, 1>, N>& state,
                                   const std::array<T, M>& u) const {
    StateVector<T, N> value;
    for (int i = 0; i < N; ++i) value[i] = state[i].c[0];
    const StateVector<T, N> f = system.Dynamics(t, value, u);
    std::array<T, N> r;
    for (int i = 0; i < N; ++i)
      r[i] = (state[i].c[1] - f[i]) * Constant<T>(window_ / x_scale_[i]);
    return r;
  }

 private:
  Net net_;
  double window_;
  std::array<double, N> x_center_{}, x_scale_{};
  std::array<double, M> u_center_{}, u_scale_{};
};

/// True if `model` fits a system with `states` states and `controls` controls and is
/// internally consistent (box, window, parameter count, finite weights); else false with a
/// message in `error` (may be null).
bool CheckPincModel(const PincModel& model, int states, int controls, std::string* error);

// ---- training ---------------------------------------------------------------------------------

/// A PINC training run (`hion-train-pinc CONFIG.json`): docs/formats.md, section "PINC".
struct PincTrainingConfig {
  std::string system;
  std::map<std::string, double> constants;  ///< all of the system's constants, after defaults
  double window = 0.5;
  PincDomain domain;
  model::NetworkSpec network{32, 2, 1};
  /// Stages of Ceres solves; `points` collocation points (t, x, u) are redrawn every round.
  std::vector<model::StageSpec> schedule;
  std::uint64_t seed = 1;
  int threads = 2;
};

/// Held-out accuracy of a model against RK4 integration of the ODE (EvaluatePinc()).
struct PincAccuracy {
  int samples = 0;             ///< start states and moves drawn uniformly from the box
  std::uint64_t seed = 0;
  int windows = 5;             ///< length of the chained rollout
  std::vector<double> window_rms, window_max;    ///< per state: x̂(T_s) − x(T_s)
  std::vector<double> rollout_rms, rollout_max;  ///< per state: after `windows` chained windows
};

/// Where a weights file came from (no wall time: the same config gives the same bytes).
struct PincProvenance {
  PincTrainingConfig config;
  int iterations = 0;          ///< Ceres iterations over all stages
  double residual_rms = 0.0;   ///< RMS scaled physics residual on the last round's points
  PincAccuracy held_out;
};

/// The contents of a "hion-pinc-weights" file.
struct PincWeightsFile {
  PincModel model;
  PincProvenance provenance;
};

/// Progress of a training run, reported after every round and every few seconds.
struct PincProgress : train::ScheduleProgress {  ///< cost: ½ mean squared scaled residual
  bool round_done = false;
};

/// Reads a "hion-pinc-config" document strictly (first bad field named by its JSON path).
bool LoadPincTrainingConfig(const std::string& path, PincTrainingConfig* config,
                            std::string* error);
/// Parses a config from JSON text (messages without a path prefix).
bool ParsePincTrainingConfig(const std::string& text, PincTrainingConfig* config,
                             std::string* error);
/// Reads a "hion-pinc-weights" file with its provenance.
bool LoadPincWeightsFile(const std::string& path, PincWeightsFile* weights, std::string* error);
/// The deterministic text of a weights file (same data, same bytes; doubles read back exactly).
bool PincWeightsFileToText(const PincWeightsFile& weights, std::string* text, std::string* error);
/// The deterministic text of a config.
bool PincTrainingConfigToText(const PincTrainingConfig& config, std::string* text,
                              std::string* error);
/// Validates, then writes atomically.
bool SavePincWeightsFile(const std::string& path, const PincWeightsFile& weights,
                         std::string* error);

/// Fits the weights of `config` from its seed's initial weights; progress to `on_progress`
/// (may be empty). The held-out accuracy is measured with `held_out_samples` samples.
bool TrainPinc(const PincTrainingConfig& config, const std::function<void(const PincProgress&)>&
                   on_progress, int held_out_samples, PincWeightsFile* out, std::string* error);

/// The initial weights a run of `config` starts from (hion::InitializeUniform, seeded from
/// config.seed).
bool InitialPincParams(const PincTrainingConfig& config, std::vector<double>* params,
                       std::string* error);

/// Held-out accuracy against RK4 of the ODE (200 steps per window): `samples` start states and
/// moves uniform in the box (seeded) for x̂(T_s); and as many `windows`-window chained rollouts
/// (a fresh uniform move per window) whose true window start states all stay in the box — the
/// model's domain, as in MPC use (a draw that leaves it is redrawn).
bool EvaluatePinc(const PincModel& model, int samples, std::uint64_t seed, int windows,
                  PincAccuracy* accuracy, std::string* error);

/// One collocation point of training: a time in the window, a start state, a move.
template <int N, int M>
struct PincSample {
  double t = 0.0;
  std::array<double, N> x{};
  std::array<double, M> u{};
};

/// The scaled physics residuals of one sample as a function of all weights, on Jets through
/// everything (for ceres::DynamicAutoDiffCostFunction): the Jacobian oracle of PincPhysicsCost.
template <class System>
struct PincJetResidual {
  static constexpr int N = System::kStates, M = System::kControls;
  const System* system;
  const PincNetwork<N, M>* network;
  PincSample<N, M> sample;
  double scale = 1.0;  ///< every residual is multiplied by this

  template <class T>
  bool operator()(T const* const* params, T* residuals) const {
    std::array<T, N> x;
    std::array<T, M> u;
    for (int i = 0; i < N; ++i) x[i] = T(sample.x[i]);
    for (int j = 0; j < M; ++j) u[j] = T(sample.u[j]);
    const T t(sample.t);
    const auto state = network->template StateSeries<1>(params[0], t, x, u);
    const auto r = network->PhysicsResidual(*system, t, state, u);
    for (int i = 0; i < N; ++i) residuals[i] = r[i] * scale;
    return true;
  }
};

/// The scaled physics residuals of a shard of samples, N per sample, with the fast Jacobian:
/// the network runs on doubles recording an MlpTape (trainer/include/hion/train/mlp_reverse.h),
/// the residuals are differentiated with Jets with respect to the network's 2N output Taylor
/// coefficients only, and the tape's reverse pass carries that to the weights. Held to
/// PincJetResidual in tests/baselines/pinc_test.cpp.
template <class System>
class PincPhysicsCost final : public ceres::CostFunction {
 public:
  static constexpr int N = System::kStates, M = System::kControls;
  using Sample = PincSample<N, M>;

  PincPhysicsCost(const System* system, const PincNetwork<N, M>* network, double scale,
                  std::vector<Sample> samples)
      : system_(system), network_(network), scale_(scale), samples_(std::move(samples)) {
    set_num_residuals(N * static_cast<int>(samples_.size()));
    mutable_parameter_block_sizes()->push_back(network_->num_params());
  }

  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override {
    const int stride = network_->num_params();
    for (std::size_t s = 0; s < samples_.size(); ++s) {
      double* rows = (jacobians && jacobians[0]) ? jacobians[0] + s * N * stride : nullptr;
      if (!EvaluateSample(samples_[s], parameters[0], residuals + s * N, rows)) return false;
    }
    return true;
  }

  /// Residuals of one sample and, when `jacobian` is not null, their N x num_params() row-major
  /// Jacobian.
  bool EvaluateSample(const Sample& sample, const double* params, double* residuals,
                      double* jacobian) const {
    using J = ceres::Jet<double, 2 * N>;
    tape_.Clear();
    const SeriesMatrix<double, N, 1> y = network_->net().template Forward<1>(
        params, network_->template Input<1>(sample.t, sample.x, sample.u), tape_);
    SeriesMatrix<J, N, 1> y_jet;
    for (int i = 0; i < N; ++i)
      for (int m = 0; m <= 1; ++m) y_jet(i, m) = J(y(i, m), 2 * i + m);
    std::array<J, N> x;
    std::array<J, M> u;
    for (int i = 0; i < N; ++i) x[i] = J(sample.x[i]);
    for (int j = 0; j < M; ++j) u[j] = J(sample.u[j]);
    const J t(sample.t);
    const auto state = network_->template StateFromOutput<1>(t, x, y_jet);
    const auto r = network_->PhysicsResidual(*system_, t, state, u);
    for (int i = 0; i < N; ++i) {
      residuals[i] = r[i].a * scale_;
      if (!std::isfinite(residuals[i])) return false;
    }
    if (jacobian == nullptr) return true;
    const int stride = network_->num_params();
    std::fill(jacobian, jacobian + static_cast<std::ptrdiff_t>(N) * stride, 0.0);
    Eigen::MatrixXd cotangent(N, N * 2);  // column s*2+m: d r_s / d y(:, m)
    for (int s = 0; s < N; ++s)
      for (int i = 0; i < N; ++i)
        for (int m = 0; m <= 1; ++m) cotangent(i, s * 2 + m) = r[s].v[2 * i + m] * scale_;
    tape_.Backward(params, cotangent, N, jacobian, stride, false);
    return true;
  }

 private:
  const System* system_;
  const PincNetwork<N, M>* network_;
  double scale_;
  std::vector<Sample> samples_;
  mutable train::MlpTape<1> tape_;  // Ceres never evaluates one block on two threads
};

// ---- the MPC ----------------------------------------------------------------------------------

/// Settings of a PincMpc. Sizes of the vectors: M (the system's controls) or empty.
struct PincMpcOptions {
  /// ρ of the terminal penalty ρ |x̂[referenced](Moves T_s) − x_r|² (relative to ∫L ~ 1).
  double terminal_weight = 1e4;
  /// Move limits; empty: the model's control box (outside it the network was never trained).
  std::vector<double> u_min, u_max;
  /// The command while there is no plan; empty: zeros.
  std::vector<double> fallback;
  int max_iterations = 100;
  int num_threads = 1;
};

/// Solve-time statistics of a PincMpc.
struct PincSolveStats {
  int solves = 0;
  int failures = 0;
  double median_seconds = 0.0;
  double max_seconds = 0.0;
  double mean_iterations = 0.0;
};

/// PINC's MPC on a trained PincModel: `Moves` zero-order-hold moves of length T_s over a horizon
/// of Moves T_s (see file comment). Cost is a QuadraticCost (its weights define the
/// least-squares residuals). A controller of hion/controller.h; observations may come at any
/// times (each one re-solves).
template <class System, class Cost, int Moves = 5>
class PincMpc : public ControllerTypes<double, System::kStates, System::kControls, Cost::kReferenced> {
  using Types = ControllerTypes<double, System::kStates, System::kControls, Cost::kReferenced>;

 public:
  using typename Types::State;
  using typename Types::Control;
  using typename Types::Reference;
  using Types::kStates;
  using Types::kControls;
  using Types::kReferenced;
  static constexpr int kMoves = Moves;
  static constexpr int kNodes = 4;  ///< Gauss–Legendre nodes per window
  using Network = PincNetwork<kStates, kControls>;

  /// `model` must be trained for System (CheckPincModel()); otherwise valid() is false and
  /// every call reports kStatusNoPlan | kStatusFallback with the fallback command.
  PincMpc(const PincModel& model, const Cost& cost, const PincMpcOptions& options)
      : model_(model), cost_(cost), options_(options),
        valid_(CheckPincModel(model, kStates, kControls, &error_) && CheckOptions(&error_)),
        network_(valid_ ? model : DummyModel()) {
    if (!valid_) return;
    for (int c = 0; c < kControls; ++c) {
      u_min_[c] = options_.u_min.empty() ? model_.domain.control[c].lo : options_.u_min[c];
      u_max_[c] = options_.u_max.empty() ? model_.domain.control[c].hi : options_.u_max[c];
      fallback_[c] = options_.fallback.empty() ? 0.0 : options_.fallback[c];
    }
    jet_params_.reserve(model_.params.size());
    for (double p : model_.params) jet_params_.emplace_back(p);
    moves_.fill(0.0);
    for (int k = 0; k < Moves; ++k)
      for (int c = 0; c < kControls; ++c)
        moves_[k * kControls + c] = std::clamp(fallback_[c], u_min_[c], u_max_[c]);
    static_assert(IsController<PincMpc>::value,
                  "not a controller of hion/controller.h (its aliases; Observe, "
                  "SetReference, Command, Predict)");
  }

  bool valid() const { return valid_; }
  const std::string& error() const { return error_; }

  /// A measured state at time t: re-solves from it (when a reference is known).
  std::uint32_t Observe(const State& x, double t) {
    if (!valid_) return kStatusNoPlan | kStatusFallback;
    if (!AllFinite(x) || !std::isfinite(t)) return kStatusRejectedObservation;
    pending_origin_ = x;
    pending_time_ = t;
    has_observation_ = true;
    if (!has_reference_) return kStatusOk;
    return Solve();
  }

  /// A new reference at time t. With a plan under way and a changed x_r, re-solves from the
  /// network's predicted state at t (kStatusReplanned).
  std::uint32_t SetReference(const Reference& x_r, double t) {
    if (!valid_) return kStatusNoPlan | kStatusFallback;
    if (!AllFinite(x_r) || !std::isfinite(t)) return kStatusRejectedReference;
    const bool changed = !has_reference_ || x_r != x_r_;
    x_r_ = x_r;
    has_reference_ = true;
    if (!changed || !has_observation_) return kStatusOk;
    if (!has_plan_) return Solve();  // the observation came before the first reference
    State x;
    Control u;
    const std::uint32_t status = Predict(t, &x, &u);
    if (!AllFinite(x)) return status | kStatusFallback;
    pending_origin_ = x;
    pending_time_ = t;
    const std::uint32_t solved = Solve();
    return solved & kStatusFallback ? solved : solved | kStatusReplanned;
  }

  /// The move of the window containing t (the last move beyond the horizon: kStatusBeyondHorizon).
  std::uint32_t Command(double t, Control* u) {
    State x;
    return Predict(t, &x, u);
  }

  /// The network's predicted state at t and the move played then. Beyond the horizon the last
  /// move is held and the rollout continues.
  std::uint32_t Predict(double t, State* x, Control* u) {
    if (!valid_ || !has_plan_ || !std::isfinite(t)) {
      for (int c = 0; c < kControls; ++c) (*u)[c] = fallback_[c];
      x->fill(std::numeric_limits<double>::quiet_NaN());
      return kStatusNoPlan | (valid_ ? 0u : static_cast<std::uint32_t>(kStatusFallback));
    }
    std::uint32_t status = kStatusOk;
    double elapsed = t - t_o_;
    if (elapsed < 0.0) {
      elapsed = 0.0;
      status |= kStatusTimeReversed;
    }
    const double window = network_.window();
    // A tick that lands on a window boundary up to rounding belongs to the later window.
    // Counted in double: beyond the rollout limit (also where the int would overflow) the
    // chain is not extended, so a call never costs more than that many network evaluations.
    const double windows = std::floor(elapsed / window + 1e-9);
    if (!(windows < kPincMaxRolloutWindows)) {
      *u = MoveAt(Moves - 1);
      x->fill(std::numeric_limits<double>::quiet_NaN());
      return status | kStatusBeyondHorizon;
    }
    int k = static_cast<int>(windows);
    if (k >= Moves) status |= kStatusBeyondHorizon;
    ExtendChain(k);
    const double tau = std::max(0.0, elapsed - k * window);
    const Control move = MoveAt(k);
    *x = network_.State(model_.params.data(), tau, chain_[k], move);
    *u = move;
    if (!AllFinite(*u)) {  // cannot happen for a finite plan; never reaches the actuator
      for (int c = 0; c < kControls; ++c) (*u)[c] = fallback_[c];
      status |= kStatusFallback;
    }
    return status;
  }

  /// The plan under way: moves u_0..u_{Moves−1} (controls interleaved), origin and its time.
  const std::array<double, Moves * kControls>& moves() const { return moves_; }
  const State& plan_origin() const { return x_o_; }
  double plan_time() const { return t_o_; }
  bool has_plan() const { return has_plan_; }

  /// The MPC objective ½ Σ r² (running cost by quadrature + terminal penalty) of `moves` from
  /// `x_o` towards `x_r`; used by tests to check optimality.
  double Objective(const State& x_o, const Reference& x_r,
                   const std::array<double, Moves * kControls>& moves) const {
    const RolloutResiduals f{this, x_o, x_r};
    std::array<double, kResiduals> r;
    f(moves.data(), r.data());
    double sum = 0.0;
    for (double v : r) sum += v * v;
    return 0.5 * sum;
  }
  /// x̂[referenced](Moves T_s) − x_r of `moves` from `x_o`: the terminal error.
  std::array<double, kReferenced> TerminalError(
      const State& x_o, const Reference& x_r,
      const std::array<double, Moves * kControls>& moves) const {
    State x = x_o;
    for (int k = 0; k < Moves; ++k) {
      Control u;
      for (int c = 0; c < kControls; ++c) u[c] = moves[k * kControls + c];
      x = network_.State(model_.params.data(), network_.window(), x, u);
    }
    std::array<double, kReferenced> e;
    for (int j = 0; j < kReferenced; ++j) e[j] = x[cost_.referenced[j]] - x_r[j];
    return e;
  }
  const std::array<double, kControls>& u_min() const { return u_min_; }
  const std::array<double, kControls>& u_max() const { return u_max_; }

  PincSolveStats SolveStats() const {
    PincSolveStats s;
    s.solves = static_cast<int>(solve_seconds_.size());
    s.failures = failures_;
    if (s.solves == 0) return s;
    std::vector<double> sorted = solve_seconds_;
    std::sort(sorted.begin(), sorted.end());
    const std::size_t n = sorted.size();
    s.median_seconds = n % 2 ? sorted[n / 2] : 0.5 * (sorted[n / 2 - 1] + sorted[n / 2]);
    s.max_seconds = sorted.back();
    s.mean_iterations = static_cast<double>(total_iterations_) / s.solves;
    return s;
  }

 private:
  static constexpr int kVariables = Moves * kControls;
  /// Per node: N state terms, R error terms, M control terms; then R terminal terms.
  static constexpr int kTermsPerNode = kStates + kReferenced + kControls;
  static constexpr int kResiduals = Moves * kNodes * kTermsPerNode + kReferenced;
  using Jet = ceres::Jet<double, kVariables>;

  /// Gauss–Legendre nodes and weights on [0, 1].
  static constexpr std::array<double, kNodes> kNodeTimes{
      0.5 - 0.5 * 0.8611363115940526, 0.5 - 0.5 * 0.3399810435848563,
      0.5 + 0.5 * 0.3399810435848563, 0.5 + 0.5 * 0.8611363115940526};
  static constexpr std::array<double, kNodes> kNodeWeights{
      0.5 * 0.3478548451374538, 0.5 * 0.6521451548625461, 0.5 * 0.6521451548625461,
      0.5 * 0.3478548451374538};

  /// The least-squares residuals of the objective as a function of the moves.
  struct RolloutResiduals {
    const PincMpc* mpc;
    State x_o;
    Reference x_r;

    template <class T>
    bool operator()(const T* moves, T* residuals) const {
      const Network& net = mpc->network_;
      const Cost& cost = mpc->cost_;
      const T* params = Params(T());
      const double window = net.window();
      std::array<T, kStates> x;
      for (int i = 0; i < kStates; ++i) x[i] = T(x_o[i]);
      int r = 0;
      const std::array<double, kControls> origin = cost.ControlOrigin(x_r);
      for (int k = 0; k < Moves; ++k) {
        std::array<T, kControls> u;
        for (int c = 0; c < kControls; ++c) u[c] = moves[k * kControls + c];
        for (int q = 0; q < kNodes; ++q) {
          const std::array<T, kStates> xq = net.State(params, T(window * kNodeTimes[q]), x, u);
          const double base = window * kNodeWeights[q];
          for (int i = 0; i < kStates; ++i)
            residuals[r++] = std::sqrt(base * cost.state_weight[i]) * xq[i];
          for (int j = 0; j < kReferenced; ++j)
            residuals[r++] = std::sqrt(base * cost.error_weight[j]) *
                             (xq[cost.referenced[j]] - T(x_r[j]));
          for (int c = 0; c < kControls; ++c)
            residuals[r++] = std::sqrt(base * cost.control_weight[c]) * (u[c] - T(origin[c]));
        }
        x = net.State(params, T(window), x, u);
      }
      const double terminal = std::sqrt(mpc->options_.terminal_weight);
      for (int j = 0; j < kReferenced; ++j)
        residuals[r++] = terminal * (x[cost.referenced[j]] - T(x_r[j]));
      return true;
    }
    const double* Params(double) const { return mpc->model_.params.data(); }
    const Jet* Params(Jet) const { return mpc->jet_params_.data(); }
  };

  static const PincModel& DummyModel() {
    static const PincModel dummy = [] {
      PincModel m;
      m.domain.state.assign(kStates, PincInterval{});
      m.domain.control.assign(kControls, PincInterval{});
      m.network = {2, 1, 0};
      return m;
    }();
    return dummy;
  }

  bool CheckOptions(std::string* error) const {
    auto size_ok = [](const std::vector<double>& v) {
      return v.empty() || static_cast<int>(v.size()) == kControls;
    };
    if (!size_ok(options_.u_min) || !size_ok(options_.u_max) || !size_ok(options_.fallback)) {
      *error = "PincMpcOptions: u_min, u_max and fallback need one value per control or none";
      return false;
    }
    if (!(options_.terminal_weight >= 0.0) || options_.max_iterations < 1) {
      *error = "PincMpcOptions: terminal_weight must be >= 0 and max_iterations >= 1";
      return false;
    }
    return true;
  }

  Control MoveAt(int k) const {
    const int j = std::min(k, Moves - 1);
    Control u;
    for (int c = 0; c < kControls; ++c) u[c] = moves_[j * kControls + c];
    return u;
  }

  /// chain_[k] = predicted start state of window k (chain_[0] = x_o); beyond the horizon the
  /// last move is held.
  void ExtendChain(int k) {
    while (static_cast<int>(chain_.size()) <= k) {
      const int j = static_cast<int>(chain_.size()) - 1;
      chain_.push_back(network_.State(model_.params.data(), network_.window(), chain_[j], MoveAt(j)));
    }
  }

  /// Solves from (pending_origin_, pending_time_); on success the plan starts there, on failure
  /// the previous plan continues (kStatusFallback).
  std::uint32_t Solve() {
    std::array<double, kVariables> u = moves_;
    if (has_plan_) {  // warm start: the previous moves shifted to the new origin's window
      // Clamped in double before the conversion (the gap may be any number of windows).
      const int shift = static_cast<int>(std::clamp(
          std::floor((pending_time_ - t_o_) / network_.window() + 1e-9), 0.0, double(Moves)));
      for (int k = 0; k < Moves; ++k)
        for (int c = 0; c < kControls; ++c)
          u[k * kControls + c] = moves_[std::min(k + shift, Moves - 1) * kControls + c];
    }
    for (int k = 0; k < Moves; ++k)
      for (int c = 0; c < kControls; ++c) {
        double& v = u[k * kControls + c];
        if (!std::isfinite(v)) v = 0.0;
        v = std::clamp(v, u_min_[c], u_max_[c]);
      }

    const auto start = std::chrono::steady_clock::now();
    ceres::Problem::Options problem_options;
    ceres::Problem problem(problem_options);
    problem.AddResidualBlock(
        new ceres::AutoDiffCostFunction<RolloutResiduals, kResiduals, kVariables>(
            new RolloutResiduals{this, pending_origin_, x_r_}),
        nullptr, u.data());
    for (int k = 0; k < Moves; ++k)
      for (int c = 0; c < kControls; ++c) {
        if (std::isfinite(u_min_[c])) problem.SetParameterLowerBound(u.data(), k * kControls + c, u_min_[c]);
        if (std::isfinite(u_max_[c])) problem.SetParameterUpperBound(u.data(), k * kControls + c, u_max_[c]);
      }
    ceres::Solver::Options options;
    options.minimizer_type = ceres::TRUST_REGION;
    options.trust_region_strategy_type = ceres::LEVENBERG_MARQUARDT;
    options.linear_solver_type = ceres::DENSE_QR;
    options.max_num_iterations = options_.max_iterations;
    options.function_tolerance = 1e-12;
    options.gradient_tolerance = 1e-12;
    options.parameter_tolerance = 1e-10;
    options.num_threads = options_.num_threads;
    options.logging_type = ceres::SILENT;
    ceres::Solver::Summary summary;
    ceres::Solve(options, &problem, &summary);
    solve_seconds_.push_back(
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
    total_iterations_ += static_cast<long>(summary.iterations.size());

    bool ok = summary.IsSolutionUsable() && std::isfinite(summary.final_cost) && AllFinite(u);
    if (ok) {  // the plan's own rollout must be finite too
      State x = pending_origin_;
      for (int k = 0; k < Moves && ok; ++k) {
        Control m;
        for (int c = 0; c < kControls; ++c) m[c] = u[k * kControls + c];
        x = network_.State(model_.params.data(), network_.window(), x, m);
        ok = AllFinite(x);
      }
    }
    if (!ok) {
      ++failures_;
      return kStatusFallback | (has_plan_ ? 0u : static_cast<std::uint32_t>(kStatusNoPlan));
    }
    moves_ = u;
    x_o_ = pending_origin_;
    t_o_ = pending_time_;
    chain_.assign(1, x_o_);
    has_plan_ = true;
    return kStatusOk;
  }

  PincModel model_;
  Cost cost_;
  PincMpcOptions options_;
  std::string error_;
  bool valid_;
  Network network_;
  std::vector<Jet> jet_params_;
  std::array<double, kControls> u_min_{}, u_max_{}, fallback_{};
  std::array<double, kVariables> moves_{};
  State x_o_{}, pending_origin_{};
  Reference x_r_{};
  double t_o_ = 0.0, pending_time_ = 0.0;
  std::vector<State> chain_;
  bool has_observation_ = false, has_reference_ = false, has_plan_ = false;
  std::vector<double> solve_seconds_;
  long total_iterations_ = 0;
  int failures_ = 0;
};

}  // namespace hion::baselines

#endif  // HION_BASELINES_PINC_H_
