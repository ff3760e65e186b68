// Hion baselines — PINC training and held-out evaluation.
//
// The schedule of Ceres solves is the trainer's (hion/train/schedule.h): stages of rounds, fresh
// collocation points each round from a seed derived from (config seed, stage, round), L-BFGS or
// Levenberg–Marquardt (dense normal Cholesky) with zero tolerances, the LM radius carried across
// rounds. The points are split into exactly two residual blocks so that the cost Ceres sums does
// not depend on its thread schedule (docs/training.md, "Determinism").
#include <algorithm>
#include <chrono>
#include <cmath>
#include <memory>
#include <string>
#include <utility>

#include <ceres/ceres.h>

#include "hion/baselines/pinc.h"
#include "hion/initialization.h"
#include "hion/rk4.h"
#include "hion/train/collocation.h"
#include "hion/train/schedule.h"
#include "hion/model/formats.h"
#include "hion/model/resources.h"
#include "hion/model/systems.h"

namespace hion::baselines {
namespace {

using Clock = std::chrono::steady_clock;

double SecondsSince(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}


/// The held-out samples' seed: not a seed any training round uses (those are mixed), < 2^63.
std::uint64_t HeldOutSeed(std::uint64_t seed) { return (seed ^ 0x5eed) & 0x7fffffffffffffffULL; }

template <int N, int M>
std::vector<PincSample<N, M>> DrawSamples(const PincDomain& domain, double window, int count,
                                          std::uint64_t seed) {
  model::Sampler sampler(seed);
  std::vector<PincSample<N, M>> samples(static_cast<std::size_t>(count));
  for (auto& s : samples) {
    s.t = sampler.Uniform(0.0, window);
    for (int i = 0; i < N; ++i) s.x[i] = sampler.Uniform(domain.state[i].lo, domain.state[i].hi);
    for (int j = 0; j < M; ++j)
      s.u[j] = sampler.Uniform(domain.control[j].lo, domain.control[j].hi);
  }
  return samples;
}

PincModel ModelOf(const PincTrainingConfig& c) {
  PincModel m;
  m.system = c.system;
  m.constants = c.constants;
  m.window = c.window;
  m.domain = c.domain;
  m.network = c.network;
  return m;
}

/// RMS of the scaled physics residual of `params` on `samples`.
template <class System, int N, int M>
bool ResidualRms(const System& system, const PincNetwork<N, M>& network,
                 const std::vector<PincSample<N, M>>& samples, const std::vector<double>& params,
                 double* rms, std::string* error) {
  const PincPhysicsCost<System> cost(&system, &network, 1.0, samples);
  std::vector<double> r(static_cast<std::size_t>(cost.num_residuals()));
  const double* blocks[1] = {params.data()};
  if (!cost.Evaluate(blocks, r.data(), nullptr)) {
    *error = "non-finite residual after training";
    return false;
  }
  double sum = 0.0;
  for (double v : r) sum += v * v;
  *rms = r.empty() ? 0.0 : std::sqrt(sum / static_cast<double>(r.size()));
  return true;
}

/// The PINC trainer's part of a schedule run (hion/train/schedule.h): physics residual blocks on
/// each round's samples, no checkpoints, a progress line at most every 10 s and after every round.
template <class System>
bool TrainSystem(const System& system, const PincTrainingConfig& config,
                 const std::function<void(const PincProgress&)>& on_progress,
                 PincModel* model, int* total_iterations, double* residual_rms,
                 std::string* error) {
  constexpr int N = System::kStates, M = System::kControls;
  const PincNetwork<N, M> network(*model);
  // Before any allocation for it: the weights must fit the readers' cap, and each stage's dense
  // Jacobian (N residuals a point) and, for LM, its normal matrix the memory there is.
  const double params = network.num_params();
  if (!model::CheckWeightsFileSize(params, "network", error)) return false;
  if (!train::CheckScheduleMemory(config.schedule, N, params, sizeof(PincSample<N, M>), error))
    return false;
  train::TrainingState state;  // Ceres' default initial trust-region radius, 1e4
  state.params.assign(static_cast<std::size_t>(network.num_params()), 0.0);
  InitializeUniform(network.net(), model::SplitMix64(config.seed), state.params.data());
  std::vector<PincSample<N, M>> samples;  // the running round's
  auto last_report = Clock::now();

  train::ScheduleHooks hooks;
  hooks.add_round = [&](int stage, int round, double* params, ceres::Problem* problem) {
    const model::StageSpec& spec = config.schedule[stage];
    samples = DrawSamples<N, M>(config.domain, config.window, spec.points,
                                train::RoundSeed(config.seed, stage, round));
    // ½ Σ r² = ½ mean over samples and states of the squared scaled residual.
    const double scale = 1.0 / std::sqrt(static_cast<double>(spec.points) * N);
    const std::size_t half = samples.size() / 2;
    for (int shard = 0; shard < 2; ++shard) {
      std::vector<PincSample<N, M>> part(samples.begin() + (shard == 0 ? 0 : half),
                                         shard == 0 ? samples.begin() + half : samples.end());
      if (part.empty()) continue;
      problem->AddResidualBlock(new PincPhysicsCost<System>(&system, &network, scale, std::move(part)),
                                nullptr, params);
    }
    last_report = Clock::now();
  };
  const auto progress = [&](const train::ScheduleIteration& it, bool round_done) {
    PincProgress p;
    static_cast<train::ScheduleProgress&>(p) = train::ProgressOf(it, config.schedule);
    p.round_done = round_done;
    on_progress(p);
  };
  if (on_progress) {
    hooks.on_iteration = [&](const train::ScheduleIteration& it) {
      if (SecondsSince(last_report) < 10.0) return;
      last_report = Clock::now();
      progress(it, false);
    };
    hooks.on_round_done = [&](const train::ScheduleIteration& end, const train::TrainingState&) {
      progress(end, true);
    };
  }
  train::ScheduleDivergence diverged;
  if (!train::RunSchedule(config.schedule, config.threads, hooks, &state, &diverged)) {
    *error = train::DescribeDivergence(diverged, config.schedule);
    return false;
  }
  model->params = std::move(state.params);
  *total_iterations = state.iterations;
  return ResidualRms(system, network, samples, model->params, residual_rms, error);
}

/// RK4 of the system's ODE over one window with a held move.
template <class System>
StateVector<double, System::kStates> IntegrateWindow(const System& system,
                                                     StateVector<double, System::kStates> x,
                                                     const ControlVector<double, System::kControls>& u,
                                                     double window, int steps) {
  const double h = window / steps;
  for (int s = 0; s < steps; ++s) x = Rk4Step(system, u, s * h, h, x);
  return x;
}

template <class System>
void EvaluateSystem(const System& system, const PincModel& model, int samples, std::uint64_t seed,
                    int windows, PincAccuracy* a) {
  constexpr int N = System::kStates, M = System::kControls;
  const PincNetwork<N, M> network(model);
  model::Sampler sampler(seed);
  std::vector<double> sq1(N, 0.0), sq5(N, 0.0);
  a->samples = samples;
  a->seed = seed;
  a->windows = windows;
  a->window_max.assign(N, 0.0);
  a->rollout_max.assign(N, 0.0);
  auto draw_state = [&] {
    std::array<double, N> x;
    for (int i = 0; i < N; ++i)
      x[i] = sampler.Uniform(model.domain.state[i].lo, model.domain.state[i].hi);
    return x;
  };
  auto draw_move = [&] {
    std::array<double, M> u;
    for (int j = 0; j < M; ++j)
      u[j] = sampler.Uniform(model.domain.control[j].lo, model.domain.control[j].hi);
    return u;
  };
  auto in_box = [&](const std::array<double, N>& x) {
    for (int i = 0; i < N; ++i)
      if (!(x[i] >= model.domain.state[i].lo && x[i] <= model.domain.state[i].hi)) return false;
    return true;
  };
  for (int s = 0; s < samples; ++s) {  // one window
    const std::array<double, N> x = draw_state();
    const std::array<double, M> u = draw_move();
    const auto x_net = network.State(model.params.data(), model.window, x, u);
    const auto x_ode = IntegrateWindow(system, x, u, model.window, 200);
    for (int i = 0; i < N; ++i) {
      const double e = std::abs(x_net[i] - x_ode[i]);
      sq1[i] += e * e;
      a->window_max[i] = std::max(a->window_max[i], e);
    }
  }
  for (int s = 0; s < samples; ++s) {  // chained rollouts that stay in the box
    std::array<double, N> x_net, x_ode;
    for (int attempt = 0; attempt < 1000; ++attempt) {
      x_net = x_ode = draw_state();
      bool stayed = true;
      for (int w = 0; w < windows && stayed; ++w) {
        const std::array<double, M> u = draw_move();
        x_net = network.State(model.params.data(), model.window, x_net, u);
        x_ode = IntegrateWindow(system, x_ode, u, model.window, 200);
        stayed = w + 1 == windows || in_box(x_ode);
      }
      if (stayed) break;
    }
    for (int i = 0; i < N; ++i) {
      const double e = std::abs(x_net[i] - x_ode[i]);
      sq5[i] += std::isfinite(e) ? e * e : std::numeric_limits<double>::infinity();
      a->rollout_max[i] = std::max(a->rollout_max[i], std::isfinite(e) ? e : 1e300);
    }
  }
  a->window_rms.resize(N);
  a->rollout_rms.resize(N);
  for (int i = 0; i < N; ++i) {
    a->window_rms[i] = std::sqrt(sq1[i] / std::max(1, samples));
    a->rollout_rms[i] = std::min(1e300, std::sqrt(sq5[i] / std::max(1, samples)));
  }
}

}  // namespace

bool CheckPincModel(const PincModel& model, int states, int controls, std::string* error) {
  auto fail = [&](const std::string& m) {
    if (error) *error = "PINC model: " + m;
    return false;
  };
  if (static_cast<int>(model.domain.state.size()) != states ||
      static_cast<int>(model.domain.control.size()) != controls)
    return fail("the box has " + std::to_string(model.domain.state.size()) + " states and " +
                std::to_string(model.domain.control.size()) + " controls; the system has " +
                std::to_string(states) + " and " + std::to_string(controls));
  bool system_matches = false;
  const bool known = model::DispatchSystem(model.system, [&](auto system) {
    system_matches = decltype(system)::kStates == states && decltype(system)::kControls == controls;
  });
  if (!known) return fail("unknown system '" + model.system + "'");
  if (!system_matches) return fail("system '" + model.system + "' has other sizes");
  if (!(model.window >= kPincMinWindow && model.window <= kPincMaxWindow))
    return fail("window must be in [2e-4, 2e3] s");
  for (const auto* v : {&model.domain.state, &model.domain.control})
    for (const auto& r : *v)
      if (!(r.lo < r.hi) || !std::isfinite(r.lo) || !std::isfinite(r.hi))
        return fail("every box interval needs finite lo < hi");
  const auto& n = model.network;
  if (n.width < 2 || n.depth < 1 || n.blocks < 0) return fail("bad network architecture");
  const long long w = n.width, e = w / 2, in = 1 + states + controls;
  const long long count = (in * w + w) + static_cast<long long>(n.blocks) * n.depth * (w * w + w) +
                          (w * e + e) + (e * states + states);
  if (static_cast<long long>(model.params.size()) != count)
    return fail("expected " + std::to_string(count) + " parameters, found " +
                std::to_string(model.params.size()));
  for (double p : model.params)
    if (!std::isfinite(p)) return fail("non-finite parameter");
  return true;
}

bool TrainPinc(const PincTrainingConfig& config,
               const std::function<void(const PincProgress&)>& on_progress, int held_out_samples,
               PincWeightsFile* out, std::string* error) {
  std::string why;
  if (config.schedule.empty()) {
    if (error) *error = "schedule: no stages to run";
    return false;
  }
  PincWeightsFile w;
  w.model = ModelOf(config);
  bool ok = false;
  const bool known = model::DispatchSystem(config.system, [&](auto system) {
    using System = decltype(system);
    model::ApplyConstants(config.constants, &system);
    if (static_cast<int>(config.domain.state.size()) != System::kStates ||
        static_cast<int>(config.domain.control.size()) != System::kControls) {
      why = "domain: sizes do not match system '" + config.system + "'";
      return;
    }
    if (!TrainSystem(system, config, on_progress, &w.model, &w.provenance.iterations,
                     &w.provenance.residual_rms, &why))
      return;
    EvaluateSystem(system, w.model, held_out_samples, HeldOutSeed(config.seed), 5,
                   &w.provenance.held_out);
    ok = true;
  });
  if (!known) why = "system: unknown system '" + config.system + "'";
  if (!ok) {
    if (error) *error = why;
    return false;
  }
  w.provenance.config = config;
  *out = std::move(w);
  return true;
}

bool InitialPincParams(const PincTrainingConfig& config, std::vector<double>* params,
                       std::string* error) {
  PincModel model = ModelOf(config);
  const bool known = model::DispatchSystem(config.system, [&](auto system) {
    using System = decltype(system);
    constexpr int N = System::kStates, M = System::kControls;
    if (static_cast<int>(model.domain.state.size()) != N ||
        static_cast<int>(model.domain.control.size()) != M)
      return;
    const PincNetwork<N, M> network(model);
    params->assign(static_cast<std::size_t>(network.num_params()), 0.0);
    InitializeUniform(network.net(), model::SplitMix64(config.seed), params->data());
  });
  if (!known || params->empty()) {
    if (error) *error = "config does not describe a known system with matching sizes";
    return false;
  }
  return true;
}

bool EvaluatePinc(const PincModel& model, int samples, std::uint64_t seed, int windows,
                  PincAccuracy* accuracy, std::string* error) {
  bool ok = false;
  const bool known = model::DispatchSystem(model.system, [&](auto system) {
    using System = decltype(system);
    if (!CheckPincModel(model, System::kStates, System::kControls, error)) return;
    model::ApplyConstants(model.constants, &system);
    EvaluateSystem(system, model, samples, seed, windows, accuracy);
    ok = true;
  });
  if (!known && error) *error = "unknown system '" + model.system + "'";
  return ok;
}

}  // namespace hion::baselines
