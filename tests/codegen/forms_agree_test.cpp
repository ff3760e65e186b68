// codegen_forms_agree_test: a header's two forms (hion-codegen --target host and cortex-m)
// compute the same operations in the same order, so on one machine and compiler they give the
// same bits for every output. Each pair is generated with two namespaces (cgf_<name>_host,
// cgf_<name>_cortex_m; tests/codegen/CMakeLists.txt) and evaluated at the same inputs, drawn
// widely around the training box (NaN outputs compare as NaN: a NaN's sign and payload are not
// values, and compilers do not keep them).
#include <cmath>
#include <cstddef>
#include <cstring>
#include <random>

#include <gtest/gtest.h>

#include "cgf_di_k4_costate_cortex_m.hpp"
#include "cgf_di_k4_costate_host.hpp"
#include "cgf_pend_k5_costate_cortex_m.hpp"
#include "cgf_pend_k5_costate_host.hpp"
#include "cgf_vdp_k3_costate_f_cortex_m.hpp"
#include "cgf_vdp_k3_costate_f_host.hpp"
#include "cgf_vdp_k2_f_cortex_m.hpp"
#include "cgf_vdp_k2_f_host.hpp"

namespace {

template <class Host, class CortexM>
void ExpectSameBits(unsigned seed) {
  using Scalar = typename Host::Scalar;
  static_assert(sizeof(typename Host::Output) == sizeof(typename CortexM::Output), "");
  constexpr std::size_t kValues = sizeof(typename Host::Output) / sizeof(Scalar);
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> unit(-1.0, 1.0), fraction(0.0, 1.0);
  const double scales[] = {0.01, 1.0, 5.0, 100.0};
  int compared = 0;
  for (int it = 0; it < 4000; ++it) {
    const double scale = scales[it % 4];
    Scalar x_o[Host::kStates], x_r[Host::kReferenced];
    for (Scalar& v : x_o) v = static_cast<Scalar>(scale * unit(rng));
    for (Scalar& v : x_r) v = static_cast<Scalar>(scale * unit(rng));
    const Scalar t = it % 50 == 0 ? Scalar(0)
                                  : static_cast<Scalar>(fraction(rng) * Host{}.Horizon());
    typename Host::Output a;
    typename CortexM::Output b;
    std::memset(&a, 0, sizeof a);
    std::memset(&b, 0, sizeof b);
    Host::Evaluate(t, x_o, x_r, &a);
    CortexM::Evaluate(t, x_o, x_r, &b);
    const Scalar* pa = reinterpret_cast<const Scalar*>(&a);
    const Scalar* pb = reinterpret_cast<const Scalar*>(&b);
    for (std::size_t i = 0; i < kValues; ++i) {
      if (std::isnan(pa[i]) && std::isnan(pb[i])) continue;
      ASSERT_EQ(std::memcmp(pa + i, pb + i, sizeof(Scalar)), 0)
          << "output value " << i << " at input " << it << ": host " << pa[i] << ", cortex-m "
          << pb[i];
      ++compared;
    }
  }
  EXPECT_GT(compared, 4000);
}

TEST(CodegenForms, DoubleIntegratorK4CostateDouble) {
  ExpectSameBits<cgf_di_k4_costate_host::Model, cgf_di_k4_costate_cortex_m::Model>(1);
}
TEST(CodegenForms, PendulumK5CostateDouble) {
  ExpectSameBits<cgf_pend_k5_costate_host::Model, cgf_pend_k5_costate_cortex_m::Model>(2);
}
TEST(CodegenForms, VanDerPolK3CostateFloat) {
  ExpectSameBits<cgf_vdp_k3_costate_f_host::Model, cgf_vdp_k3_costate_f_cortex_m::Model>(3);
}
TEST(CodegenForms, VanDerPolK2Float) {
  ExpectSameBits<cgf_vdp_k2_f_host::Model, cgf_vdp_k2_f_cortex_m::Model>(4);
}

}  // namespace
