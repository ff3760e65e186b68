// Compiled by the codegen_strict_* tests with only the generated headers on the include path
// and firmware flags: -std=c++17 -Wall -Wextra -Wpedantic -Werror -Wconversion
// -Wdouble-promotion -Wshadow -fno-exceptions -fno-rtti (and -mcpu=cortex-m4 ... for the
// arm-none-eabi-g++ run). Every header together in one translation unit, so that two
// controllers side by side are tested too.
//
// With HION_SIZE_ONLY: one float controller of the default architecture (state generator of
// width 20, depth 2, one block; u_h and x_h only, as firmware uses it) alone, for its flash
// and stack figures.
#include "cg_pend_k2_f.hpp"

#ifndef HION_SIZE_ONLY
#include "cg_di_k2.hpp"
#include "cg_di_k3_costate_f.hpp"
#include "cg_di_k4_costate.hpp"
#include "cg_jerk_k3_costate_f.hpp"
#include "cg_jerk_k5_costate.hpp"
#include "cg_pend_k2_costate.hpp"
#include "cg_vdp_k2_costate.hpp"
#include "cg_vdp_k2_costate_f.hpp"
#include "cg_pend_k5.hpp"
#include "cg_planar_k2_costate_f.hpp"
#include "cg_planar_k3_costate.hpp"
#include "vdp_k3.h"
#include "cg_jerk_k8_costate.hpp"
#if __has_include("cg_shipped_vdp_compare.hpp")
#include "cg_shipped_vdp_compare.hpp"
#include "cg_shipped_vdp_compare_f.hpp"
#define HION_STRICT_SHIPPED 1
#endif
#endif

namespace {

template <class Model>
typename Model::Scalar Exercise(typename Model::Scalar t) {
  using Scalar = typename Model::Scalar;
  Scalar x_o[Model::kStates] = {};
  Scalar x_r[Model::kReferenced] = {};
  x_o[0] = Scalar(1);
  typename Model::Output out;
  Model::Evaluate(t, x_o, x_r, &out);
  std::array<Scalar, Model::kStates> x{}, x_h{};
  std::array<Scalar, Model::kReferenced> r{};
  std::array<Scalar, Model::kControls> u{};
  const Model model{};
  model.Plan(t, x, r, &x_h, &u);
  return out.control[0][0] + out.state[0] + u[0] + x_h[0] + model.Horizon();
}

}  // namespace

float EvaluateFloat(float t) {
  float sum = Exercise<cg_pend_k2_f::Model>(t);
#ifndef HION_SIZE_ONLY
  sum += Exercise<cg_di_k3_costate_f::Model>(t) + Exercise<cg_vdp_k2_costate_f::Model>(t) +
         Exercise<cg_jerk_k3_costate_f::Model>(t) + Exercise<cg_planar_k2_costate_f::Model>(t);
#ifdef HION_STRICT_SHIPPED
  sum += Exercise<cg_shipped_vdp_compare_f::Model>(t);
#endif
#endif
  return sum;
}

#ifndef HION_SIZE_ONLY
double EvaluateDouble(double t) {
  return Exercise<cg_di_k2::Model>(t) + Exercise<cg_di_k4_costate::Model>(t) +
         Exercise<cg_pend_k2_costate::Model>(t) + Exercise<cg_pend_k5::Model>(t) +
         Exercise<cg_jerk_k5_costate::Model>(t) + Exercise<cg_planar_k3_costate::Model>(t) +
         Exercise<hion_test::vdp_k3::Model>(t) + Exercise<cg_vdp_k2_costate::Model>(t) +
         Exercise<cg_jerk_k8_costate::Model>(t) +
#ifdef HION_STRICT_SHIPPED
         Exercise<cg_shipped_vdp_compare::Model>(t) +
#endif
         static_cast<double>(cg_di_k2::kConstants.size());
}
#endif
