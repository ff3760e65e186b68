// Hion — on-target smoke test of the header-only runtime, in float.
//
// One source, two builds: bare metal for Cortex-M4F / Cortex-M7 (QEMU, semihosting) and the host.
// Both print the same lines, "<name> <value>", which the CTest compares to ~1e-4 relative
// (toolchains/tools/compare_outputs.cpp); lines starting with '#' (costs, stack) are not compared.
// Each build also checks itself against independent oracles and exits non-zero on a failure:
//   - Taylor<float, 4> rules against closed-form series of exp, log, sin, cos, 1/(2+t), t^3;
//   - TMano<VanDerPol> (width 20, deterministic weights from hion::InitializeUniform into a static
//     array, no heap): x_h(0) = x_o exactly, the ODE q'' = mu (1 - q^2) q' - q + u_h holds for the
//     predicted series, every output finite, the control-only pass agrees with the full one;
//   - on the target: the heap is never touched (sbrk(0) unchanged), so nothing allocates.
// Output goes through write(1, ...) with a local float formatter: no stdio buffers, no printf.
#include <unistd.h>

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>

#include "hion/initialization.h"
#include "hion/systems/van_der_pol.h"
#include "hion/taylor.h"
#include "hion/tmano.h"
#include "hion_target.h"

#if HION_ON_TARGET
// newlib declares it only with GNU/POSIX extensions (-std=gnu++17); librdimon implements it.
extern "C" void* sbrk(std::ptrdiff_t increment);
#endif

namespace {

using Model = hion::TMano<hion::VanDerPol>;  // 1 reference, width 20, depth 2, 1 block

// The flat parameter count of one generator (layout of runtime/include/hion/mlp.h), so that the
// weights can live in a static array; checked against Model::num_params() at run time.
constexpr int GeneratorParams(int in, int out, int width = 20, int depth = 2, int blocks = 1) {
  return (in * width + width) + blocks * depth * (width * width + width) +
         (width * (width / 2) + width / 2) + ((width / 2) * out + out);
}
constexpr int kParams = GeneratorParams(Model::StateGenerator::kIn, Model::StateGenerator::kOut) +
                        GeneratorParams(Model::CostateGenerator::kIn, Model::CostateGenerator::kOut);
float g_params[kParams];

int g_failures = 0;

// ---- output ------------------------------------------------------------------------------------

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

// v with 9 significant digits (enough to identify a float), as d.dddddddde[+-]XX; the same code
// on both builds, so formatting is not what differs.
char* PutFloat(char* p, float v) {
  if (std::isnan(v)) return PutString(p, "nan");
  if (std::signbit(v)) *p++ = '-';
  if (std::isinf(v)) return PutString(p, "inf");
  double a = std::fabs(static_cast<double>(v));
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

void Value(const char* name, int index, float v) {
  char line[96];
  char* p = PutString(line, name);
  if (index >= 0) {
    *p++ = '[';
    p = PutUnsigned(p, static_cast<std::uint64_t>(index));
    *p++ = ']';
  }
  *p++ = ' ';
  p = PutFloat(p, v);
  *p++ = '\n';
  *p = '\0';
  Write(line);
}

template <int K>
void Series(const char* name, const hion::Taylor<float, K>& s) {
  for (int m = 0; m <= K; ++m) Value(name, m, s.c[m]);
}

void Fail(const char* what, float got, float want) {
  char line[160];
  char* p = PutString(line, "# FAIL ");
  p = PutString(p, what);
  p = PutString(p, ": got ");
  p = PutFloat(p, got);
  p = PutString(p, ", want ");
  p = PutFloat(p, want);
  *p++ = '\n';
  *p = '\0';
  Write(line);
  ++g_failures;
}

void Check(const char* what, float got, float want, float rtol, float atol = 0.0f) {
  const float scale = std::fmax(std::fabs(got), std::fabs(want));
  if (!(std::fabs(got - want) <= atol + rtol * scale)) Fail(what, got, want);
}

void Comment(const char* text, std::uint64_t a, const char* unit_a, std::uint64_t b = 0,
             const char* unit_b = nullptr) {
  char line[160];
  char* p = PutString(line, "# ");
  p = PutString(p, text);
  p = PutUnsigned(p, a);
  p = PutString(p, unit_a);
  if (unit_b != nullptr) {
    p = PutUnsigned(p, b);
    p = PutString(p, unit_b);
  }
  *p++ = '\n';
  *p = '\0';
  Write(line);
}

// ---- Taylor arithmetic ---------------------------------------------------------------------------

// Closed-form normalised coefficients c_m = f^(m)(t)/m! of a few functions, in double.
double ExpCoefficient(double t, int m) {
  double f = 1.0;
  for (int j = 2; j <= m; ++j) f *= j;
  return std::exp(t) / f;
}
double LogCoefficient(double t, int m) {  // log(t): (-1)^(m+1) / (m t^m), m >= 1
  return (m % 2 == 1 ? 1.0 : -1.0) / (m * std::pow(t, m));
}
double SinCoefficient(double t, int m, bool cosine) {
  double f = 1.0;
  for (int j = 2; j <= m; ++j) f *= j;
  const int phase = (m + (cosine ? 1 : 0)) % 4;  // sin^(m) = sin(t + m pi/2)
  const double d = phase == 0 ? std::sin(t) : phase == 1 ? std::cos(t)
                   : phase == 2 ? -std::sin(t) : -std::cos(t);
  return d / f;
}

void TaylorSmoke() {
  using S = hion::Taylor<float, 4>;
  constexpr float t0 = 0.5f;
  const S t = S::Variable(t0);
  const S two(2.0f);
  const S e = exp(t), l = log(t), s = sin(t), c = cos(t), q = S(1.0f) / (two + t), p = pow(t, 3);
  const S sg = sigmoid(t), th = tanh(t), si = silu(t);
  const S mix = (exp(-t * t) * sin(3.0f * t) + log(two + t) / (t + 1.0f)) * tanh(t - 0.25f);
  Series("taylor.exp", e);
  Series("taylor.log", l);
  Series("taylor.sin", s);
  Series("taylor.cos", c);
  Series("taylor.reciprocal", q);
  Series("taylor.cube", p);
  Series("taylor.sigmoid", sg);
  Series("taylor.tanh", th);
  Series("taylor.silu", si);
  Series("taylor.mix", mix);
  for (int m = 0; m <= 4; ++m) {
    const double td = t0;
    Check("exp", e.c[m], static_cast<float>(ExpCoefficient(td, m)), 2e-6f);
    if (m >= 1) Check("log", l.c[m], static_cast<float>(LogCoefficient(td, m)), 2e-6f);
    Check("sin", s.c[m], static_cast<float>(SinCoefficient(td, m, false)), 2e-6f, 1e-7f);
    Check("cos", c.c[m], static_cast<float>(SinCoefficient(td, m, true)), 2e-6f, 1e-7f);
    // 1/(2+t) about t0: (-1)^m / (2+t0)^(m+1).
    Check("reciprocal", q.c[m], static_cast<float>((m % 2 ? -1.0 : 1.0) / std::pow(2.0 + td, m + 1)),
          2e-6f);
    // t^3: C(3, m) t0^(3-m).
    const double binom[5] = {1, 3, 3, 1, 0};
    Check("cube", p.c[m], static_cast<float>(binom[m] * (m <= 3 ? std::pow(td, 3 - m) : 0.0)),
          2e-6f);
    // sigmoid' = s(1 - s), tanh = 2 sigmoid(2t) - 1, silu = t sigmoid(t).
    if (m == 1) Check("sigmoid'", sg.c[1], sg.c[0] * (1.0f - sg.c[0]), 2e-6f);
    if (m == 0) Check("tanh", th.c[0], 2.0f * hion::sigmoid(2.0f * t0) - 1.0f, 2e-6f);
    if (m == 0) Check("silu", si.c[0], t0 * sg.c[0], 2e-6f);
  }
}

// ---- T-mano --------------------------------------------------------------------------------------

struct Case {
  float t_hat;
  hion::StateVector<float, 2> x_o;
  hion::ReferenceVector<float, 1> x_r;
};
constexpr Case kCases[] = {
    {0.0f, {{1.0f, 0.0f}}, {{0.0f}}},
    {0.37f, {{1.0f, 0.0f}}, {{-0.5f}}},
    {1.25f, {{-0.3f, 0.8f}}, {{0.75f}}},
    {3.0f, {{0.2f, -1.1f}}, {{1.0f}}},
};

void TManoSmoke(const Model& model) {
  char name[48];
  int index = 0;
  for (const Case& k : kCases) {
    const auto full = model.Evaluate<3>(g_params, k.t_hat, k.x_o, k.x_r);
    const auto lean = model.Evaluate<2, /*WithCostate=*/false>(g_params, k.t_hat, k.x_o, k.x_r);
    char* p = PutString(name, "tmano");
    p = PutUnsigned(p, static_cast<std::uint64_t>(index++));
    char* tail = p;
    *PutString(tail, ".q") = '\0';
    Series(name, full.primitive[0]);
    *PutString(tail, ".u") = '\0';
    Series(name, full.control[0]);
    *PutString(tail, ".lambda0") = '\0';
    Series(name, full.costate[0]);
    *PutString(tail, ".lambda1") = '\0';
    Series(name, full.costate[1]);
    *PutString(tail, ".u_lean") = '\0';
    Value(name, -1, lean.Control()[0]);

    const auto x = full.State();
    const auto u = full.Control();
    for (int i = 0; i < 2; ++i) {
      if (!std::isfinite(x[i]) || !std::isfinite(full.Costate()[i])) Fail("finite", x[i], 0.0f);
    }
    if (!std::isfinite(u[0])) Fail("finite u", u[0], 0.0f);
    if (k.t_hat == 0.0f) {  // the Taylor operator makes x_h(0) = x_o exact, whatever the weights
      if (x[0] != k.x_o[0]) Fail("x_h(0) = x_o", x[0], k.x_o[0]);
      if (x[1] != k.x_o[1]) Fail("x_h'(0) = x_o'", x[1], k.x_o[1]);
    }
    // The control definition: q'' = f_1(x_h, u_h) for the predicted state.
    const auto f = model.system().Dynamics(k.t_hat, x, u);
    Check("ODE q'' = f(x_h, u_h)", full.primitive[0].derivative(2), f[1], 1e-4f, 1e-5f);
    Check("x_h' = f_0", x[1], f[0], 0.0f);
    Check("control-only pass", lean.Control()[0], u[0], 1e-5f, 1e-6f);
  }
}

// Costs of one evaluation in SysTick ticks (target only; 0 on the host).
template <int K, bool WithCostate>
std::uint32_t TicksPerEvaluation(const Model& model, int repetitions) {
  volatile float sink = 0.0f;
  hion_counter_start();
  const std::uint32_t start = hion_counter_read();
  for (int r = 0; r < repetitions; ++r) {
    const float t_hat = 0.01f * static_cast<float>(r);
    const auto out = model.Evaluate<K, WithCostate>(g_params, t_hat, kCases[2].x_o, kCases[2].x_r);
    sink = sink + out.control[0].c[0];
  }
  const std::uint32_t ticks = hion_counter_elapsed(start, hion_counter_read());
  (void)sink;
  return ticks;
}

void ReportCost(const char* what, std::uint32_t ticks, int repetitions) {
  // Under qemu -icount shift=0 one instruction is 1 ns and a SysTick tick 40 ns.
  const std::uint64_t instructions =
      (static_cast<std::uint64_t>(ticks) * HION_NS_PER_TICK + static_cast<std::uint64_t>(repetitions) / 2) /
      static_cast<std::uint64_t>(repetitions);
  char text[96];
  char* p = PutString(text, "cost ");
  p = PutString(p, what);
  *PutString(p, ": ") = '\0';
  Comment(text, instructions, " instructions/evaluation (qemu -icount shift=0), ", ticks,
          " SysTick ticks in total");
}

}  // namespace

int main() {
#if HION_ON_TARGET
  void* const heap_at_start = sbrk(0);
#endif
  Write(HION_ON_TARGET ? "# hion firmware smoke test (target)\n" : "# hion firmware smoke test (host)\n");

  TaylorSmoke();

  const Model model(hion::VanDerPol{}, /*referenced=*/{0}, Model::StateGenerator(),
                    Model::CostateGenerator());
  if (model.num_params() != kParams) {
    Fail("parameter count", static_cast<float>(model.num_params()), static_cast<float>(kParams));
    return 2;
  }
  hion::InitializeUniform(model.state_generator(), 20240601u, g_params);
  hion::InitializeUniform(model.costate_generator(), 20240602u, g_params + model.costate_offset());
  Value("weights.first", -1, g_params[0]);
  Value("weights.last", -1, g_params[kParams - 1]);

  TManoSmoke(model);

  constexpr int kRepetitions = 20;
  ReportCost("Evaluate<2, no costate> (u_h, x_h)", TicksPerEvaluation<2, false>(model, kRepetitions),
             kRepetitions);
  ReportCost("Evaluate<3, costate> (u_h, u_h', x_h, lambda_h)",
             TicksPerEvaluation<3, true>(model, kRepetitions), kRepetitions);
  Comment("parameters: ", static_cast<std::uint64_t>(kParams), " floats");
#if HION_ON_TARGET
  Comment("stack high-water mark: ", hion_stack_used(), " bytes of ", hion_stack_size(),
          " bytes");
  if (sbrk(0) != heap_at_start) {
    Write("# FAIL the heap was used (something called malloc)\n");
    ++g_failures;
  } else {
    Write("# heap untouched\n");
  }
#endif
  if (g_failures != 0) {
    Comment("failures: ", static_cast<std::uint64_t>(g_failures), "");
    return 1;
  }
  Write("# all checks passed\n");
  return 0;
}
