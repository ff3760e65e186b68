// codegen_make_exotic SYSTEM OUT.hpp NAMESPACE float|double DEGREE 0|1 [host|cortex-m]
//
// Generates a header for one of the test-only systems of exotic_systems.h through the
// generator's library API (GenerateHeader with DescribeSystem<System>()): the path a project
// takes for a system the shipped hion-codegen does not list.
#include <cstdio>
#include <cstdlib>
#include <string>

#include "exotic_systems.h"
#include "hion/codegen/generator.h"
#include "hion/model/formats.h"

int main(int argc, char** argv) {
  using namespace hion;
  if (argc != 7 && argc != 8) {
    std::fprintf(stderr, "usage: codegen_make_exotic SYSTEM OUT.hpp NAMESPACE SCALAR DEGREE COSTATE [FORM]\n");
    return 2;
  }
  const std::string system = argv[1];
  codegen::Options options;
  options.name_space = argv[3];
  options.scalar = std::string(argv[4]) == "float" ? codegen::ScalarType::kFloat
                                                   : codegen::ScalarType::kDouble;
  options.degree = std::atoi(argv[5]);
  options.costate = std::atoi(argv[6]) != 0;
  if (argc == 8 && !codegen::ParseTargetForm(argv[7], &options.target)) {
    std::fprintf(stderr, "codegen_make_exotic: unknown form %s\n", argv[7]);
    return 2;
  }
  options.source_name = system + " (in memory)";
  std::string header, error;
  bool ok = false;
  if (system == "jerk_test") {
    ok = codegen::GenerateHeader(codegen_test::JerkWeights(),
                                 codegen::DescribeSystem(codegen_test::JerkTestSystem{}), options,
                                 &header, &error);
  } else if (system == "planar_test") {
    ok = codegen::GenerateHeader(codegen_test::PlanarWeights(),
                                 codegen::DescribeSystem(codegen_test::PlanarTestSystem{}),
                                 options, &header, &error);
  } else {
    error = "unknown test system " + system;
  }
  if (!ok || !model::WriteFileAtomically(argv[2], header, &error)) {
    std::fprintf(stderr, "codegen_make_exotic: %s\n", error.c_str());
    return 1;
  }
  return 0;
}
