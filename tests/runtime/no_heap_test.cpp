// The runtime never touches the heap: every allocation during evaluation is counted (global
// operator new replaced, malloc/calloc/realloc wrapped at link time), and Eigen's own guard is
// armed as a second line.
#define EIGEN_RUNTIME_NO_MALLOC
#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <new>
#include <vector>

#include "hion/cost.h"
#include "hion/ocp/hamiltonian.h"
#include "hion/receding_controller.h"
#include "hion/systems/damped_pendulum.h"
#include "hion/systems/double_integrator.h"
#include "hion/systems/van_der_pol.h"
#include "hion/tmano.h"
#include "hion/tmano_planner.h"
#include "test_support.h"

namespace {
std::atomic<long> g_allocations{0};
void* volatile g_escaped = nullptr;  // keeps the positive control's malloc from being elided
}  // namespace

// Counting replacements of the global allocation functions.
void* operator new(std::size_t n) {
  ++g_allocations;
  if (void* p = std::malloc(n ? n : 1)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t n) { return operator new(n); }
void* operator new(std::size_t n, const std::nothrow_t&) noexcept {
  ++g_allocations;
  return std::malloc(n ? n : 1);
}
void* operator new[](std::size_t n, const std::nothrow_t& t) noexcept { return operator new(n, t); }
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }

// malloc and friends called from this translation unit (Eigen's aligned_malloc included) go
// through these wrappers (-Wl,--wrap=...).
extern "C" {
void* __real_malloc(std::size_t);
void* __real_calloc(std::size_t, std::size_t);
void* __real_realloc(void*, std::size_t);
void* __wrap_malloc(std::size_t n) {
  ++g_allocations;
  return __real_malloc(n);
}
void* __wrap_calloc(std::size_t n, std::size_t s) {
  ++g_allocations;
  return __real_calloc(n, s);
}
void* __wrap_realloc(void* p, std::size_t n) {
  ++g_allocations;
  return __real_realloc(p, n);
}
}

namespace hion {
namespace {

/// Counts the allocations made while running f, with Eigen's heap guard armed.
template <class F>
long AllocationsDuring(F&& f) {
  Eigen::internal::set_is_malloc_allowed(false);
  const long before = g_allocations.load();
  f();
  const long after = g_allocations.load();
  Eigen::internal::set_is_malloc_allowed(true);
  return after - before;
}

// The counter must see an allocation, or a zero below would prove nothing.
TEST(NoHeapTest, CounterSeesAllocations) {
  EXPECT_GE(AllocationsDuring([] {
              std::vector<int> v(100);
              v[3] = 1;
              volatile int* keep = v.data();
              (void)keep;
            }),
            1);
  EXPECT_GE(AllocationsDuring([] { g_escaped = std::malloc(64); }), 1);
  std::free(g_escaped);
}

template <class System, class T>
void EvaluateEverything(const TMano<System>& model, const std::vector<T>& params, double* sink) {
  const StateVector<T, 2> x_o{T(1.25), T(-0.5)};
  const ReferenceVector<T, 1> x_r{T(-0.75)};
  const auto a = model.template Evaluate<2, false>(params.data(), T(0.3), x_o, x_r);
  const auto b = model.template Evaluate<3, true>(params.data(), T(1.7), x_o, x_r);
  const auto c = model.template Evaluate<5, true>(params.data(), T(2.4), x_o, x_r);
  *sink += static_cast<double>(a.Control()[0] + b.Costate()[1] + c.primitive[0][5]);
}

template <class System>
class NoHeapTest : public ::testing::Test {};
using Systems = ::testing::Types<DoubleIntegrator, VanDerPol, DampedPendulum>;
TYPED_TEST_SUITE(NoHeapTest, Systems);

TYPED_TEST(NoHeapTest, ModelEvaluationAllocatesNothing) {
  using Model = TMano<TypeParam>;
  const Model model(TypeParam{}, {0}, typename Model::StateGenerator(),
                    typename Model::CostateGenerator());
  const std::vector<double> params = testing::RandomParams(model, 1);
  const std::vector<float> paramsf(params.begin(), params.end());
  double sink = 0.0;
  EXPECT_EQ(AllocationsDuring([&] { EvaluateEverything(model, params, &sink); }), 0);
  EXPECT_EQ(AllocationsDuring([&] { EvaluateEverything(model, paramsf, &sink); }), 0);
  EXPECT_TRUE(std::isfinite(sink));
}

TYPED_TEST(NoHeapTest, RecedingControllerAllocatesNothing) {
  using Model = TMano<TypeParam>;
  const Model model(TypeParam{}, {0}, typename Model::StateGenerator(),
                    typename Model::CostateGenerator());
  const std::vector<double> paramsd = testing::RandomParams(model, 2);
  const std::vector<float> params(paramsd.begin(), paramsd.end());
  double sink = 0.0;
  std::uint32_t seen = 0;
  EXPECT_EQ(AllocationsDuring([&] {
              // A tick hold and a narrow band of limits, which nearly every command leaves:
              // saturation re-plans through the plant model (Rk4Step) too.
              ControllerOptions<float, TypeParam::kStates, TypeParam::kControls> options(1e-3f);
              options.u_min.fill(0.01f);
              options.u_max.fill(0.02f);
              RecedingController<TManoPlanner<Model, float>, TypeParam> c(
                  {&model, params.data(), 2.5f}, TypeParam{}, options);
              c.SetReference({0.5f}, 0.0f);
              c.Observe({1.0f, 0.0f}, 0.0f);
              std::array<float, 1> u;
              for (int tick = 0; tick < 6000; ++tick) {  // 6 s at 1 kHz: crosses the horizon
                seen |= c.Command(0.001f * static_cast<float>(tick), &u);
                sink += u[0];
              }
              c.SetReference({-0.5f}, 6.0f);
            }),
            0);
  EXPECT_TRUE(std::isfinite(sink));
  EXPECT_TRUE(seen & kStatusSaturated) << "the limits never bit: the re-plan went untested";
}

TYPED_TEST(NoHeapTest, HamiltonianGradientsAllocateNothing) {
  const TypeParam system{};
  const SecondOrderCost cost = TrackingAndSpeedCost();
  double sink = 0.0;
  EXPECT_EQ(AllocationsDuring([&] {
              const auto g = ocp::HamiltonianGradients(system, cost, 0.0, {1.0, 2.0}, {0.5}, {0.1},
                                                  {0.3, 0.4});
              sink += g.dx[0] + g.du[0];
            }),
            0);
  EXPECT_TRUE(std::isfinite(sink));
}

}  // namespace
}  // namespace hion
