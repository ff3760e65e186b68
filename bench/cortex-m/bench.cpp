// Hion — Cortex-M benchmark of one controller evaluation (issue #7; bench/README.md, "Cortex-M").
//
// One source, one image per variant (CMakeLists.txt: HION_BENCH_<VARIANT>), and the same source
// on the host. It evaluates the vdp-compare controller HION_BENCH_EVALUATIONS times at inputs
// spread over the horizon and the training box, timed with the SysTick counter of hion_target.h:
// under `qemu-system-arm -icount shift=0` a tick is exactly 40 instructions, so
// instructions = ticks x 40, to +-40 over the whole run (+-40/N per evaluation). It prints
//   - result lines (`sample<i>.<output> <value>`, `checksum <value>`): what was evaluated, the
//     same on the host and the target (CTest compares both to 1e-4);
//   - `# key value` lines, the measurements (not compared): evaluations, ticks, instructions,
//     stack of one evaluation (the stack below the caller repainted, the high-water mark read
//     after one call), the main stack's high-water mark and size.
// The evaluation sits behind hion_bench_evaluate() (extern "C", not inlined), so every image
// times the same call and the worst-case stack report can start from it (run.sh). The variant
// `none` evaluates nothing: its count is the loop and call overhead, its sizes the harness.
// No printf: output goes through write(1, ...) with a local formatter, so no stdio buffer on the
// heap and no float printf in flash.
#include <unistd.h>

#include <array>
#include <cstddef>
#include <cstdint>
#include <cstring>

#include "hion_target.h"

#if defined(HION_BENCH_GENERATED_TICK) || defined(HION_BENCH_TEMPLATE_TICK)
#include "bench_tick.hpp"
namespace gen = bench_tick;
#define HION_BENCH_FULL 0
#elif defined(HION_BENCH_GENERATED_FULL) || defined(HION_BENCH_TEMPLATE_FULL)
#include "bench_full.hpp"
namespace gen = bench_full;
#define HION_BENCH_FULL 1
#elif defined(HION_BENCH_NONE)
#define HION_BENCH_FULL 0
#else
#error "define one of HION_BENCH_NONE, _GENERATED_TICK, _GENERATED_FULL, _TEMPLATE_TICK, _TEMPLATE_FULL"
#endif

#if defined(HION_BENCH_TEMPLATE_TICK) || defined(HION_BENCH_TEMPLATE_FULL)
#define HION_BENCH_TEMPLATE 1
#include "hion/systems/van_der_pol.h"
#include "hion/tmano.h"
#else
#define HION_BENCH_TEMPLATE 0
#endif

#ifndef HION_BENCH_EVALUATIONS
#define HION_BENCH_EVALUATIONS 1000
#endif

#if defined(__GNUC__) && !defined(__clang__)
#define HION_BENCH_NOINLINE __attribute__((noinline, noipa))
#else
#define HION_BENCH_NOINLINE __attribute__((noinline))
#endif

namespace {

// Results of one evaluation: u_h, x_h (q, q'); with the full variant also u_h', q''', lambda_h.
constexpr int kResults = HION_BENCH_FULL ? 7 : 3;
const char* const kResultNames[7] = {"u", "q", "dq", "du", "d3q", "lambda0", "lambda1"};

#if HION_BENCH_TEMPLATE
using Model = hion::TMano<hion::VanDerPol>;  // 1 reference, width 20, depth 2, 1 block
constexpr int kDegree = HION_BENCH_FULL ? 3 : 2;

// The template runtime reads one flat parameter array (runtime/include/hion/mlp.h: per layer the
// weights out x in, row-major, then the bias; state generator first). The generated header holds
// the same numbers per layer (rounded once to float), so the array is put together from them at
// compile time: read-only data in flash, as in the generated header.
template <std::size_t... M>
constexpr std::array<float, (M + ... + 0)> Concat(const float (&... parts)[M]) {
  std::array<float, (M + ... + 0)> out{};
  std::size_t i = 0;
  const auto append = [&](const float* p, std::size_t n) {
    for (std::size_t j = 0; j < n; ++j) out[i++] = p[j];
  };
  (append(parts, M), ...);
  return out;
}
namespace d = gen::detail;
static_assert(gen::kStateGeneratorNetwork[0] == 20 && gen::kStateGeneratorNetwork[1] == 2 &&
                  gen::kStateGeneratorNetwork[2] == 1,
              "the template instantiation below assumes width 20, depth 2, 1 block");
#if HION_BENCH_FULL
constexpr auto kParams =
    Concat(d::kStateW0, d::kStateB0, d::kStateW1, d::kStateB1, d::kStateW2, d::kStateB2,
           d::kStateW3, d::kStateB3, d::kStateW4, d::kStateB4, d::kCostateW0, d::kCostateB0,
           d::kCostateW1, d::kCostateB1, d::kCostateW2, d::kCostateB2, d::kCostateW3,
           d::kCostateB3, d::kCostateW4, d::kCostateB4);
static_assert(kParams.size() ==
              static_cast<std::size_t>(gen::kStateGeneratorNetwork[3] + gen::kCostateGeneratorNetwork[3]));
#else
constexpr auto kParams = Concat(d::kStateW0, d::kStateB0, d::kStateW1, d::kStateB1, d::kStateW2,
                                d::kStateB2, d::kStateW3, d::kStateB3, d::kStateW4, d::kStateB4);
static_assert(kParams.size() == static_cast<std::size_t>(gen::kStateGeneratorNetwork[3]));
#endif

hion::VanDerPol System() {
  hion::VanDerPol system;
  system.mu = gen::kConstants[0].value;  // the file's mu
  return system;
}
const Model g_model(System(), /*referenced=*/{gen::kReferencedStates[0]}, Model::StateGenerator(),
                    Model::CostateGenerator(), gen::kInvariant);
#endif

}  // namespace

/// One evaluation of the controller: the call every image times.
extern "C" HION_BENCH_NOINLINE void hion_bench_evaluate(float t_hat, const float* x_o,
                                                        const float* x_r, float* r) {
#if HION_BENCH_TEMPLATE
  const auto p = g_model.Evaluate<kDegree, /*WithCostate=*/HION_BENCH_FULL != 0>(
      kParams.data(), t_hat, hion::StateVector<float, 2>{{x_o[0], x_o[1]}},
      hion::ReferenceVector<float, 1>{{x_r[0]}});
  r[0] = p.control[0].c[0];
  r[1] = p.primitive[0].c[0];
  r[2] = p.primitive[0].derivative(1);
#if HION_BENCH_FULL
  r[3] = p.control[0].derivative(1);
  r[4] = p.primitive[0].derivative(3);
  r[5] = p.Costate()[0];
  r[6] = p.Costate()[1];
#endif
#elif defined(HION_BENCH_NONE)
  (void)t_hat, (void)x_o, (void)x_r;
  for (int i = 0; i < kResults; ++i) r[i] = 0.0f;
#else
  gen::Output out;
  gen::Evaluate(t_hat, x_o, x_r, &out);
  r[0] = out.control[0][0];
  r[1] = out.state[0];
  r[2] = out.state[1];
#if HION_BENCH_FULL
  r[3] = out.control[1][0];
  r[4] = out.state_derivative[3][0];
  r[5] = out.costate[0][0];
  r[6] = out.costate[0][1];
#endif
#endif
}

namespace {

// Inputs inside vdp-compare's training box (q ~ U[-5, 5], q' ~ N(0, 1), x_r = q + N(0, 1)).
struct Case {
  float x_o[2];
  float x_r[1];
};
constexpr Case kCases[] = {
    {{1.0f, 0.0f}, {0.0f}},     {{1.0f, 0.0f}, {-0.5f}},  {{-0.3f, 0.8f}, {0.75f}},
    {{0.2f, -1.1f}, {1.0f}},    {{-2.5f, 0.4f}, {-1.8f}}, {{3.5f, -0.6f}, {4.2f}},
    {{-4.2f, 1.3f}, {-3.9f}},   {{0.6f, 1.9f}, {-0.2f}},
};
constexpr int kNumCases = static_cast<int>(sizeof kCases / sizeof kCases[0]);
constexpr float kHorizon = 2.5f;  // vdp-compare's t_f

// ---- output (no stdio) -------------------------------------------------------------------------

void Write(const char* s) {
  std::size_t n = std::strlen(s);
  while (n > 0) {
    const ssize_t w = write(1, s, n);
    if (w <= 0) return;
    s += w;
    n -= static_cast<std::size_t>(w);
  }
}

char* PutString(char* p, const char* s) {
  while (*s) *p++ = *s++;
  return p;
}

char* PutUnsigned(char* p, std::uint64_t v, int min_digits = 1) {
  char digits[20];
  int n = 0;
  do {
    digits[n++] = static_cast<char>('0' + static_cast<int>(v % 10));
    v /= 10;
  } while (v != 0 || n < min_digits);
  while (n > 0) *p++ = digits[--n];
  return p;
}

// v with 9 significant digits (enough to identify a float), d.dddddddde[+-]XX, the same code on
// both builds.
char* PutFloat(char* p, float v) {
  if (v != v) return PutString(p, "nan");
  if (v < 0.0f) *p++ = '-';
  double a = v < 0.0f ? -static_cast<double>(v) : static_cast<double>(v);
  if (a > 3.5e38) return PutString(p, "inf");
  int e = 0;
  if (a != 0.0) {
    while (a >= 10.0) a /= 10.0, ++e;
    while (a < 1.0) a *= 10.0, --e;
  }
  auto digits = static_cast<std::uint64_t>(a * 1e8 + 0.5);
  if (digits >= 1000000000u) digits /= 10, ++e;
  char m[16];
  char* end = PutUnsigned(m, digits, 9);
  *p++ = m[0];
  *p++ = '.';
  for (const char* q = m + 1; q < end; ++q) *p++ = *q;
  *p++ = 'e';
  *p++ = e < 0 ? '-' : '+';
  return PutUnsigned(p, static_cast<std::uint64_t>(e < 0 ? -e : e), 2);
}

void Value(const char* name, float v) {
  char line[96];
  char* p = PutString(line, name);
  *p++ = ' ';
  p = PutFloat(p, v);
  *p++ = '\n';
  *p = '\0';
  Write(line);
}

void Measurement(const char* key, std::uint64_t v) {
  char line[96];
  char* p = PutString(line, "# ");
  p = PutString(p, key);
  *p++ = ' ';
  p = PutUnsigned(p, v);
  *p++ = '\n';
  *p = '\0';
  Write(line);
}

void Text(const char* key, const char* value) {
  char line[96];
  char* p = PutString(line, "# ");
  p = PutString(p, key);
  *p++ = ' ';
  p = PutString(p, value);
  *p++ = '\n';
  *p = '\0';
  Write(line);
}

// ---- measurements --------------------------------------------------------------------------

// Times `evaluations` calls; returns SysTick ticks. The 24-bit counter is read every 16 calls
// (a few instructions each) and the differences summed, so any number of evaluations fits.
HION_BENCH_NOINLINE std::uint64_t TimeEvaluations(int evaluations, float* checksum) {
  float r[kResults];
  float sum = 0.0f;
  const float dt = kHorizon / static_cast<float>(evaluations);
  std::uint64_t ticks = 0;
  hion_counter_start();
  std::uint32_t last = hion_counter_read();
  for (int i = 0; i < evaluations; ++i) {
    const Case& c = kCases[i % kNumCases];
    hion_bench_evaluate(dt * static_cast<float>(i), c.x_o, c.x_r, r);
    sum += r[0];
    if ((i & 15) == 15 || i + 1 == evaluations) {
      const std::uint32_t now = hion_counter_read();
      ticks += hion_counter_elapsed(last, now);
      last = now;
    }
  }
  *checksum = sum;
  return ticks;
}

#if HION_ON_TARGET
extern "C" std::uint32_t __stack_limit__[];
constexpr std::uint32_t kPaint = 0x57AC57ACu;  // startup.c's pattern, so hion_stack_used() still works

// Stack of one hion_bench_evaluate() call: the free stack below this frame is painted again, the
// call made, and the lowest word written found.
HION_BENCH_NOINLINE std::uint32_t EvaluationStack(float* r) {
  std::uintptr_t sp;
  __asm__ volatile("mov %0, sp" : "=r"(sp));
  volatile std::uint32_t* const limit = __stack_limit__;
  volatile std::uint32_t* const end = reinterpret_cast<volatile std::uint32_t*>(sp & ~std::uintptr_t{7});
  for (volatile std::uint32_t* p = limit; p < end; ++p) *p = kPaint;
  hion_bench_evaluate(1.25f, kCases[2].x_o, kCases[2].x_r, r);
  volatile std::uint32_t* q = limit;
  while (q < end && *q == kPaint) ++q;
  return static_cast<std::uint32_t>(sp - reinterpret_cast<std::uintptr_t>(q));
}
#endif

const char* VariantName() {
#if defined(HION_BENCH_NONE)
  return "none";
#elif defined(HION_BENCH_GENERATED_TICK)
  return "generated_tick";
#elif defined(HION_BENCH_GENERATED_FULL)
  return "generated_full";
#elif defined(HION_BENCH_TEMPLATE_TICK)
  return "template_tick";
#else
  return "template_full";
#endif
}

const char* CoreName() {
#if !HION_ON_TARGET
  return "host";
#elif defined(__ARM_FP) && (__ARM_FP & 8)
  return "cortex-m7";  // FPv5-D16: double precision in hardware
#else
  return "cortex-m4f";
#endif
}

}  // namespace

int main() {
#if HION_ON_TARGET
  const std::uint32_t stack_before = hion_stack_used();  // EvaluationStack() repaints below main
#endif
  Write("# hion Cortex-M benchmark\n");
  Text("variant", VariantName());
  Text("core", CoreName());
#if defined(__OPTIMIZE_SIZE__)
  Text("optimised_for", "size");
#elif defined(__OPTIMIZE__)
  Text("optimised_for", "speed");
#else
  Text("optimised_for", "nothing");
#endif

  // What is evaluated: a few samples, compared with the host build.
  char name[32];
  for (int s = 0; s < kNumCases; ++s) {
    float r[kResults];
    const float t_hat = 0.3f * static_cast<float>(s);
    hion_bench_evaluate(t_hat, kCases[s].x_o, kCases[s].x_r, r);
    for (int k = 0; k < kResults; ++k) {
      char* p = PutString(name, "sample");
      p = PutUnsigned(p, static_cast<std::uint64_t>(s));
      *p++ = '.';
      *PutString(p, kResultNames[k]) = '\0';
      Value(name, r[k]);
    }
  }

#if HION_ON_TARGET
  float r[kResults];
  Measurement("stack_evaluation", EvaluationStack(r));
#endif

  float checksum = 0.0f;
  const int evaluations = HION_BENCH_EVALUATIONS;
  const std::uint64_t ticks = TimeEvaluations(evaluations, &checksum);
  Value("checksum", checksum);
  Measurement("evaluations", static_cast<std::uint64_t>(evaluations));
  Measurement("ticks", ticks);
  Measurement("instructions", ticks * HION_NS_PER_TICK);  // under qemu -icount shift=0, +-40
#if HION_ON_TARGET
  const std::uint32_t stack_after = hion_stack_used();
  Measurement("stack_high_water", stack_after > stack_before ? stack_after : stack_before);
  Measurement("stack_size", hion_stack_size());
#endif
  Write("# done\n");
  return 0;
}
