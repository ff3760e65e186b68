// Hion — the T-mano forward pass (paper §3.2).
//
//   inputs   t̂ (elapsed time since the observation), x_o (observed state), x_r (reference)
//   stage 0  invariant mask: primitives the dynamics do not depend on are shifted to 0
//   stage 1  state generator N(t̂, x̄_o, x̄_r), an MLP with one output per primitive
//   stage 2  Taylor operator  q(t̂) = sum_{n<k} q_o^(n) t̂^n / n!  +  N(t̂) t̂^k,  shifted back
//   stage 3  control definition  u = F_u(q, q', ..., q^(k))  (the ODE solved for u)
//   stage 4  co-state generator  lambda = MLP(t̂, x̄_o, x̄_r, x̄_h, x_h^(k), u_h)
//
// Everything is evaluated in Taylor arithmetic in t̂, so one pass yields the predicted state with
// its time derivatives up to order K, the control with derivatives up to K - k, and the co-state
// with derivatives up to K - k. K = k is what a controller needs; the trainer uses K = k + 1 for
// the co-state equation (lambda' needs u', which needs q^(k+1)).
//
// Why the co-state generator sees the masked frame: with the mask on, a shift of the invariant
// primitive and its reference leaves the problem unchanged (given a cost that is shift-invariant,
// QuadraticCost::IsShiftInvariant), so its co-state is unchanged too; feeding the network the
// shifted values makes that hold exactly for any weights, as the Taylor operator does for x_h.
//
// Header-only, no heap (for fixed widths), no exceptions, no RTTI.
#ifndef HION_TMANO_H_
#define HION_TMANO_H_

#include <array>

#include "hion/mlp.h"
#include "hion/scalar.h"
#include "hion/system.h"
#include "hion/taylor.h"

namespace hion {

/// The Taylor operator (paper Eq. 9): the series in t̂ of
///   sum_{n<Order} observed[n] t̂^n / n!  +  higher(t̂) t̂^Order,
/// which equals observed[n] in its n-th derivative at t̂ = 0 for any `higher` (the initial
/// condition holds exactly, whatever the weights). Note the division by n!: the reference
/// implementation multiplies, which is wrong for n >= 2.
template <int Order, class T, int K>
Taylor<T, K> TaylorOperator(const T& t, const std::array<T, Order>& observed,
                            const Taylor<T, K>& higher) {
  Taylor<T, K> q = higher * TimePower<T, K>(t, Order);
  T inverse_factorial = Constant<T>(1);
  for (int n = 0; n < Order; ++n) {
    if (n > 1) inverse_factorial /= Constant<T>(n);
    q += TimePower<T, K>(t, n) * (observed[n] * inverse_factorial);
  }
  return q;
}

/// The series of the d-th derivative of q, truncated to degree D (D + d <= K).
template <int D, class T, int K>
Taylor<T, D> DerivativeSeries(const Taylor<T, K>& q, int d) {
  Taylor<T, D> r;
  for (int m = 0; m <= D; ++m) {
    double factor = 1.0;  // (m+1)(m+2)...(m+d)
    for (int j = 1; j <= d; ++j) factor *= m + j;
    r.c[m] = Constant<T>(factor) * q.c[m + d];
  }
  return r;
}

/// What T-mano predicts at one elapsed time t̂, as Taylor series in t̂.
///
/// P primitives of ODE order k (N = P k states), M controls; the state series has degree K, the
/// control and co-state series degree K - k.
template <class T, int P, int N, int M, int K>
struct Prediction {
  static constexpr int kOrder = N / P;
  static constexpr int kControlDegree = K - kOrder;

  /// q_i(t̂ + e): the predicted primitive states.
  std::array<Taylor<T, K>, P> primitive;
  /// u_h(t̂ + e).
  std::array<Taylor<T, kControlDegree>, M> control;
  /// lambda_h(t̂ + e); zero unless the co-state was requested.
  std::array<Taylor<T, kControlDegree>, N> costate;

  /// The predicted first-order state x_h(t̂) (derivative-major).
  StateVector<T, N> State() const {
    StateVector<T, N> x;
    for (int d = 0; d < kOrder; ++d)
      for (int i = 0; i < P; ++i) x[d * P + i] = primitive[i].derivative(d);
    return x;
  }
  /// The predicted control u_h(t̂).
  ControlVector<T, M> Control() const {
    ControlVector<T, M> u;
    for (int c = 0; c < M; ++c) u[c] = control[c].c[0];
    return u;
  }
  /// The predicted co-state lambda_h(t̂).
  StateVector<T, N> Costate() const {
    StateVector<T, N> l;
    for (int i = 0; i < N; ++i) l[i] = costate[i].c[0];
    return l;
  }
};

/// A T-mano model of `System` with R referenced states and generator networks of width `Width`.
///
/// The model holds the architecture, not the weights: Evaluate() reads all parameters from one
/// flat array, the state generator's first (see Mlp for the layout), then the co-state
/// generator's, so the same object serves float and double firmware, and ceres::Jet training.
template <class System, int R = 1, int Width = 20>
class TMano {
 public:
  static constexpr int kPrimitives = System::kPrimitives;
  static constexpr int kOrder = System::kOrder;
  static constexpr int kStates = System::kStates;
  static constexpr int kControls = System::kControls;
  static constexpr int kReferenced = R;
  static_assert(kStates == kPrimitives * kOrder, "state size must be primitives x order");

  /// Inputs [t̂, x̄_o, x̄_r].
  using StateGenerator = Mlp<1 + kStates + R, kPrimitives, Width>;
  /// Inputs [t̂, x̄_o, x̄_r, x̄_h, x_h^(k), u_h].
  using CostateGenerator =
      Mlp<1 + kStates + R + kStates + kPrimitives + kControls, kStates, Width>;

  template <class T, int K>
  using PredictionType = Prediction<T, kPrimitives, kStates, kControls, K>;

  /// `invariant` defaults to the system's own mask; it may only switch primitives off.
  TMano(const System& system, const ReferencedStates<R>& referenced,
        const StateGenerator& state_generator, const CostateGenerator& costate_generator,
        const std::array<bool, kPrimitives>& invariant = System::kInvariant)
      : system_(system),
        referenced_(referenced),
        state_generator_(state_generator),
        costate_generator_(costate_generator),
        invariant_(invariant) {
    for (int i = 0; i < kPrimitives; ++i) invariant_[i] = invariant_[i] && System::kInvariant[i];
  }

  const System& system() const { return system_; }
  const ReferencedStates<R>& referenced() const { return referenced_; }
  const StateGenerator& state_generator() const { return state_generator_; }
  const CostateGenerator& costate_generator() const { return costate_generator_; }
  const std::array<bool, kPrimitives>& invariant() const { return invariant_; }

  int num_params() const { return state_generator_.num_params() + costate_generator_.num_params(); }
  /// Offset of the co-state generator's parameters in the flat array.
  int costate_offset() const { return state_generator_.num_params(); }

  /// The inputs in the frame of the invariant mask (stage 0).
  template <class T>
  struct MaskedInputs {
    std::array<T, kPrimitives> shift;           ///< subtracted from invariant primitives
    StateVector<T, kStates> observed;           ///< x̄_o
    ReferenceVector<T, R> reference;            ///< x̄_r
  };

  /// Evaluates the model at elapsed time t_hat from observation x_o towards reference x_r.
  ///
  /// K >= k is the degree of the state series; WithCostate = false skips stage 4 (a controller
  /// that only needs u_h and x_h).
  template <int K, bool WithCostate = true, class T>
  PredictionType<T, K> Evaluate(const T* params, const T& t_hat,
                                const StateVector<T, kStates>& x_o,
                                const ReferenceVector<T, R>& x_r) const {
    static_assert(K >= kOrder, "the control needs the state series to degree k");
    constexpr int KU = K - kOrder;
    const MaskedInputs<T> masked = Mask(x_o, x_r);
    const SeriesMatrix<T, kPrimitives, K> generated =
        state_generator_.template Forward<K>(params, StateGeneratorInput<K>(t_hat, masked));
    PredictionType<T, K> out;
    std::array<Taylor<T, K>, kPrimitives> q_masked;
    PredictStateAndControl(t_hat, masked, generated, &out, &q_masked);
    if constexpr (WithCostate) {
      const SeriesMatrix<T, kStates, KU> lambda = costate_generator_.template Forward<KU>(
          params + costate_offset(), CostateGeneratorInput(t_hat, masked, q_masked, out.control));
      SetCostate(lambda, &out);
    }
    return out;
  }

  // The stages of Evaluate(), public so that the trainer's reverse pass can run the networks
  // itself and differentiate only what lies between them.

  /// Stage 0: invariant mask. x_o[i] - x_o[i] is exactly 0, so the restore is exact too.
  template <class T>
  MaskedInputs<T> Mask(const StateVector<T, kStates>& x_o,
                       const ReferenceVector<T, R>& x_r) const {
    MaskedInputs<T> m;
    for (int i = 0; i < kPrimitives; ++i)
      m.shift[i] = invariant_[i] ? x_o[i] : Constant<T>(0);
    m.observed = x_o;
    for (int i = 0; i < kPrimitives; ++i) m.observed[i] -= m.shift[i];
    m.reference = x_r;
    for (int j = 0; j < R; ++j)
      if (referenced_[j] < kPrimitives) m.reference[j] -= m.shift[referenced_[j]];
    return m;
  }

  /// Stage 1 input: the series (t̂ + e, x̄_o, x̄_r).
  template <int K, class T>
  SeriesMatrix<T, StateGenerator::kIn, K> StateGeneratorInput(
      const T& t_hat, const MaskedInputs<T>& masked) const {
    SeriesMatrix<T, StateGenerator::kIn, K> in = SeriesMatrix<T, StateGenerator::kIn, K>::Zero();
    in(0, 0) = t_hat;
    if constexpr (K >= 1) in(0, 1) = Constant<T>(1);
    for (int i = 0; i < kStates; ++i) in(1 + i, 0) = masked.observed[i];
    for (int j = 0; j < R; ++j) in(1 + kStates + j, 0) = masked.reference[j];
    return in;
  }

  /// Stages 2 and 3: the Taylor operator on the generated series (masked frame, then shifted
  /// back) and the control definition u = F_u(q, q', ..., q^(k)) as degree K - k series.
  template <int K, class T>
  void PredictStateAndControl(const T& t_hat, const MaskedInputs<T>& masked,
                              const SeriesMatrix<T, kPrimitives, K>& generated,
                              PredictionType<T, K>* out,
                              std::array<Taylor<T, K>, kPrimitives>* q_masked) const {
    constexpr int KU = K - kOrder;
    for (int i = 0; i < kPrimitives; ++i) {
      std::array<T, kOrder> observed;
      for (int d = 0; d < kOrder; ++d) observed[d] = masked.observed[d * kPrimitives + i];
      Taylor<T, K> higher;
      for (int m = 0; m <= K; ++m) higher.c[m] = generated(i, m);
      (*q_masked)[i] = TaylorOperator<kOrder>(t_hat, observed, higher);
      out->primitive[i] = (*q_masked)[i] + masked.shift[i];
    }
    DerivativeVector<Taylor<T, KU>, kPrimitives, kOrder> xbar;
    for (int d = 0; d <= kOrder; ++d)
      for (int i = 0; i < kPrimitives; ++i)
        xbar[d * kPrimitives + i] = DerivativeSeries<KU>(out->primitive[i], d);
    out->control = system_.Control(Taylor<T, KU>::Variable(t_hat), xbar);
  }

  /// Stage 4 input: [t̂, x̄_o, x̄_r, x̄_h, x_h^(k), u_h] in the masked frame, degree K - k.
  template <int K, int KU, class T>
  SeriesMatrix<T, CostateGenerator::kIn, KU> CostateGeneratorInput(
      const T& t_hat, const MaskedInputs<T>& masked,
      const std::array<Taylor<T, K>, kPrimitives>& q_masked,
      const std::array<Taylor<T, KU>, kControls>& control) const {
    constexpr int kIn = CostateGenerator::kIn;
    SeriesMatrix<T, kIn, KU> in = SeriesMatrix<T, kIn, KU>::Zero();
    in(0, 0) = t_hat;
    if constexpr (KU >= 1) in(0, 1) = Constant<T>(1);
    for (int i = 0; i < kStates; ++i) in(1 + i, 0) = masked.observed[i];
    for (int j = 0; j < R; ++j) in(1 + kStates + j, 0) = masked.reference[j];
    int row = 1 + kStates + R;
    for (int d = 0; d <= kOrder; ++d) {
      for (int i = 0; i < kPrimitives; ++i, ++row) {
        const Taylor<T, KU> s = DerivativeSeries<KU>(q_masked[i], d);
        for (int m = 0; m <= KU; ++m) in(row, m) = s.c[m];
      }
    }
    for (int c = 0; c < kControls; ++c, ++row)
      for (int m = 0; m <= KU; ++m) in(row, m) = control[c].c[m];
    return in;
  }

  /// Stores the co-state generator's output series in the prediction.
  template <int K, class T>
  static void SetCostate(const SeriesMatrix<T, kStates, K - kOrder>& lambda,
                         PredictionType<T, K>* out) {
    for (int i = 0; i < kStates; ++i)
      for (int m = 0; m <= K - kOrder; ++m) out->costate[i].c[m] = lambda(i, m);
  }

 private:
  System system_;
  ReferencedStates<R> referenced_;
  StateGenerator state_generator_;
  CostateGenerator costate_generator_;
  std::array<bool, kPrimitives> invariant_;
};

}  // namespace hion

#endif  // HION_TMANO_H_
