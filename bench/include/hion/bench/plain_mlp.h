// Hion bench — the floor: a plain forward pass (values only, no Taylor coefficients) of a
// generator network with the runtime's topology (runtime/include/hion/mlp.h), written as
// straight loops over the same flat parameter array. What an evaluation would cost if T-mano
// needed no time derivatives and no control definition.
#ifndef HION_BENCH_PLAIN_MLP_H_
#define HION_BENCH_PLAIN_MLP_H_

#include "hion/scalar.h"

namespace hion::bench {

/// y = SiLU-MLP(x) for In inputs, width W, `depth` layers per residual block, `blocks` blocks.
template <int In, int Out, int W, class T>
void PlainMlpForward(const T* p, int depth, int blocks, const T (&x)[In], T (&y)[Out]) {
  constexpr int E = W / 2;
  T h[W], f[W], g[W], e[E];
  auto linear = [&p](int out, int in, const T* input, T* output) {
    const T* w = p;
    const T* b = p + out * in;
    for (int r = 0; r < out; ++r) {
      T acc = b[r];
      for (int c = 0; c < in; ++c) acc += w[r * in + c] * input[c];
      output[r] = acc;
    }
    p += out * in + out;
  };
  linear(W, In, x, h);
  for (int r = 0; r < W; ++r) h[r] = silu(h[r]);
  for (int bl = 0; bl < blocks; ++bl) {
    for (int r = 0; r < W; ++r) f[r] = h[r];
    for (int d = 0; d < depth; ++d) {
      linear(W, W, f, g);
      for (int r = 0; r < W; ++r) f[r] = silu(g[r]);
    }
    for (int r = 0; r < W; ++r) h[r] += f[r];
  }
  for (int r = 0; r < W; ++r) h[r] = silu(h[r]);
  linear(E, W, h, e);
  for (int r = 0; r < E; ++r) e[r] = silu(e[r]);
  linear(Out, E, e, y);
}

}  // namespace hion::bench

#endif  // HION_BENCH_PLAIN_MLP_H_
