// Hion — the multi-layer perceptron of T-mano's state and co-state generators.
//
// Topology (the reference implementation's, docs/method.md §2):
//
//   h = SiLU(W_in x + b_in)                                        entry, in -> w
//   repeat `blocks` times:  h = h + F(h),                          residual block
//       F = depth x (Linear(w, w) -> SiLU)
//   h = SiLU(h)
//   h = SiLU(W_e1 h + b_e1)                                        exit, w -> w/2
//   y = W_e2 h + b_e2                                              w/2 -> out
//
// Sizes are in the type (In, Out, Width); depth and blocks are loop counts and stay runtime
// values (they change no type, only the parameter count). Width may be Eigen::Dynamic for host
// code that picks the architecture at run time; fixed widths never touch the heap.
//
// The network is evaluated on a Taylor-coefficient matrix X (rows: inputs, columns: the K+1
// normalised coefficients in the elapsed time). A linear layer acts on every coefficient column
// (the bias on column 0 only); the activation acts on every row as a Taylor series. K = 0 is the
// plain forward pass.
//
// Parameters live outside the network in one flat array (so the trainer can hand Ceres one
// block): for each layer in the order above, the weight matrix row-major (out x in, PyTorch's
// nn.Linear layout) followed by the bias.
//
// Header-only, no heap (for fixed Width), no exceptions, no RTTI.
#ifndef HION_MLP_H_
#define HION_MLP_H_

#include <array>
#include <cstddef>

#include <Eigen/Core>

#include "hion/scalar.h"
#include "hion/taylor.h"

namespace hion {

/// Coefficient matrix of a vector of Taylor series: Rows quantities, K+1 coefficients each.
template <class T, int Rows, int K>
using SeriesMatrix = Eigen::Matrix<T, Rows, K + 1>;

/// A SeriesMatrix with `rows` rows: sized at run time only when the type is dynamic (Eigen reads
/// two integers given to a fixed 2-vector as its coefficients, not as its size).
template <class M>
M MakeSeriesMatrix(Eigen::Index rows) {
  if constexpr (M::RowsAtCompileTime == Eigen::Dynamic) {
    return M(rows, M::ColsAtCompileTime);
  } else {
    return M();
  }
}

namespace internal {
/// Whether SiluRows() works on columns (SiluColumns) for fixed row counts: only where Eigen has
/// SIMD for the scalar (x86 SSE/AVX, NEON, ...). Without SIMD (Cortex-M4F/M7) the row-by-row
/// recurrences are both smaller and faster (measured: bench/README.md).
#ifdef EIGEN_VECTORIZE
inline constexpr bool kSiluByColumns = true;
#else
inline constexpr bool kSiluByColumns = false;
#endif

/// SiluRows() for a fixed number of rows, all rows at once: the same recurrences as
/// hion::silu(Taylor) (taylor.h) in the same order, on columns of coefficients, so that Eigen
/// vectorises them across rows, the exponential included (Eigen's packet exp for float and
/// double, within about an ulp of std::exp). One exp(-|a|) per row gives both sigmoid tails
/// (SigmoidPair).
template <class Derived>
void SiluColumns(Eigen::MatrixBase<Derived>& x) {
  using T = typename Derived::Scalar;
  constexpr int kRows = Derived::RowsAtCompileTime;
  constexpr int K = Derived::ColsAtCompileTime - 1;
  using Column = Eigen::Array<T, kRows, 1>;
  std::array<Column, K + 1> a, s, w;
  for (int m = 0; m <= K; ++m) a[m] = x.col(m).array();
  const Column e = (-a[0].abs()).exp();  // in (0, 1]: cannot overflow
  const Column high = (Column::Constant(Constant<T>(1)) + e).inverse();  // sigmoid(|a|)
  const Column low = e * high;                                          // sigmoid(-|a|)
  const auto positive = a[0] >= Column::Constant(Constant<T>(0));
  s[0] = positive.select(high, low);
  const Column q0 = positive.select(low, high);  // 1 - s_0 without cancellation
  if constexpr (K >= 1) {
    w[0] = s[0] * q0;
    const Column one_minus_2s0 = q0 - s[0];
    for (int m = 1; m <= K; ++m) {
      Column sum = a[1] * w[m - 1];
      for (int j = 2; j <= m; ++j) sum += Constant<T>(j) * a[j] * w[m - j];
      s[m] = sum / Constant<T>(m);
      if (m < K) {
        Column ws = one_minus_2s0 * s[m];
        for (int j = 1; j < m; ++j) ws -= s[j] * s[m - j];
        w[m] = ws;
      }
    }
  }
  for (int m = 0; m <= K; ++m) {  // a * s (Cauchy product)
    Column y = a[0] * s[m];
    for (int j = 1; j <= m; ++j) y += a[j] * s[m - j];
    x.col(m) = y.matrix();
  }
}
}  // namespace internal

/// Applies SiLU to every row of X as a degree-K Taylor series.
template <class Derived>
void SiluRows(Eigen::MatrixBase<Derived>& x) {
  using T = typename Derived::Scalar;
  constexpr int kCols = Derived::ColsAtCompileTime;
  static_assert(kCols != Eigen::Dynamic, "the Taylor degree must be fixed");
  constexpr int K = kCols - 1;
  if constexpr (internal::kSiluByColumns && Derived::RowsAtCompileTime != Eigen::Dynamic) {
    internal::SiluColumns(x);  // fixed widths with SIMD: host evaluation
    return;
  }
  for (Eigen::Index r = 0; r < x.rows(); ++r) {
    if constexpr (K == 0) {
      x(r, 0) = silu(x(r, 0));
    } else {
      Taylor<T, K> a;
      for (int m = 0; m <= K; ++m) a.c[m] = x(r, m);
      const Taylor<T, K> y = silu(a);
      for (int m = 0; m <= K; ++m) x(r, m) = y.c[m];
    }
  }
}

/// The state/co-state generator network: sizes In -> Width -> ... -> Width/2 -> Out.
template <int In, int Out, int Width = 20>
class Mlp {
 public:
  static constexpr int kIn = In;
  static constexpr int kOut = Out;
  static constexpr int kWidth = Width;
  static constexpr int kExitWidth = Width == Eigen::Dynamic ? Eigen::Dynamic : Width / 2;
  static_assert(In > 0 && Out > 0, "network sizes must be positive");
  static_assert(Width == Eigen::Dynamic || Width >= 2, "width must be at least 2");

  /// A fixed-width network with `depth` layers in each of `blocks` residual blocks.
  explicit Mlp(int depth = 2, int blocks = 1) : width_(Width), depth_(depth), blocks_(blocks) {
    static_assert(Width != Eigen::Dynamic, "a dynamic-width network needs its width");
  }
  /// A network whose width is chosen at run time (Width == Eigen::Dynamic, host only).
  Mlp(int width, int depth, int blocks) : width_(width), depth_(depth), blocks_(blocks) {}

  int width() const { return width_; }
  int exit_width() const { return width_ / 2; }
  int depth() const { return depth_; }
  int blocks() const { return blocks_; }

  /// Number of parameters in the flat layout described in the file comment.
  int num_params() const {
    const int w = width_, e = exit_width();
    return (In * w + w) + blocks_ * depth_ * (w * w + w) + (w * e + e) + (e * Out + Out);
  }

  /// Calls visit(out, in) for each linear layer in parameter order (weights out x in, then bias).
  template <class Visitor>
  void ForEachLayer(Visitor&& visit) const {
    visit(width_, In);
    for (int i = 0; i < blocks_ * depth_; ++i) visit(width_, width_);
    visit(exit_width(), width_);
    visit(Out, exit_width());
  }

  /// Evaluates the network on a matrix of Taylor coefficients (K = 0: plain values).
  template <int K, class T>
  SeriesMatrix<T, Out, K> Forward(const T* params, const SeriesMatrix<T, In, K>& x) const {
    NoTape tape;
    return Forward<K>(params, x, tape);
  }

  /// Forward() that reports each step to `tape`, for the trainer's reverse pass:
  ///   tape.Linear(param_offset, input)   before y = W input + b
  ///   tape.Silu(pre_activation)          before the activation is applied in place
  ///   tape.Branch() / tape.Join()        around each residual block (h += block(h))
  /// The topology lives here only; the reverse pass replays what the tape recorded.
  template <int K, class T, class Tape>
  SeriesMatrix<T, Out, K> Forward(const T* params, const SeriesMatrix<T, In, K>& x,
                                  Tape& tape) const {
    const T* p = params;
    using Hidden = SeriesMatrix<T, Width, K>;
    Hidden h = MakeSeriesMatrix<Hidden>(width_);
    tape.Linear(p - params, x);
    Linear(&p, x, &h);
    tape.Silu(h);
    SiluRows(h);
    Hidden f = MakeSeriesMatrix<Hidden>(width_), g = MakeSeriesMatrix<Hidden>(width_);
    for (int b = 0; b < blocks_; ++b) {
      tape.Branch();
      f = h;
      for (int d = 0; d < depth_; ++d) {
        tape.Linear(p - params, f);
        Linear(&p, f, &g);
        tape.Silu(g);
        SiluRows(g);
        f.swap(g);
      }
      h += f;
      tape.Join();
    }
    tape.Silu(h);
    SiluRows(h);
    using Exit = SeriesMatrix<T, kExitWidth, K>;
    Exit e = MakeSeriesMatrix<Exit>(exit_width());
    tape.Linear(p - params, h);
    Linear(&p, h, &e);
    tape.Silu(e);
    SiluRows(e);
    SeriesMatrix<T, Out, K> y;
    tape.Linear(p - params, e);
    Linear(&p, e, &y);
    return y;
  }

  /// The tape of a plain evaluation: records nothing, compiles to nothing.
  struct NoTape {
    template <class M>
    void Linear(std::ptrdiff_t, const M&) {}
    template <class M>
    void Silu(const M&) {}
    void Branch() {}
    void Join() {}
  };

 private:
  /// y = W x + b (b on the value column), reading W and b from *p and advancing *p past them.
  template <class T, int R, int C, int Cols>
  static void Linear(const T** p, const Eigen::Matrix<T, C, Cols>& x,
                     Eigen::Matrix<T, R, Cols>* y) {
    // Row-major storage; a single column is the same in both orders (and Eigen rejects a
    // row-major column vector type).
    constexpr int kOrder = (C == 1 && R != 1) ? Eigen::ColMajor : Eigen::RowMajor;
    const Eigen::Index rows = y->rows(), cols = x.rows();
    Eigen::Map<const Eigen::Matrix<T, R, C, kOrder>> w(*p, rows, cols);
    *p += rows * cols;
    Eigen::Map<const Eigen::Matrix<T, R, 1>> b(*p, rows);
    *p += rows;
    if constexpr (R != Eigen::Dynamic && C != Eigen::Dynamic) {
      // Fixed sizes (firmware, benchmarks): a coefficient-based product, unrolled and
      // vectorised by Eigen; its general GEMM path packs and blocks the operands first, which
      // costs more than the product itself at these sizes.
      y->noalias() = w.lazyProduct(x);
    } else {
      y->noalias() = w * x;
    }
    y->col(0) += b;
  }

  int width_, depth_, blocks_;
};

}  // namespace hion

#endif  // HION_MLP_H_
