// Hion model — reading and writing training configs and weights files (docs/formats.md).
#include "hion/model/formats.h"

#include "hion/model/resources.h"

#include <algorithm>
#include <cmath>
#include <initializer_list>
#include <limits>
#include <type_traits>
#include <utility>
#include <vector>

#include "hion/cost.h"
#include "hion/mlp.h"
#include "hion/tmano.h"
#include "hion/model/files.h"
#include "hion/model/json_reader.h"
#include "hion/model/json_text.h"
#include "hion/model/resources.h"
#include "hion/model/systems.h"

namespace hion::model {
namespace {

using Json = nlohmann::json;

// ---------------------------------------------------------------------------------------------
// Compile-time dispatch on the run-time sizes the runtime's templates need.

// Calls visit(std::integral_constant<int, R>) for the R in [0, Max] equal to `count`.
template <class Visitor, int... Rs>
bool DispatchCountImpl(int count, Visitor&& visit, std::integer_sequence<int, Rs...>) {
  bool found = false;
  ((count == Rs ? (visit(std::integral_constant<int, Rs>{}), found = true) : false), ...);
  return found;
}

// Referenced indices are distinct states, so R <= n: every valid R has an instantiation.
template <int Max, class Visitor>
bool DispatchReferencedCount(int count, Visitor&& visit) {
  return DispatchCountImpl(count, std::forward<Visitor>(visit),
                                std::make_integer_sequence<int, Max + 1>{});
}

bool ArchitectureInBounds(const NetworkSpec& network) {
  return network.width >= kMinWidth && network.width <= kMaxWidth && network.depth >= kMinDepth &&
         network.depth <= kMaxDepth && network.blocks >= kMinBlocks && network.blocks <= kMaxBlocks;
}

// Parameter count of a runtime Mlp type (Width = Eigen::Dynamic) under `network`.
template <class Network>
std::int64_t CountParams(const NetworkSpec& network) {
  const Network mlp(network.width, network.depth, network.blocks);
  // num_params() returns an int; sum the runtime's own layer list in 64 bits first, so an
  // architecture that is in bounds but absurd (4096 x 64 x 64) cannot overflow it.
  std::int64_t total = 0;
  mlp.ForEachLayer([&](int out, int in) { total += std::int64_t{out} * in + out; });
  return total > kMaxNetworkParams ? total : mlp.num_params();
}

enum class Generator { kState, kCostate };

// The count from the runtime's TMano generator types for the problem's system and R;
// -1 if the system is unknown, R > n or the architecture is out of bounds.
std::int64_t GeneratorParams(const ProblemSpec& problem, const NetworkSpec& network,
                             Generator generator) {
  if (!ArchitectureInBounds(network)) return -1;
  std::int64_t count = -1;
  DispatchSystem(problem.system, [&](auto system) {
    using System = decltype(system);
    const int referenced = static_cast<int>(
        std::min<std::size_t>(problem.cost.referenced.size(), System::kStates + 1));
    DispatchReferencedCount<System::kStates>(referenced, [&](auto r) {
      using Model = TMano<System, decltype(r)::value, Eigen::Dynamic>;
      count = generator == Generator::kState
                  ? CountParams<typename Model::StateGenerator>(network)
                  : CountParams<typename Model::CostateGenerator>(network);
    });
  });
  return count;
}

std::string ArchitectureText(const NetworkSpec& network) {
  return "width " + std::to_string(network.width) + ", depth " + std::to_string(network.depth) +
         ", blocks " + std::to_string(network.blocks);
}

// ---------------------------------------------------------------------------------------------
// Build limits

// What the current trainer build cannot do although the format can say it. The only place such
// restrictions live: lifting one is deleting its check here (and its test).
void CheckTrainerBuildLimits(const CostSpec& cost, const std::string& cost_path) {
  if (cost.referenced.size() != 1) {
    Fail(FieldPath(cost_path, "referenced"),
         "this build supports exactly 1 referenced state; found " +
             std::to_string(cost.referenced.size()));
  }
}

// ---------------------------------------------------------------------------------------------
// Problem

Distribution ReadDistribution(const Json& j, const std::string& path) {
  const Json& object = RequireObject(j, path);
  if (object.size() != 1) {
    Fail(path,
         "expected one field, \"uniform\" or \"normal\"; found " + Count(object.size(), "field"));
  }
  const auto field = object.begin();
  const std::string kind_path = FieldPath(path, field.key());
  Distribution d;
  if (field.key() == "uniform") {
    d.kind = Distribution::Kind::kUniform;
  } else if (field.key() == "normal") {
    d.kind = Distribution::Kind::kNormal;
  } else {
    Fail(kind_path, "unknown distribution (known: uniform, normal)");
  }
  const bool uniform = d.kind == Distribution::Kind::kUniform;
  const Json& pair = RequireArray(field.value(), kind_path);
  RequireSize(pair, kind_path, 2, uniform ? "2 numbers [lo, hi]" : "2 numbers [mean, std]");
  d.a = ReadNumber(pair[0], ElementPath(kind_path, 0));
  d.b = ReadNumber(pair[1], ElementPath(kind_path, 1));
  if (uniform) {
    if (!(d.a < d.b)) {
      Fail(kind_path, "expected lo < hi; found [" + NumberText(d.a) + ", " + NumberText(d.b) + "]");
    }
    if (!std::isfinite(d.b - d.a)) Fail(kind_path, "the interval is wider than a double can hold");
  } else if (d.b < 0) {
    Fail(ElementPath(kind_path, 1), "expected a standard deviation >= 0; found " + NumberText(d.b));
  }
  return d;
}

std::vector<Distribution> ReadDistributions(const Json& j, const std::string& path,
                                            std::size_t count, const std::string& why) {
  const Json& array = RequireArray(j, path);
  RequireSize(array, path, count, Count(count, "distribution") + " (" + why + ")");
  std::vector<Distribution> out;
  for (std::size_t i = 0; i < count; ++i) {
    out.push_back(ReadDistribution(array[i], ElementPath(path, i)));
  }
  return out;
}

// A weight vector of `count` non-negative numbers; all zero when absent.
std::vector<double> ReadWeights(const ObjectReader& fields, const std::string& name,
                                std::size_t count, const std::string& why) {
  const Json* j = fields.Find(name);
  if (j == nullptr) return std::vector<double>(count, 0.0);
  const std::string path = fields.PathOf(name);
  const Json& array = RequireArray(*j, path);
  RequireSize(array, path, count, Count(count, "number") + " (" + why + ")");
  std::vector<double> out;
  for (std::size_t i = 0; i < count; ++i) {
    out.push_back(ReadNonNegative(array[i], ElementPath(path, i)));
  }
  return out;
}

// Which primitives the cost lets T-mano shift (QuadraticCost::IsShiftInvariant), asked of the
// runtime's own cost type so the rule lives in one place.
template <class System>
std::vector<bool> ShiftInvariantPrimitives(const CostSpec& spec) {
  constexpr int n = System::kStates, m = System::kControls;
  std::vector<bool> out(System::kPrimitives, false);
  DispatchReferencedCount<n>(static_cast<int>(spec.referenced.size()), [&](auto r) {
    constexpr int R = decltype(r)::value;
    QuadraticCost<n, m, R> cost;
    for (int j = 0; j < R; ++j) cost.referenced[j] = spec.referenced[j];
    for (int j = 0; j < R; ++j) cost.error_weight[j] = spec.error_weight[j];
    for (int i = 0; i < n; ++i) cost.state_weight[i] = spec.state_weight[i];
    for (int c = 0; c < m; ++c) cost.control_weight[c] = spec.control_weight[c];
    // Primitive i is state i in the derivative-major layout.
    for (int i = 0; i < System::kPrimitives; ++i) out[i] = cost.IsShiftInvariant(i);
  });
  return out;
}

CostSpec ReadCost(const Json& j, const std::string& path, const std::string& system, int n, int m) {
  const ObjectReader fields(j, path,
                            {"referenced", "state_weight", "error_weight", "control_weight",
                             "control_origin"});
  fields.RejectUnknownFields();
  CostSpec cost;
  const std::string referenced_path = fields.PathOf("referenced");
  const Json& referenced = RequireArray(fields.Required("referenced"), referenced_path);
  // Distinct and in range, so the list never grows past n whatever the file says.
  for (std::size_t j = 0; j < referenced.size(); ++j) {
    const std::string element = ElementPath(referenced_path, j);
    const int index = ReadInt(referenced[j], element, 0, n - 1, "a state index of " + system);
    if (std::find(cost.referenced.begin(), cost.referenced.end(), index) != cost.referenced.end()) {
      Fail(element, "state " + std::to_string(index) + " is referenced twice");
    }
    cost.referenced.push_back(index);
  }
  CheckTrainerBuildLimits(cost, path);
  const std::size_t r = cost.referenced.size();
  cost.state_weight = ReadWeights(fields, "state_weight", n, "one per state of " + system);
  cost.error_weight = ReadWeights(fields, "error_weight", r, "one per referenced state");
  cost.control_weight = ReadWeights(fields, "control_weight", m, "one per control of " + system);
  if (const Json* origin = fields.Find("control_origin")) {
    const std::string path_of_origin = fields.PathOf("control_origin");
    const std::string name = ReadString(*origin, path_of_origin);
    if (name == "equilibrium") {
      cost.control_origin = CostSpec::ControlOrigin::kEquilibrium;
    } else if (name != "zero") {
      Fail(path_of_origin, "expected \"zero\" or \"equilibrium\"; found \"" + name + "\"");
    }
  }
  const auto all_zero = [](const std::vector<double>& v) {
    return std::all_of(v.begin(), v.end(), [](double w) { return w == 0.0; });
  };
  if (all_zero(cost.state_weight) && all_zero(cost.error_weight) && all_zero(cost.control_weight)) {
    // Then every path to the reference is optimal and PMP gives nothing to train on; most
    // likely the weights were left out by mistake (absent weights are zero).
    Fail(path, "every weight is zero, so the problem has nothing to minimise");
  }
  return cost;
}

// One side of "control_bounds": m numbers, null where that side is unbounded (±infinity).
std::vector<double> ReadBoundSide(const ObjectReader& fields, const char* side, int m,
                                  double unbounded, const std::string& system) {
  const std::string path = fields.PathOf(side);
  const Json& array = RequireArray(fields.Required(side, "one bound per control of " + system +
                                                             " (null for none)"), path);
  RequireSize(array, path, m, Count(m, "number or null") + " (one per control of " + system + ")");
  std::vector<double> out;
  for (int c = 0; c < m; ++c) {
    const Json& element = array[c];
    out.push_back(element.is_null() ? unbounded : ReadNumber(element, ElementPath(path, c)));
  }
  return out;
}

void ReadControlBounds(const Json& j, const std::string& path, int m, const std::string& system,
                       ProblemSpec* spec) {
  const ObjectReader fields(j, path, {"min", "max"});
  fields.RejectUnknownFields();
  const double inf = std::numeric_limits<double>::infinity();
  spec->control_min = ReadBoundSide(fields, "min", m, -inf, system);
  spec->control_max = ReadBoundSide(fields, "max", m, inf, system);
  bool any = false;
  for (int c = 0; c < m; ++c) {
    const double lo = spec->control_min[c], hi = spec->control_max[c];
    if (!(lo < hi)) {
      Fail(ElementPath(fields.PathOf("max"), c),
           "the upper bound " + NumberText(hi) + " of control " + std::to_string(c) +
               " must be above its lower bound " + NumberText(lo));
    }
    any = any || lo != -inf || hi != inf;
  }
  if (!any) Fail(path, "every bound is null; leave control_bounds out for an unbounded problem");
}

template <class System>
void ReadProblemFor(System system, const ObjectReader& fields, ProblemSpec* spec) {
  constexpr int n = System::kStates, p = System::kPrimitives, m = System::kControls;
  const std::string name = System::kName;

  spec->constants = DefaultConstants(system);
  if (const Json* constants = fields.Find("constants")) {
    const std::string path = fields.PathOf("constants");
    std::vector<std::string> known;
    for (const auto& constant : spec->constants) known.push_back(constant.first);
    for (auto it = RequireObject(*constants, path).begin(); it != constants->end(); ++it) {
      const std::string field = FieldPath(path, it.key());
      const auto constant = spec->constants.find(it.key());
      if (constant == spec->constants.end()) {
        Fail(field, "unknown constant of " + name +
                        (known.empty() ? " (it has none)" : " (known: " + Join(known) + ")"));
      }
      constant->second = ReadNumber(it.value(), field);
    }
  }

  spec->cost = ReadCost(fields.Required("cost"), fields.PathOf("cost"), name, n, m);
  const std::size_t r = spec->cost.referenced.size();

  if (const Json* horizon = fields.Find("horizon")) {
    spec->horizon = ReadHorizon(*horizon, fields.PathOf("horizon"));
  }
  if (const Json* bounds = fields.Find("control_bounds")) {
    ReadControlBounds(*bounds, fields.PathOf("control_bounds"), m, name, spec);
  }

  // The mask is valid only where the dynamics (System::kInvariant, Theorem 2) and the cost
  // (IsShiftInvariant) are both unchanged by the shift; by default it is on exactly there.
  const std::vector<bool> cost_allows = ShiftInvariantPrimitives<System>(spec->cost);
  spec->invariant.assign(p, false);
  for (int i = 0; i < p; ++i) spec->invariant[i] = System::kInvariant[i] && cost_allows[i];
  if (const Json* invariant = fields.Find("invariant")) {
    const std::string path = fields.PathOf("invariant");
    const Json& array = RequireArray(*invariant, path);
    RequireSize(array, path, p, Count(p, "boolean") + " (one per primitive of " + name + ")");
    for (int i = 0; i < p; ++i) {
      const std::string element = ElementPath(path, i);
      const bool on = ReadBool(array[i], element);
      const std::string state = std::to_string(i);
      if (on && !System::kInvariant[i]) {
        Fail(element, "the dynamics of " + name + " depend on primitive " + state +
                          ", so it cannot be invariant");
      }
      if (on && !cost_allows[i]) {
        Fail(element, "the cost penalises state " + state + " (" +
                          FieldPath(fields.PathOf("cost"), "state_weight") + "[" + state +
                          "] = " + NumberText(spec->cost.state_weight[i]) +
                          "), so shifting it would change the optimal solution; set this to "
                          "false or that weight to 0");
      }
      spec->invariant[i] = on;
    }
  }

  // Defaults after the paper (§4): primitives uniform on [-5, 5), derivatives and reference
  // offsets standard normal.
  spec->sampling.observed.clear();
  for (int i = 0; i < n; ++i) {
    spec->sampling.observed.push_back(i < p ? Distribution{Distribution::Kind::kUniform, -5.0, 5.0}
                                            : Distribution{Distribution::Kind::kNormal, 0.0, 1.0});
  }
  spec->sampling.reference_noise.assign(r, Distribution{Distribution::Kind::kNormal, 0.0, 1.0});
  if (const Json* sampling = fields.Find("sampling")) {
    const ObjectReader sampling_fields(*sampling, fields.PathOf("sampling"),
                                       {"observed", "reference_noise"});
    sampling_fields.RejectUnknownFields();
    if (const Json* observed = sampling_fields.Find("observed")) {
      spec->sampling.observed = ReadDistributions(*observed, sampling_fields.PathOf("observed"), n,
                                                  "one per state of " + name);
    }
    if (const Json* noise = sampling_fields.Find("reference_noise")) {
      spec->sampling.reference_noise = ReadDistributions(
          *noise, sampling_fields.PathOf("reference_noise"), r, "one per referenced state");
    }
  }
}

ProblemSpec ReadProblem(const Json& j, const std::string& path) {
  const ObjectReader fields(j, path,
                            {"system", "constants", "cost", "horizon", "invariant", "sampling",
                             "control_bounds"});
  fields.RejectUnknownFields();
  const std::string known = " (known: " + Join(SystemNames()) + ")";
  ProblemSpec spec;
  spec.system = ReadString(fields.Required("system", "a problem must name its system" + known),
                           fields.PathOf("system"));
  const bool found =
      DispatchSystem(spec.system, [&](auto system) { ReadProblemFor(system, fields, &spec); });
  if (!found) {
    Fail(fields.PathOf("system"), "unknown system " + Describe(Json(spec.system)) + known);
  }
  return spec;
}

// ---------------------------------------------------------------------------------------------
// Networks

// width/depth/blocks from `fields`; absent ones keep NetworkSpec's defaults unless required.
NetworkSpec ReadArchitecture(const ObjectReader& fields, bool required) {
  NetworkSpec network;
  const auto read = [&](const char* name, int min, int max, int* value) {
    const Json* j = required ? &fields.Required(name) : fields.Find(name);
    if (j != nullptr) *value = ReadInt(*j, fields.PathOf(name), min, max);
  };
  read("width", kMinWidth, kMaxWidth, &network.width);
  read("depth", kMinDepth, kMaxDepth, &network.depth);
  read("blocks", kMinBlocks, kMaxBlocks, &network.blocks);
  return network;
}

// The generator's parameter count, checked against kMaxNetworkParams.
int CheckedParamCount(const ProblemSpec& problem, const NetworkSpec& network, Generator generator,
                      const std::string& path) {
  const std::int64_t count = GeneratorParams(problem, network, generator);
  if (count > kMaxNetworkParams) {
    Fail(path, ArchitectureText(network) + " give " + std::to_string(count) + " parameters for " +
                   problem.system + "; at most " + std::to_string(kMaxNetworkParams) +
                   " are supported");
  }
  if (count < 0) Fail(path, "internal error: no parameter count");  // validated above
  return static_cast<int>(count);
}

NetworkSpec ReadConfigNetwork(const ObjectReader& top, const std::string& name,
                              const ProblemSpec& problem, Generator generator) {
  const Json* j = top.Find(name);
  if (j == nullptr) return NetworkSpec{};
  const ObjectReader fields(*j, top.PathOf(name), {"width", "depth", "blocks"});
  fields.RejectUnknownFields();
  const NetworkSpec network = ReadArchitecture(fields, /*required=*/false);
  CheckedParamCount(problem, network, generator, fields.path());
  return network;
}

void ReadGenerator(const ObjectReader& top, const std::string& name, const ProblemSpec& problem,
                   Generator generator, NetworkSpec* network, std::vector<double>* params) {
  const ObjectReader fields(top.Required(name), top.PathOf(name),
                            {"width", "depth", "blocks", "params"});
  fields.RejectUnknownFields();
  *network = ReadArchitecture(fields, /*required=*/true);
  const int count = CheckedParamCount(problem, *network, generator, fields.path());
  const std::string path = fields.PathOf("params");
  const Json& array = RequireArray(fields.Required("params"), path);
  RequireSize(array, path, count, Count(count, "number") + " for " + ArchitectureText(*network));
  params->clear();
  params->reserve(array.size());  // == count, which is bounded
  for (std::size_t i = 0; i < array.size(); ++i) {
    params->push_back(ReadNumber(array[i], ElementPath(path, i)));
  }
}

// ---------------------------------------------------------------------------------------------
// Config

void CheckFormatAndVersion(const ObjectReader& top, const std::string& expected) {
  const std::string quoted = Describe(Json(expected));
  const Json& format = top.Required("format", "expected " + quoted);
  if (format != Json(expected)) {
    std::string hint;
    if (format == Json(kWeightsFormat)) hint = " (this is a weights file, not a training config)";
    if (format == Json(kConfigFormat)) hint = " (this is a training config, not a weights file)";
    Fail(top.PathOf("format"), "expected " + quoted + "; found " + Describe(format) + hint);
  }
  const std::string path = top.PathOf("version");
  const Json& version_json = top.Required("version", "expected " + std::to_string(kFormatVersion));
  if (!version_json.is_number()) {  // not "an integer in [-2^63, 2^63 - 1]", which says little
    Fail(path, "expected an integer (this build reads version " + std::to_string(kFormatVersion) +
                   "); found " + Describe(version_json));
  }
  const std::int64_t version =
      ReadInteger(version_json, path, std::numeric_limits<std::int64_t>::min(),
                  std::numeric_limits<std::int64_t>::max());
  if (version != kFormatVersion) {
    Fail(path, "unsupported version " + std::to_string(version) + " (this build reads version " +
                   std::to_string(kFormatVersion) + ")");
  }
}

// Reads an object of named non-negative numbers into the given fields; absent ones keep their
// value.
void ReadNamedNonNegatives(const Json& j, const std::string& path,
                           std::initializer_list<std::pair<const char*, double*>> fields) {
  std::vector<std::string> names;
  for (const auto& field : fields) names.emplace_back(field.first);
  const ObjectReader reader(j, path, names);
  reader.RejectUnknownFields();
  for (const auto& field : fields) {
    if (const Json* value = reader.Find(field.first)) {
      *field.second = ReadNonNegative(*value, reader.PathOf(field.first));
    }
  }
}

StageSpec ReadStage(const Json& j, const std::string& path) {
  const ObjectReader fields(j, path,
                            {"solver", "rounds", "iterations", "points", "time_power", "precision",
                             "toward_rest"});
  fields.RejectUnknownFields();
  StageSpec stage;
  stage.solver = ReadSolver(fields.Required("solver", "expected \"lbfgs\", \"lm\" or \"lm_blas\""),
                            fields.PathOf("solver"));
  if (const Json* v = fields.Find("precision")) {
    if (stage.solver != StageSpec::Solver::kLevenbergMarquardtBlas)
      Fail(fields.PathOf("precision"), "only the solver \"lm_blas\" takes a precision");
    const std::string precision = ReadString(*v, fields.PathOf("precision"));
    if (precision == "double") stage.precision = StageSpec::Precision::kDouble;
    else if (precision == "mixed") stage.precision = StageSpec::Precision::kMixed;
    else Fail(fields.PathOf("precision"),
              "unknown precision " + Describe(*v) + " (known: double, mixed)");
  }
  const auto read = [&](const char* name, int max, int* value) {
    if (const Json* v = fields.Find(name)) *value = ReadInt(*v, fields.PathOf(name), 1, max);
  };
  read("rounds", kMaxRounds, &stage.rounds);
  read("iterations", kMaxIterations, &stage.iterations);
  read("points", kMaxPoints, &stage.points);
  if (const Json* v = fields.Find("time_power")) {
    stage.time_power = ReadNumber(*v, fields.PathOf("time_power"));
    if (!(stage.time_power >= 1.0 && stage.time_power <= 10.0))
      Fail(fields.PathOf("time_power"), "expected a number in [1, 10]; found " + Describe(*v));
  }
  if (const Json* v = fields.Find("toward_rest")) {
    const std::string path = fields.PathOf("toward_rest");
    const ObjectReader rest(*v, path, {"fraction", "down_to"});
    rest.RejectUnknownFields();
    stage.toward_rest.fraction = ReadNumber(rest.Required("fraction"), rest.PathOf("fraction"));
    if (!(stage.toward_rest.fraction > 0.0 && stage.toward_rest.fraction <= 1.0))
      Fail(rest.PathOf("fraction"), "expected a number in (0, 1]; found " +
                                        Describe(*rest.Find("fraction")));
    if (const Json* d = rest.Find("down_to")) {
      stage.toward_rest.down_to = ReadNumber(*d, rest.PathOf("down_to"));
      if (!(stage.toward_rest.down_to >= 1e-9 && stage.toward_rest.down_to < 1.0))
        Fail(rest.PathOf("down_to"), "expected a number in [1e-9, 1); found " + Describe(*d));
    }
  }
  return stage;
}

TrainingConfig ReadConfig(const Json& j, const std::string& path) {
  const ObjectReader top(j, path,
                         {"format", "version", "problem", "state_network", "costate_network",
                          "residual_weights", "schedule", "seed", "threads", "checkpoint_seconds",
                          "bars"});
  // Format first: given a weights file, "wrong format" says more than "unknown field".
  CheckFormatAndVersion(top, kConfigFormat);
  top.RejectUnknownFields();
  TrainingConfig config;
  config.problem = ReadProblem(top.Required("problem"), top.PathOf("problem"));
  config.state_network = ReadConfigNetwork(top, "state_network", config.problem, Generator::kState);
  config.costate_network =
      ReadConfigNetwork(top, "costate_network", config.problem, Generator::kCostate);
  if (const Json* weights = top.Find("residual_weights")) {
    ResidualWeights& w = config.weights;
    ReadNamedNonNegatives(*weights, top.PathOf("residual_weights"),
                          {{"terminal_state", &w.terminal_state},
                           {"costate", &w.costate},
                           {"terminal_costate", &w.terminal_costate},
                           {"stationarity", &w.stationarity},
                           {"relative_to_rest", &w.relative_to_rest}});
  }
  if (const Json* schedule = top.Find("schedule")) {
    const std::string schedule_path = top.PathOf("schedule");
    const Json& stages = RequireArray(*schedule, schedule_path);
    if (stages.empty()) Fail(schedule_path, "expected at least one stage; found none");
    for (std::size_t i = 0; i < stages.size(); ++i) {
      config.schedule.push_back(ReadStage(stages[i], ElementPath(schedule_path, i)));
    }
    CheckScheduleLength(config.schedule, schedule_path);
  } else {
    config.schedule = {StageSpec{}};
  }
  if (const Json* seed = top.Find("seed")) config.seed = ReadUnsigned64(*seed, top.PathOf("seed"));
  if (const Json* threads = top.Find("threads")) {
    config.threads = ReadInt(*threads, top.PathOf("threads"), 1, kMaxThreads);
  }
  if (const Json* seconds = top.Find("checkpoint_seconds")) {
    config.checkpoint_seconds = ReadPositive(*seconds, top.PathOf("checkpoint_seconds"));
  }
  if (const Json* bars = top.Find("bars")) {
    const ObjectReader fields(*bars, top.PathOf("bars"),
                              {"terminal_error_median", "terminal_error_p95", "cost_ratio_median"});
    fields.RejectUnknownFields();
    for (const auto& [name, bar] :
         {std::pair{"terminal_error_median", &config.bars.terminal_error_median},
          std::pair{"terminal_error_p95", &config.bars.terminal_error_p95},
          std::pair{"cost_ratio_median", &config.bars.cost_ratio_median}}) {
      if (const Json* v = fields.Find(name)) *bar = ReadPositive(*v, fields.PathOf(name));
    }
  }
  return config;
}

// ---------------------------------------------------------------------------------------------
// Writers

Json DistributionToJson(const Distribution& d) {
  Json j = Json::object();
  j[d.kind == Distribution::Kind::kUniform ? "uniform" : "normal"] = Json::array({d.a, d.b});
  return j;
}

Json DistributionsToJson(const std::vector<Distribution>& distributions) {
  Json j = Json::array();
  for (const Distribution& d : distributions) j.push_back(DistributionToJson(d));
  return j;
}

Json NumbersToJson(const std::vector<double>& values) {
  Json j = Json::array();
  for (double v : values) j.push_back(v);
  return j;
}

Json ProblemToJson(const ProblemSpec& problem) {
  Json constants = Json::object();
  for (const auto& [name, value] : problem.constants) constants[name] = value;
  Json referenced = Json::array();
  for (int index : problem.cost.referenced) referenced.push_back(index);
  Json invariant = Json::array();
  for (bool on : problem.invariant) invariant.push_back(on);
  Json j = Json::object();
  j["system"] = problem.system;
  j["constants"] = std::move(constants);
  j["cost"] = {{"referenced", std::move(referenced)},
               {"state_weight", NumbersToJson(problem.cost.state_weight)},
               {"error_weight", NumbersToJson(problem.cost.error_weight)},
               {"control_weight", NumbersToJson(problem.cost.control_weight)}};
  // Only when not the default, so that files of the paper's costs keep their bytes.
  if (problem.cost.control_origin == CostSpec::ControlOrigin::kEquilibrium)
    j["cost"]["control_origin"] = "equilibrium";
  j["horizon"] = problem.horizon;
  j["invariant"] = std::move(invariant);
  j["sampling"] = {{"observed", DistributionsToJson(problem.sampling.observed)},
                   {"reference_noise", DistributionsToJson(problem.sampling.reference_noise)}};
  // Only when bounded, so that an unbounded problem's file is what it was before bounds existed.
  if (problem.HasControlBounds()) {
    auto side = [](const std::vector<double>& values) {
      Json a = Json::array();
      for (double v : values) a.push_back(std::isfinite(v) ? Json(v) : Json(nullptr));
      return a;
    };
    j["control_bounds"] = {{"min", side(problem.control_min)}, {"max", side(problem.control_max)}};
  }
  return j;
}

Json ArchitectureToJson(const NetworkSpec& network) {
  return {{"width", network.width}, {"depth", network.depth}, {"blocks", network.blocks}};
}

Json StageToJson(const StageSpec& stage) {
  Json j = {{"solver", SolverName(stage.solver)},
            {"rounds", stage.rounds},
            {"iterations", stage.iterations},
            {"points", stage.points}};
  // Written only when set, so files from configs without it keep their bytes.
  if (stage.time_power != 1.0) j["time_power"] = stage.time_power;
  if (stage.precision != StageSpec::Precision::kDouble) j["precision"] = "mixed";
  if (stage.toward_rest.fraction > 0.0)
    j["toward_rest"] = {{"fraction", stage.toward_rest.fraction},
                        {"down_to", stage.toward_rest.down_to}};
  return j;
}

// ---------------------------------------------------------------------------------------------
// Weights

// `pointer` (a location in `document`) as a dotted path: ".cost.state_weight[1]".
std::string DottedPath(const Json& document, Json::json_pointer pointer) {
  std::vector<std::string> tokens;
  for (; !pointer.empty(); pointer.pop_back()) tokens.push_back(pointer.back());
  std::reverse(tokens.begin(), tokens.end());
  std::string path;
  const Json* node = &document;
  for (const std::string& token : tokens) {
    if (node != nullptr && node->is_array()) {
      // JSON Patch writes "-" for "one past the end".
      const std::size_t index = token == "-" ? node->size() : std::stoul(token);
      path += "[" + std::to_string(index) + "]";
      node = index < node->size() ? &(*node)[index] : nullptr;
    } else {
      path += "." + token;
      node = node != nullptr && node->is_object() && node->contains(token) ? &node->at(token)
                                                                           : nullptr;
    }
  }
  return path;
}

void CheckProvenanceMatches(const WeightsFile& w) {
  // The weights solve the problem of the run that wrote them; a file whose two copies disagree
  // has been edited by hand, and code generated from it would not be what was trained.
  const Json problem = ProblemToJson(w.problem);
  const Json recorded = ProblemToJson(w.provenance.config.problem);
  if (problem != recorded) {
    const Json::json_pointer pointer(
        Json::diff(problem, recorded).at(0).at("path").get<std::string>());
    const std::string where = DottedPath(problem, pointer);
    const auto value = [&](const Json& document) {
      return document.contains(pointer) ? Describe(document.at(pointer)) : std::string("absent");
    };
    Fail("provenance.config.problem" + where,
         "is " + value(recorded) + " but problem" + where + " is " + value(problem) +
             "; a weights file must record the config of the run that trained it");
  }
  const auto check = [](const NetworkSpec& file, const NetworkSpec& config,
                        const std::string& config_path, const std::string& file_path) {
    if (file.width != config.width || file.depth != config.depth || file.blocks != config.blocks) {
      Fail(config_path, ArchitectureText(config) + " differs from " + file_path + " (" +
                            ArchitectureText(file) + ")");
    }
  };
  check(w.state_network, w.provenance.config.state_network, "provenance.config.state_network",
        "state_generator");
  check(w.costate_network, w.provenance.config.costate_network, "provenance.config.costate_network",
        "costate_generator");
}

WeightsFile ReadWeights(const Json& j) {
  const ObjectReader top(
      j, "",
      {"format", "version", "problem", "state_generator", "costate_generator", "provenance"});
  CheckFormatAndVersion(top, kWeightsFormat);
  top.RejectUnknownFields();
  WeightsFile w;
  w.problem = ReadProblem(top.Required("problem"), top.PathOf("problem"));
  ReadGenerator(top, "state_generator", w.problem, Generator::kState, &w.state_network,
                &w.state_params);
  ReadGenerator(top, "costate_generator", w.problem, Generator::kCostate, &w.costate_network,
                &w.costate_params);

  const ObjectReader provenance(top.Required("provenance"), top.PathOf("provenance"),
                                {"config", "parent", "iterations", "residuals"});
  provenance.RejectUnknownFields();
  Provenance& p = w.provenance;
  p.config =
      ReadConfig(provenance.Required("config", "the config of the run that wrote the file"),
                 provenance.PathOf("config"));
  if (const Json* parent = provenance.Find("parent")) {
    p.parent = ReadString(*parent, provenance.PathOf("parent"));
  }
  if (const Json* iterations = provenance.Find("iterations")) {
    p.iterations =
        ReadInt(*iterations, provenance.PathOf("iterations"), 0, std::numeric_limits<int>::max());
  }
  if (const Json* residuals = provenance.Find("residuals")) {
    ResidualReport& r = p.residuals;
    ReadNamedNonNegatives(*residuals, provenance.PathOf("residuals"),
                          {{"terminal_state", &r.terminal_state},
                           {"costate", &r.costate},
                           {"terminal_costate", &r.terminal_costate},
                           {"stationarity", &r.stationarity}});
  }
  CheckProvenanceMatches(w);
  return w;
}

// Reads, parses and validates a file with `parse`; messages start with the path.
template <class Out, class Parse>
bool LoadFile(const std::string& path, std::size_t max_bytes, const char* what, Out* out,
              std::string* error, Parse&& parse) {
  std::string text;
  if (!ReadFile(path, &text, error, max_bytes, what)) return false;
  Json j;
  std::string why;
  if (!ParseJsonText(text, &j, &why) || !parse(j, out, &why)) {
    SetError(error, path + ": " + why);
    return false;
  }
  return true;
}

template <class Spec, class Parse, class ToJson>
bool SaveFile(const std::string& path, const Spec& spec, std::string* error, Parse&& parse,
              ToJson&& to_json) {
  std::string why, text;
  bool ok = ReportErrors(&why, [&] {
    const Json j = to_json(spec);
    Spec check;
    std::string invalid;
    if (!parse(j, &check, &invalid)) throw InvalidDocument{"", "not saved: " + invalid};
    if (!FormatJson(j, &text, &invalid)) throw InvalidDocument{"", "not saved: " + invalid};
  });
  if (!ok) {
    SetError(error, path + ": " + why);
    return false;
  }
  return WriteFileAtomically(path, text, error);
}

}  // namespace

bool CheckWeightsFileSize(double params, const std::string& networks, std::string* error) {
  if (params * kWeightsBytesPerParam <= double(kMaxWeightsBytes)) return true;
  *error = networks + ": " + std::to_string(static_cast<long long>(params)) +
           " parameters would make a weights file of about " +
           MemoryText(params * kWeightsBytesPerParam) + ", more than the " +
           std::to_string(kMaxWeightsBytes >> 20) + " MiB a weights file may be";
  return false;
}

const char* SolverName(StageSpec::Solver solver) {
  switch (solver) {
    case StageSpec::Solver::kLbfgs: return "lbfgs";
    case StageSpec::Solver::kLevenbergMarquardt: return "lm";
    case StageSpec::Solver::kLevenbergMarquardtBlas: return "lm_blas";
  }
  return "?";
}

StageSpec::Solver ReadSolver(const Json& value, const std::string& path) {
  const std::string solver = ReadString(value, path);
  for (StageSpec::Solver s : {StageSpec::Solver::kLbfgs, StageSpec::Solver::kLevenbergMarquardt,
                              StageSpec::Solver::kLevenbergMarquardtBlas})
    if (solver == SolverName(s)) return s;
  Fail(path, "unknown solver " + Describe(value) + " (known: lbfgs, lm, lm_blas)");
}

void CheckScheduleLength(const std::vector<StageSpec>& schedule, const std::string& path) {
  long long total = 0;  // each term < 2^47, and the sum is checked after each one
  for (const StageSpec& stage : schedule) {
    total += static_cast<long long>(stage.rounds) * stage.iterations;
    if (total > std::numeric_limits<int>::max())
      Fail(path, "schedules more than " + std::to_string(std::numeric_limits<int>::max()) +
                     " iterations in all (rounds times iterations, summed over the stages), the "
                     "most a checkpoint and the weights' provenance count");
  }
}

// ---------------------------------------------------------------------------------------------
// Public API

bool ParseTrainingConfig(const nlohmann::json& j, TrainingConfig* out, std::string* error) {
  TrainingConfig config;
  if (!ReportErrors(error, [&] { config = ReadConfig(j, ""); })) return false;
  *out = std::move(config);
  return true;
}

double ReadHorizon(const nlohmann::json& j, const std::string& path) {
  return ReadInRange(j, path, kMinHorizon, kMaxHorizon, "a number of seconds",
                     "from the firmware's 1 ms tick to 10^4 s");
}

void ReadControlBoundsBlock(const nlohmann::json& j, const std::string& path,
                            const std::string& system, std::vector<double>* min,
                            std::vector<double>* max) {
  ProblemSpec spec;
  const bool found = DispatchSystem(system, [&](auto s) {
    ReadControlBounds(j, path, decltype(s)::kControls, system, &spec);
  });
  if (!found) Fail(path, "unknown system " + Describe(Json(system)));
  *min = std::move(spec.control_min);
  *max = std::move(spec.control_max);
}

CostSpec ReadCostBlock(const nlohmann::json& j, const std::string& path,
                       const std::string& system) {
  CostSpec cost;
  const bool found = DispatchSystem(system, [&](auto s) {
    using System = decltype(s);
    cost = ReadCost(j, path, system, System::kStates, System::kControls);
  });
  if (!found) Fail(path, "unknown system " + Describe(Json(system)));
  return cost;
}

bool LoadTrainingConfig(const std::string& path, TrainingConfig* out, std::string* error) {
  return LoadFile(path, kMaxConfigBytes, "a training config", out, error, ParseTrainingConfig);
}

nlohmann::json TrainingConfigToJson(const TrainingConfig& config) {
  Json schedule = Json::array();
  for (const StageSpec& stage : config.schedule) schedule.push_back(StageToJson(stage));
  const ResidualWeights& w = config.weights;
  Json j = Json::object();
  j["format"] = kConfigFormat;
  j["version"] = kFormatVersion;
  j["problem"] = ProblemToJson(config.problem);
  j["state_network"] = ArchitectureToJson(config.state_network);
  j["costate_network"] = ArchitectureToJson(config.costate_network);
  j["residual_weights"] = {{"terminal_state", w.terminal_state},
                           {"costate", w.costate},
                           {"terminal_costate", w.terminal_costate},
                           {"stationarity", w.stationarity}};
  // Only when on, so that configs with absolute residuals keep their bytes.
  if (w.relative_to_rest > 0.0) j["residual_weights"]["relative_to_rest"] = w.relative_to_rest;
  j["schedule"] = std::move(schedule);
  j["seed"] = config.seed;
  j["threads"] = config.threads;
  j["checkpoint_seconds"] = config.checkpoint_seconds;
  // Only when set, so files of configs without bars keep their bytes.
  if (!config.bars.empty()) {
    Json bars = Json::object();
    if (config.bars.terminal_error_median) bars["terminal_error_median"] = *config.bars.terminal_error_median;
    if (config.bars.terminal_error_p95) bars["terminal_error_p95"] = *config.bars.terminal_error_p95;
    if (config.bars.cost_ratio_median) bars["cost_ratio_median"] = *config.bars.cost_ratio_median;
    j["bars"] = std::move(bars);
  }
  return j;
}

bool ParseWeightsFile(const nlohmann::json& j, WeightsFile* out, std::string* error) {
  WeightsFile weights;
  if (!ReportErrors(error, [&] { weights = ReadWeights(j); })) return false;
  *out = std::move(weights);
  return true;
}

bool LoadWeightsFile(const std::string& path, WeightsFile* out, std::string* error) {
  return LoadFile(path, kMaxWeightsBytes, "a weights file", out, error, ParseWeightsFile);
}

nlohmann::json WeightsFileToJson(const WeightsFile& weights) {
  const auto generator = [](const NetworkSpec& network, const std::vector<double>& params) {
    Json j = ArchitectureToJson(network);
    j["params"] = NumbersToJson(params);
    return j;
  };
  const Provenance& p = weights.provenance;
  Json j = Json::object();
  j["format"] = kWeightsFormat;
  j["version"] = kFormatVersion;
  j["problem"] = ProblemToJson(weights.problem);
  j["state_generator"] = generator(weights.state_network, weights.state_params);
  j["costate_generator"] = generator(weights.costate_network, weights.costate_params);
  j["provenance"] = {{"config", TrainingConfigToJson(p.config)},
                     {"parent", p.parent},
                     {"iterations", p.iterations},
                     {"residuals",
                      {{"terminal_state", p.residuals.terminal_state},
                       {"costate", p.residuals.costate},
                       {"terminal_costate", p.residuals.terminal_costate},
                       {"stationarity", p.residuals.stationarity}}}};
  return j;
}
bool SaveTrainingConfig(const std::string& path, const TrainingConfig& config, std::string* error) {
  return SaveFile(path, config, error, ParseTrainingConfig, TrainingConfigToJson);
}

bool SaveWeightsFile(const std::string& path, const WeightsFile& weights, std::string* error) {
  return SaveFile(path, weights, error, ParseWeightsFile, WeightsFileToJson);
}

int StateGeneratorParams(const ProblemSpec& problem, const NetworkSpec& network) {
  const std::int64_t count = GeneratorParams(problem, network, Generator::kState);
  return count > kMaxNetworkParams ? -1 : static_cast<int>(count);
}

int CostateGeneratorParams(const ProblemSpec& problem, const NetworkSpec& network) {
  const std::int64_t count = GeneratorParams(problem, network, Generator::kCostate);
  return count > kMaxNetworkParams ? -1 : static_cast<int>(count);
}

}  // namespace hion::model
