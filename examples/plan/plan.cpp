// hion-plan: evaluates a T-mano controller for the Van der Pol oscillator and prints the plan
// it predicts from one observation: state, velocity, acceleration, control, and co-state over
// the horizon, with the residual of the plant's ODE along the plan.
//
// Until trained weights ship (weights/), the model has deterministic random weights: the plan
// is not optimal, but it shows what the runtime computes and that the T-mano structure holds
// (the initial condition exactly, the ODE to rounding) whatever the weights.
//
//   hion-plan [--seed N] [--x0 Q] [--v0 V] [--ref R] [--horizon T] [--steps N]
#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <vector>

#include "hion/initialization.h"
#include "hion/systems/van_der_pol.h"
#include "hion/tmano.h"

namespace {

struct Options {
  unsigned long long seed = 1;
  double x0 = 1.0, v0 = 0.0, ref = -0.5, horizon = 2.5;
  int steps = 10;
};

bool ParseDouble(const char* text, double* out) {
  char* end = nullptr;
  *out = std::strtod(text, &end);
  return end != text && *end == '\0' && std::isfinite(*out);
}

int Usage(const char* message) {
  std::fprintf(stderr,
               "hion-plan: %s\nusage: hion-plan [--seed N] [--x0 Q] [--v0 V] [--ref R] "
               "[--horizon T] [--steps N]\n",
               message);
  return 2;
}

}  // namespace

int main(int argc, char** argv) {
  Options opt;
  for (int i = 1; i < argc; ++i) {
    const char* flag = argv[i];
    if (i + 1 >= argc) return Usage("every option takes a value");
    const char* value = argv[++i];
    double number = 0.0;
    if (!ParseDouble(value, &number)) return Usage("option values must be finite numbers");
    if (!std::strcmp(flag, "--seed")) opt.seed = static_cast<unsigned long long>(number);
    else if (!std::strcmp(flag, "--x0")) opt.x0 = number;
    else if (!std::strcmp(flag, "--v0")) opt.v0 = number;
    else if (!std::strcmp(flag, "--ref")) opt.ref = number;
    else if (!std::strcmp(flag, "--horizon") && number > 0) opt.horizon = number;
    else if (!std::strcmp(flag, "--steps") && number >= 1) opt.steps = static_cast<int>(number);
    else return Usage("unknown option or value out of range");
  }

  using Model = hion::TMano<hion::VanDerPol>;
  const hion::VanDerPol plant{};
  const Model model(plant, {0}, Model::StateGenerator(), Model::CostateGenerator());
  std::vector<double> params(static_cast<std::size_t>(model.num_params()));
  hion::InitializeUniform(model.state_generator(), opt.seed, params.data());
  hion::InitializeUniform(model.costate_generator(), opt.seed + 1,
                          params.data() + model.costate_offset());

  std::printf("# T-mano plan, Van der Pol (mu = %g), %d parameters, seed %llu (untrained)\n",
              plant.mu, model.num_params(), opt.seed);
  std::printf("# observed x_o = (%g, %g), reference x_r = %g, horizon %g\n", opt.x0, opt.v0,
              opt.ref, opt.horizon);
  std::printf("%8s %12s %12s %12s %12s %12s %12s %10s\n", "t_hat", "x", "x'", "x''", "u",
              "lambda0", "lambda1", "ode_resid");
  const std::array<double, 2> x_o{opt.x0, opt.v0};
  const std::array<double, 1> x_r{opt.ref};
  for (int s = 0; s <= opt.steps; ++s) {
    const double t = opt.horizon * s / opt.steps;
    const auto p = model.Evaluate<2>(params.data(), t, x_o, x_r);
    const auto x = p.State();
    const auto u = p.Control();
    const auto lambda = p.Costate();
    const double acceleration = p.primitive[0].derivative(2);
    // The plant's own dynamics along the plan: x'' - f_1(x, u) is zero by construction.
    const double residual = acceleration - plant.Dynamics(t, x, u)[1];
    std::printf("%8.3f %12.6f %12.6f %12.6f %12.6f %12.6f %12.6f %10.2e\n", t, x[0], x[1],
                acceleration, u[0], lambda[0], lambda[1], residual);
  }
  return 0;
}
