// codegen_make_fixture OUT.json SYSTEM SEED STATE_W STATE_D STATE_B COSTATE_W COSTATE_D COSTATE_B
//                      [--bounded]
//
// Writes a weights file with random weights (hion::InitializeUniform, PyTorch's default scale)
// for one of the shipped systems, through the trainer's own writer (SaveWeightsFile), so the
// code generator's tests read exactly what hion-train would write. The problems are the
// paper's kind (double integrator with the mask on; Van der Pol and the pendulum with
// constants that differ from the defaults, so that baking them in is tested). --bounded adds
// asymmetric control bounds, u in [-0.6, 3] (a bounded problem's header carries them; the
// random plan of the test fixture reaches below -0.6).
#include <cstdio>
#include <cstdlib>
#include <string>

#include "hion/initialization.h"
#include "hion/model/formats.h"
#include "hion/model/setup.h"
#include "hion/model/systems.h"

using namespace hion;

int main(int argc, char** argv) {
  const bool bounded = argc == 11 && std::string(argv[10]) == "--bounded";
  if (argc != 10 && !bounded) {
    std::fprintf(stderr, "usage: codegen_make_fixture OUT.json SYSTEM SEED SW SD SB CW CD CB [--bounded]\n");
    return 2;
  }
  const std::string out = argv[1], system = argv[2];
  const auto seed = std::strtoull(argv[3], nullptr, 10);
  const auto arg = [&](int i) { return std::atoi(argv[i]); };
  hion::model::WeightsFile w;
  hion::model::ProblemSpec& p = w.problem;
  p.system = system;
  p.cost.referenced = {0};
  p.sampling.observed = {{hion::model::Distribution::Kind::kUniform, -5, 5}, {hion::model::Distribution::Kind::kNormal, 0, 1}};
  p.sampling.reference_noise = {{hion::model::Distribution::Kind::kNormal, 0, 1}};
  if (system == "double_integrator") {
    p.cost.state_weight = {0, 1};
    p.cost.error_weight = {0};
    p.cost.control_weight = {0.5};
    p.horizon = 2;
    p.invariant = {true};
  } else if (system == "van_der_pol") {
    p.constants = {{"mu", 1.3}};
    p.cost.state_weight = {0, 0.1};
    p.cost.error_weight = {1};
    p.cost.control_weight = {0};
    p.horizon = 2.5;
    p.invariant = {false};
  } else if (system == "damped_pendulum") {
    p.constants = {{"mass", 1.5}, {"length", 0.8}, {"damping", 0.2}, {"gravity", 9.81}};
    p.cost.state_weight = {0, 0};
    p.cost.error_weight = {1};
    p.cost.control_weight = {0.01};
    p.horizon = 3;
    p.invariant = {false};
  } else {
    std::fprintf(stderr, "codegen_make_fixture: unknown system %s\n", system.c_str());
    return 2;
  }
  if (bounded) {
    p.control_min = {-0.6};
    p.control_max = {3.0};
  }
  w.state_network = {arg(4), arg(5), arg(6)};
  w.costate_network = {arg(7), arg(8), arg(9)};
  std::string error;
  const bool ok = hion::model::WithSetup(p, w.state_network, w.costate_network, &error, [&](auto& setup) {
    const auto& model = *setup.model;
    w.state_params.resize(static_cast<std::size_t>(model.state_generator().num_params()));
    w.costate_params.resize(static_cast<std::size_t>(model.costate_generator().num_params()));
    hion::InitializeUniform(model.state_generator(), seed, w.state_params.data());
    hion::InitializeUniform(model.costate_generator(), seed + 1, w.costate_params.data());
    return true;
  });
  if (!ok) {
    std::fprintf(stderr, "codegen_make_fixture: %s\n", error.c_str());
    return 1;
  }
  hion::model::TrainingConfig& c = w.provenance.config;
  c.problem = p;
  c.state_network = w.state_network;
  c.costate_network = w.costate_network;
  c.schedule = {hion::model::StageSpec{}};
  c.seed = seed;
  if (!hion::model::SaveWeightsFile(out, w, &error)) {
    std::fprintf(stderr, "codegen_make_fixture: %s\n", error.c_str());
    return 1;
  }
  return 0;
}
