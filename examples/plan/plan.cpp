// hion-plan: loads a trained T-mano controller and prints the plan it predicts from one
// observation: state, velocity, acceleration, control and co-state over the horizon, with the
// residual of the plant's own ODE along the plan (zero by construction of T-mano).
//
//   hion-plan [WEIGHTS.json] [--x0 Q] [--v0 V] [--ref R] [--steps N]
//
// Default weights: weights/vdp-compare.json next to the source tree.
#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include "hion/ocp/direct_transcription.h"
#include "hion/model/formats.h"
#include "hion/model/setup.h"

namespace {

struct Options {
  std::string weights = HION_DEFAULT_WEIGHTS;
  double x0 = 1.0, v0 = 0.0, ref = -0.5;
  int steps = 10;
};

bool ParseDouble(const char* text, double* out) {
  char* end = nullptr;
  *out = std::strtod(text, &end);
  return end != text && *end == '\0' && std::isfinite(*out);
}

int Usage(const char* message) {
  std::fprintf(stderr,
               "hion-plan: %s\nusage: hion-plan [WEIGHTS.json] [--x0 Q] [--v0 V] [--ref R] "
               "[--steps N]\n",
               message);
  return 2;
}

template <class Setup>
int PrintPlan(const Setup& setup, const hion::model::WeightsFile& w, const Options& opt) {
  const auto& model = *setup.model;
  const std::vector<double> params = hion::model::FlatParams(w);
  const double horizon = w.problem.horizon;
  std::printf("# %s: T-mano plan for %s, horizon %g, %d parameters\n", opt.weights.c_str(),
              w.problem.system.c_str(), horizon, model.num_params());
  std::printf("# observed x_o = (%g, %g), reference x_r = %g\n", opt.x0, opt.v0, opt.ref);
  std::printf("%8s %12s %12s %12s %12s %12s %12s %10s\n", "t_hat", "x", "x'", "x''", "u",
              "lambda0", "lambda1", "ode_resid");
  const std::array<double, 2> x_o{opt.x0, opt.v0};
  const std::array<double, 1> x_r{opt.ref};
  for (int s = 0; s <= opt.steps; ++s) {
    const double t = horizon * s / opt.steps;
    const auto p = model.template Evaluate<2>(params.data(), t, x_o, x_r);
    const auto x = p.State();
    const auto u = p.Control();
    const auto lambda = p.Costate();
    const double acceleration = p.primitive[0].derivative(2);
    const double residual = acceleration - model.system().Dynamics(t, x, u)[1];
    std::printf("%8.3f %12.6f %12.6f %12.6f %12.6f %12.6f %12.6f %10.2e\n", t, x[0], x[1],
                acceleration, u[0], lambda[0], lambda[1], residual);
  }
  // The plan's open-loop cost (Simpson) against the direct-transcription optimum.
  const int n = 4000;
  double sum = 0.0;
  for (int i = 0; i <= n; ++i) {
    const double t = horizon * i / n;
    const auto p = model.template Evaluate<2, false>(params.data(), t, x_o, x_r);
    sum += (i == 0 || i == n ? 1.0 : (i % 2 ? 4.0 : 2.0)) * setup.cost(t, p.State(), x_r, p.Control());
  }
  const double j_plan = sum * horizon / (3.0 * n);
  using System = std::decay_t<decltype(model.system())>;
  hion::ocp::TranscriptionOptions dt;
  dt.intervals = 400;
  const auto optimum =
      hion::ocp::DirectTranscription<System, typename Setup::Cost>(model.system(), setup.cost, dt)
          .Solve(x_o, x_r, horizon);
  if (optimum.converged)
    std::printf("# open-loop cost of the plan J_h = %.6g; direct-transcription optimum (N = 400) "
                "J* = %.6g; J_h / J* = %.4f\n", j_plan, optimum.cost, j_plan / optimum.cost);
  else
    std::printf("# open-loop cost of the plan J_h = %.6g (optimum not found: %s)\n", j_plan,
                optimum.message.c_str());
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  Options opt;
  bool weights_given = false;
  for (int i = 1; i < argc; ++i) {
    const char* flag = argv[i];
    if (flag[0] != '-') {
      if (weights_given) return Usage("more than one weights file given");
      opt.weights = flag;
      weights_given = true;
      continue;
    }
    if (i + 1 >= argc) return Usage("every option takes a value");
    double number = 0.0;
    if (!ParseDouble(argv[++i], &number)) return Usage("option values must be finite numbers");
    if (!std::strcmp(flag, "--x0")) opt.x0 = number;
    else if (!std::strcmp(flag, "--v0")) opt.v0 = number;
    else if (!std::strcmp(flag, "--ref")) opt.ref = number;
    else if (!std::strcmp(flag, "--steps") && number >= 1 && number <= 1e6) opt.steps = static_cast<int>(number);
    else return Usage("unknown option or value out of range");
  }
  hion::model::WeightsFile w;
  std::string error;
  if (!hion::model::LoadWeightsFile(opt.weights, &w, &error)) {
    std::fprintf(stderr, "hion-plan: error: %s\n", error.c_str());
    return 1;
  }
  if (w.problem.sampling.observed.size() != 2) {
    std::fprintf(stderr, "hion-plan: error: only second-order systems with two states are printed\n");
    return 1;
  }
  int status = 1;
  const bool ok = hion::model::WithSetup(w.problem, w.state_network, w.costate_network, &error,
                                         [&](const auto& setup) {
                                           status = PrintPlan(setup, w, opt);
                                           return true;
                                         });
  if (!ok) {
    std::fprintf(stderr, "hion-plan: error: %s\n", error.c_str());
    return 1;
  }
  return status;
}
