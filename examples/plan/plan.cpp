// hion-plan: loads a trained T-mano controller and prints the plan it predicts from one
// observation: state, velocity, acceleration, control and co-state over the horizon, with the
// residual of the plant's own ODE along the plan (zero by construction of T-mano).
//
//   hion-plan [WEIGHTS.json] [--x0 Q] [--v0 V] [--ref R] [--steps N]
//
// Default weights: weights/double-integrator.json of the source tree the executable was built
// from, recorded relative to it (no path is built in, no directory above it is searched).
// `hion-plan --help` lists the flags.
#include <array>
#include <cmath>
#include <cstdio>
#include <string>
#include <type_traits>
#include <vector>

#include "hion/cli/cli.h"
#include "hion/ocp/direct_transcription.h"
#include "hion/model/formats.h"
#include "hion/model/setup.h"
#include "hion/model/shipped_files.h"

namespace {

constexpr char kDefaultWeights[] = "weights/double-integrator.json";

// kDefaultWeights of the source tree this executable was built from (recorded relative to it),
// or "" if there is none; `*why` says why one that is there was not taken.
std::string DefaultWeights(std::string* why) {
  return hion::model::FindShippedFile(hion::model::RecordedLocationsOfThisExecutable(),
                                      kDefaultWeights, "", why);
}

struct Options {
  std::string default_refused;  // why the default weights were not taken, or ""
  std::string weights = DefaultWeights(&default_refused);
  double x0 = 1.0, v0 = 0.0, ref = -0.5;
  int steps = 10;
};

// What --help says besides the flags (its line breaks are kept).
constexpr char kDescription[] = R"(
State, velocity, acceleration, control and co-state over the horizon, with the residual of the
plant's own ODE along the plan (zero by construction of T-mano), and the plan's open-loop cost
against the direct-transcription optimum. Second-order systems with two states only. Without
arguments it prints the plan of the default weights.)";

hion::cli::Tool MakeTool(Options* opt) {
  hion::cli::ToolInfo info("hion-plan",
      "Prints the plan a trained T-mano controller predicts from one observation.",
      kDescription);
  info.examples = {"hion-plan", "hion-plan weights/vdp-compare.json --x0 1.5 --ref 0 --steps 20"};
  info.success = "the plan was printed";
  info.failure = "a bad weights file, or a system that is not printed";
  info.reads = {{"hion-weights", hion::model::kFormatVersion, ""}};
  info.missing_value_message = "{flag}: every option takes a value";
  hion::cli::Tool tool(info);
  const std::string bad_number = "{flag}: option values must be finite numbers; found '{value}'";
  using hion::cli::Value, hion::cli::FiniteNumber;
  char text[32];
  const auto shown = [&](double v) {
    std::snprintf(text, sizeof text, "%g", v);
    return std::string(text);
  };
  tool.Add(hion::cli::Positional("WEIGHTS.json", "the weights file", &opt->weights)
               .Default(opt->weights.empty()
                            ? std::string("none: no ") + kDefaultWeights +
                                  " in the source tree this executable was built from"
                            : opt->weights + " (" + kDefaultWeights +
                                  " of the source tree this executable was built from)")
               .TooMany("more than one weights file given"));
  tool.Add(Value("--x0", "Q", "the observed position q", FiniteNumber(&opt->x0, bad_number))
               .Default(shown(opt->x0)));
  tool.Add(Value("--v0", "V", "the observed velocity q'", FiniteNumber(&opt->v0, bad_number))
               .Default(shown(opt->v0)));
  tool.Add(Value("--ref", "R", "the reference x_r for q", FiniteNumber(&opt->ref, bad_number))
               .Default(shown(opt->ref)));
  tool.Add(Value("--steps", "N", "rows of the plan after the first, in [1, 1e6]",
                 [opt, bad_number](const std::string& flag, const std::string& value, std::string* error) {
                   double steps = 0.0;
                   if (!FiniteNumber(&steps, bad_number)(flag, value, error)) return false;
                   if (steps < 1 || steps > 1e6) {
                     *error = flag + ": expected a number of steps in [1, 1e6]; found '" + value + "'";
                     return false;
                   }
                   opt->steps = static_cast<int>(steps);
                   return true;
                 })
               .Default(std::to_string(opt->steps)));
  return tool;
}

template <class Setup>
int PrintPlan(const Setup& setup, const hion::model::WeightsFile& w, const Options& opt) {
  using System = std::decay_t<decltype(setup.model->system())>;
  if constexpr (System::kStates != 2 || System::kOrder != 2) {
    std::fprintf(stderr, "hion-plan: error: %s: only second-order systems with two states are "
                 "printed (%s has %d states)\n", opt.weights.c_str(), System::kName, System::kStates);
    return 1;
  } else {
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
}

int Main(int argc, char** argv) {
  Options opt;
  const hion::cli::Tool tool = MakeTool(&opt);
  int exit_status = 0;
  if (!tool.ParseOrExit(argc, argv, &exit_status)) return exit_status;
  if (opt.weights.empty())
    return tool.UsageError(std::string("no weights file given, and no ") + kDefaultWeights +
                           " in the source tree this executable was built from" +
                           (opt.default_refused.empty() ? "" : ": " + opt.default_refused));
  hion::model::WeightsFile w;
  std::string error;
  if (!hion::model::LoadWeightsFile(opt.weights, &w, &error)) return tool.Fail(error);
  if (w.problem.sampling.observed.size() != 2)
    return tool.Fail("only second-order systems with two states are printed");
  int status = 1;
  const bool ok = hion::model::WithSetup(w.problem, w.state_network, w.costate_network, &error,
                                         [&](const auto& setup) {
                                           status = PrintPlan(setup, w, opt);
                                           return true;
                                         });
  if (!ok) return tool.Fail(error);
  return status;
}

}  // namespace

int main(int argc, char** argv) {
  return hion::cli::RunMain("hion-plan", [&] { return Main(argc, argv); });
}
