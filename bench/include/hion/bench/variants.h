// Hion bench — the evaluation variants of vdp-compare measured by inference_bench and counted
// by hion-flop-count, in one place so that both run exactly the same code.
//
//   variant        what it computes                               who needs it
//   k2             x_h, x_h', x_h'' and u_h  (K = k = 2)          the controller (firmware)
//   k2_costate     + λ_h                                           monitoring, PMP checks
//   k3             + x_h''' and u̇_h  (K = k + 1)
//   k3_costate     + λ_h, λ̇_h                                      what training evaluates
//
// Implementations: the template runtime (hion::TMano, any scalar), the generated headers
// (bench/CMakeLists.txt: one per variant and scalar, made by hion_add_controller), and the floor
// (a plain forward pass of the same networks, bench/include/hion/bench/plain_mlp.h).
#ifndef HION_BENCH_VARIANTS_H_
#define HION_BENCH_VARIANTS_H_

#include <array>

#include "hion/bench/plain_mlp.h"
#include "hion/bench/vdp_compare.h"

namespace hion::bench {

/// One evaluation of the template model: Evaluate<K, WithCostate> at `in`.
template <int K, bool WithCostate, class T>
typename VdpModel::PredictionType<T, K> EvaluateTemplate(const VdpModel& model, const T* params,
                                                         const VdpInput& in) {
  const StateVector<T, 2> x_o{{T(in.x_o[0]), T(in.x_o[1])}};
  const ReferenceVector<T, 1> x_r{{T(in.x_r[0])}};
  return model.template Evaluate<K, WithCostate>(params, T(in.t_hat), x_o, x_r);
}

/// One evaluation of a generated header (namespace Gen = Evaluate and Output of the header).
template <class Scalar, class Output, void (*Evaluate)(Scalar, const Scalar*, const Scalar*, Output*)>
Output EvaluateGenerated(const VdpInput& in) {
  const Scalar x_o[2] = {Scalar(in.x_o[0]), Scalar(in.x_o[1])};
  const Scalar x_r[1] = {Scalar(in.x_r[0])};
  Output out;
  Evaluate(Scalar(in.t_hat), x_o, x_r, &out);
  return out;
}

/// The floor: plain forward passes of the state generator (and with `costate` of the co-state
/// generator too, on inputs of its size), values only.
template <bool WithCostate, class T>
std::array<T, 3> EvaluatePlain(const VdpModel& model, const T* params, const VdpInput& in) {
  const int depth = model.state_generator().depth(), blocks = model.state_generator().blocks();
  const T x[4] = {T(in.t_hat), T(in.x_o[0]), T(in.x_o[1]), T(in.x_r[0])};
  T y[1];
  PlainMlpForward<4, 1, 20>(params, depth, blocks, x, y);
  std::array<T, 3> out{{y[0], T(0), T(0)}};
  if constexpr (WithCostate) {
    const T xc[8] = {x[0], x[1], x[2], x[3], y[0], y[0], y[0], y[0]};
    T l[2];
    PlainMlpForward<8, 2, 20>(params + model.costate_offset(), model.costate_generator().depth(),
                              model.costate_generator().blocks(), xc, l);
    out[1] = l[0];
    out[2] = l[1];
  }
  return out;
}

}  // namespace hion::bench

// The generated headers, one per variant and scalar: X(namespace, variant, scalar). The
// namespace is also the CMake target and the header's name (bench/CMakeLists.txt).
#define HION_BENCH_GENERATED_VARIANTS(X)     \
  X(bench_vdp_k2_d, k2, double)              \
  X(bench_vdp_k2_f, k2, float)               \
  X(bench_vdp_k2_costate_d, k2_costate, double) \
  X(bench_vdp_k2_costate_f, k2_costate, float)  \
  X(bench_vdp_k3_d, k3, double)              \
  X(bench_vdp_k3_f, k3, float)               \
  X(bench_vdp_k3_costate_d, k3_costate, double) \
  X(bench_vdp_k3_costate_f, k3_costate, float)

// The template variants: X(variant, K, with co-state).
#define HION_BENCH_TEMPLATE_VARIANTS(X) \
  X(k2, 2, false)                       \
  X(k2_costate, 2, true)                \
  X(k3, 3, false)                       \
  X(k3_costate, 3, true)

#endif  // HION_BENCH_VARIANTS_H_
