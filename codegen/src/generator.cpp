// Hion codegen — the public API (generator.h): checks the weights and options, then writes the
// self-contained controller header with HeaderWriter (header_writer.h).
//
// The emitted forward pass mirrors runtime/include/hion/tmano.h and mlp.h stage by stage, in the
// same order of operations where that is free, so the generated double model agrees with the
// template model to rounding. Deliberate differences, all within an ulp per operation:
//   - the sigmoid pair s(a), s(-a) comes from one exp(-|a|) and one division, s(-|a|) being
//     e s(|a|) (the runtime's SigmoidPair divides twice, s(-|a|) = e/(1+e), to keep the
//     trainer's bits); in float headers that exp is ExpOfNegative(), in float
//     arithmetic without libm, within 1.1 ulp (std::exp: 0.5 ulp);
//   - the Taylor recurrences multiply by 1/m instead of dividing by m (a division costs ~14
//     cycles on a Cortex-M4F, a multiplication 1);
//   - coefficients known to be zero are not computed: the state generator's entry layer sees
//     the time series (t̂, 1, 0, ...) and constant inputs, so its pre-activations are linear in
//     e, and the activation there uses the shorter recurrence.
#include "hion/codegen/generator.h"

#include <cmath>
#include <set>

#include "header_writer.h"
#include "hion/model/systems.h"
#include "text.h"

namespace hion::codegen {
namespace {

using detail::ParamCount;
using text::CommentSafe;
using text::FitsScalar;
using text::ShortestDecimal;
using text::Str;

bool CheckFinite(const std::vector<double>& values, const std::string& what, std::string* error) {
  for (std::size_t i = 0; i < values.size(); ++i) {
    if (!std::isfinite(values[i])) {
      *error = what + "[" + std::to_string(i) + "]: expected a finite number; found " +
               ShortestDecimal(values[i]);
      return false;
    }
  }
  return true;
}

}  // namespace

// ---------------------------------------------------------------------------------------------
// Public API

const char* TargetFormName(TargetForm form) {
  return form == TargetForm::kCortexM ? "cortex-m" : "host";
}

bool ParseTargetForm(const std::string& name, TargetForm* form) {
  if (name == "host") {
    *form = TargetForm::kHost;
  } else if (name == "cortex-m") {
    *form = TargetForm::kCortexM;
  } else {
    return false;
  }
  return true;
}

bool GenerateHeader(const model::WeightsFile& weights, const SystemModel& system,
                    const Options& options, std::string* header, std::string* error) {
  std::string scratch;
  if (error == nullptr) error = &scratch;
  const model::ProblemSpec& problem = weights.problem;
  if (!ValidateNamespace(options.name_space, error)) return false;
  if (problem.system != system.name) {
    *error = "problem.system: the file names \"" + problem.system + "\" but the generator was given " +
             system.name;
    return false;
  }
  Options opt = options;
  if (opt.degree == -1) opt.degree = system.order;
  if (opt.degree < system.order || opt.degree > kMaxDegree) {
    *error = "--derivatives: expected an integer in [" + Str(system.order) + ", " +
             Str(kMaxDegree) + "] for " + system.name + " (the control needs x_h to order k = " +
             Str(system.order) + "); found " + Str(opt.degree);
    return false;
  }
  for (const char c : opt.source_sha256) {
    if (!((c >= '0' && c <= '9') || (c >= 'a' && c <= 'f'))) {
      *error = "internal: source_sha256 must be lower-case hex";
      return false;
    }
  }
  const int p = system.primitives, n = system.states, m = system.controls;
  if (p < 1 || system.order < 1 || n != p * system.order || m < 1 ||
      static_cast<int>(system.invariant.size()) != p ||
      static_cast<int>(system.control.size()) != m) {
    *error = "system " + system.name + ": inconsistent sizes";
    return false;
  }
  const std::size_t r = problem.cost.referenced.size();
  if (r < 1 || problem.invariant.size() != static_cast<std::size_t>(p) ||
      problem.cost.state_weight.size() != static_cast<std::size_t>(n) ||
      problem.cost.error_weight.size() != r ||
      problem.cost.control_weight.size() != static_cast<std::size_t>(m) ||
      problem.sampling.observed.size() != static_cast<std::size_t>(n) ||
      problem.sampling.reference_noise.size() != r) {
    *error = "problem: array sizes do not match system " + system.name;
    return false;
  }
  for (const int index : problem.cost.referenced) {
    if (index < 0 || index >= n) {
      *error = "problem.cost.referenced: state index " + Str(index) + " out of range";
      return false;
    }
  }
  if (!std::isfinite(problem.horizon) || problem.horizon <= 0) {
    *error = "problem.horizon: expected a finite number > 0";
    return false;
  }
  const auto check_net = [&](const model::NetworkSpec& net, int in, int out,
                             const std::vector<double>& params, const std::string& what) {
    if (net.width < 2 || net.depth < 1 || net.blocks < 0 || net.width > 4096 ||
        net.depth > 64 || net.blocks > 64) {
      *error = what + ": architecture out of bounds";
      return false;
    }
    const long long expected = ParamCount(net, in, out);
    if (static_cast<long long>(params.size()) != expected) {
      *error = what + ".params: expected " + Str(expected) + " numbers; found " +
               Str(static_cast<long long>(params.size()));
      return false;
    }
    return CheckFinite(params, what + ".params", error);
  };
  const int ri = static_cast<int>(r);
  if (!check_net(weights.state_network, 1 + n + ri, p, weights.state_params, "state_generator") ||
      !check_net(weights.costate_network, 1 + n + ri + n + p + m, n, weights.costate_params,
                 "costate_generator"))
    return false;
  for (const auto& [name, value] : system.constants) {
    if (!std::isfinite(value)) {
      *error = "problem.constants." + name + ": expected a finite number";
      return false;
    }
  }
  // What the header holds as Scalar must fit it: a double beyond float's range would be written
  // as an out-of-range literal (-0x1p+1024f: a warning, an error under -Werror, and inf).
  if (opt.scalar == ScalarType::kFloat) {
    const auto fits = [&](double value, const std::string& where) {
      if (FitsScalar(value, ScalarType::kFloat)) return true;
      *error = where + ": " + ShortestDecimal(value) +
               " is beyond float's range (|x| <= 3.4028235e38); generate a double header";
      return false;
    };
    const auto all_fit = [&](const std::vector<double>& values, const std::string& what) {
      for (std::size_t i = 0; i < values.size(); ++i)
        if (!fits(values[i], what + "[" + std::to_string(i) + "]")) return false;
      return true;
    };
    if (!fits(problem.horizon, "problem.horizon") ||
        !all_fit(weights.state_params, "state_generator.params") ||
        (opt.costate && !all_fit(weights.costate_params, "costate_generator.params")))
      return false;
  }
  detail::HeaderWriter writer(weights, system, opt);
  return writer.Write(header, error);
}

bool GenerateHeader(const model::WeightsFile& weights, const Options& options,
                    std::string* header, std::string* error) {
  std::string scratch;
  if (error == nullptr) error = &scratch;
  bool ok = false;
  const bool known = model::DispatchSystem(weights.problem.system, [&](auto system) {
    model::ApplyConstants(weights.problem.constants, &system);
    const SystemModel model = DescribeSystem(system);
    ok = GenerateHeader(weights, model, options, header, error);
  });
  if (!known) {
    std::string names;
    for (const std::string& s : model::SystemNames()) names += (names.empty() ? "" : ", ") + s;
    *error = "problem.system: unknown system \"" + weights.problem.system +
             "\" (the generator knows: " + names + ")";
    return false;
  }
  return ok;
}

}  // namespace hion::codegen
