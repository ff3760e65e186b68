// Hion trainer — fitting T-mano weights so that the PMP conditions hold (paper Algorithm 1).
//
// A schedule of Ceres solves (TrainingConfig::schedule, run by RunSchedule, schedule.h): each
// stage runs `rounds` solves of `iterations` iterations, L-BFGS (line search) or
// Levenberg–Marquardt with a dense normal Cholesky solver, on fresh collocation points drawn
// before every round. Tolerances are zero (no early stop); LM's trust-region radius is carried
// from one round to the next, since Ceres resets it at every Solve().
//
// Determinism: every round's points come from a seed derived from (config seed, stage, round);
// the residuals are split into exactly two residual blocks (see pmp_cost.h), so the cost Ceres
// sums is the same bit for bit on one or two threads; checkpoints are taken between rounds and
// hold all the state a round starts from, so a resumed run continues exactly as an uninterrupted
// one.
#ifndef HION_TRAIN_TRAINER_H_
#define HION_TRAIN_TRAINER_H_

#include <functional>
#include <string>
#include <vector>

#include "hion/model/spec.h"

namespace hion::train {

/// Everything a round of training starts from.
struct TrainingState {
  std::vector<double> params;        ///< both generators, state generator first
  int stage = 0;                     ///< next stage to run
  int round = 0;                     ///< next round within it
  double trust_region_radius = 1e4;  ///< LM radius carried across rounds
  int iterations = 0;                ///< Ceres iterations so far
  double seconds = 0.0;              ///< wall time so far (reported, never written to weights)
};

/// Where a schedule run (schedule.h) is, as both trainers report it (hion-train's and PINC's).
struct ScheduleProgress {
  int stage = 0, stages = 0, round = 0, rounds = 0, iteration = 0;  ///< stage, round: 0-based
  double cost = 0.0;     ///< Ceres cost ½ Σ r² (for hion-train half the paper's weighted loss)
  double elapsed = 0.0;  ///< seconds
  double eta = 0.0;      ///< seconds, from the iterations still scheduled; −1: unknown yet
};

/// What the trainer reports while it runs.
struct TrainingProgress : ScheduleProgress {
  model::ResidualReport groups;  ///< RMS per residual group (unscaled), when computed
  bool has_groups = false;
};

/// What one solve of a schedule did (Ceres' or the trainer's own Levenberg–Marquardt).
struct SolveReport {
  double initial_cost = 0.0, final_cost = 0.0;
  int iterations = 0;                ///< iterations (for LM: trial steps, accepted or not)
  int accepted = 0;                  ///< LM: trial steps taken (Ceres: successful steps)
  double radius = 0.0;               ///< LM: the trust-region radius at the end
  double jacobian_seconds = 0.0;     ///< residual and Jacobian evaluation
  double linear_solver_seconds = 0.0;  ///< LM: forming and factoring the normal matrix, solves
  double total_seconds = 0.0;
  std::string message;               ///< why the solver stopped
  std::string text;                  ///< the solver's own report (Ceres' FullReport())
};

/// The held-out check after a round: the weights so far on held-out (x_o, x_r) of the problem's
/// own distribution (EvaluateWeights without the oracle: the same samples as hion-evaluate's
/// default seed, a coarser cost quadrature).
struct RoundCheck {
  int stage = 0, stages = 0, round = 0, rounds = 0;  ///< the round just done, 0-based
  double elapsed = 0.0, eta = 0.0;                   ///< seconds
  const std::vector<double>* params = nullptr;       ///< the weights after the round
  int iterations = 0;                                ///< iterations so far
  int samples = 0;
  double terminal_error_median = 0.0, terminal_error_p95 = 0.0;
  /// Median J_h / J_lim; NaN where the problem has no closed-form limit
  double limit_ratio_median = 0.0;
  double check_seconds = 0.0;                        ///< what the check itself took
};

/// Callbacks of a training run; all optional.
struct TrainingObserver {
  std::function<void(const TrainingProgress&)> on_progress;
  /// Called between rounds, at most every checkpoint_seconds, and after the last round.
  std::function<void(const TrainingState&)> on_checkpoint;
  double progress_seconds = 2.0;  ///< at most this often, on_progress gets residual groups
  /// Called after each solve with its report.
  std::function<void(const SolveReport&)> on_solve;
  /// Called after every round with its held-out check on held_out_samples samples (none: 0).
  std::function<void(const RoundCheck&)> on_round;
  int held_out_samples = 64;
};

/// Number of parameters of the state and co-state generators a config describes.
bool CountParams(const model::ProblemSpec& problem, const model::NetworkSpec& state_network,
                 const model::NetworkSpec& costate_network, int* state_params, int* costate_params,
                 std::string* error);

/// Fails, naming the stage, when a stage of the schedule would need more memory than the machine
/// has (dense Jacobian, and LM's dense normal matrix: parameters^2 doubles). Train() checks it;
/// a tool can check before allocating the initial weights.
bool CheckTrainingMemory(const model::TrainingConfig& config, std::string* error);

/// Fresh initial weights for a config (deterministic in config.seed).
bool InitialParams(const model::TrainingConfig& config, std::vector<double>* params, std::string* error);

/// The weights file of `params` under `config`, as Train() writes it (its provenance without
/// the residual report). Fails when `params` does not fit the config's architecture.
bool MakeWeightsFile(const model::TrainingConfig& config, const std::vector<double>& params,
                     const std::string& parent, int iterations, model::WeightsFile* out,
                     std::string* error);

/// Runs the schedule from `state` (fresh: InitialParams, or weights to fine-tune, stage 0) and
/// fills `out`. Fails with a message, leaving `out` untouched, on divergence (non-finite cost
/// or weights) or a Ceres failure.
bool Train(const model::TrainingConfig& config, TrainingState state, const std::string& parent,
           const TrainingObserver& observer, model::WeightsFile* out, std::string* error);

/// RMS of each residual group of `weights` on `points` fresh collocation points drawn with
/// `seed` (the held-out check).
bool EvaluateResiduals(const model::WeightsFile& weights, const model::ResidualWeights& residual_weights,
                       int points, std::uint64_t seed, model::ResidualReport* report,
                       std::string* error);

}  // namespace hion::train

#endif  // HION_TRAIN_TRAINER_H_
