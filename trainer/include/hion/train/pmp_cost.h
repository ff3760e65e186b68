// Hion trainer — Ceres cost functions of the PMP residuals over a set of collocation points.
//
// Two ways to the same Jacobian, both from ceres::Jet:
//
//  * PmpJetResidual — the oracle: Jets through the whole T-mano forward pass and PmpResiduals
//    (for ceres::DynamicAutoDiffCostFunction). Simple and slow: one pass per stride of weights.
//  * PmpCostFunction — the fast path: the two networks run on doubles with an MlpTape; the
//    residuals are differentiated with Jets only with respect to the networks' output Taylor
//    coefficients (a few dozen), and the tapes' reverse passes carry those derivatives back to
//    the weights. Its Jacobian is held to the oracle's in tests/trainer/pmp_cost_test.cpp.
//
// A PmpCostFunction covers a shard of points. Ceres sums the cost of its residual blocks per
// thread in whatever order its scheduler hands them out; with exactly two blocks that sum is the
// same bit for bit whatever the schedule (a + b == b + a), which is how training stays
// deterministic on two threads. See Trainer.
#ifndef HION_TRAIN_PMP_COST_H_
#define HION_TRAIN_PMP_COST_H_

#include <vector>

#include <ceres/ceres.h>

#include "hion/train/collocation.h"
#include "hion/train/mlp_reverse.h"
#include "hion/train/pmp_residuals.h"

namespace hion::train {

/// PMP residuals of one point as a function of all weights (one parameter block), for
/// ceres::DynamicAutoDiffCostFunction: the Jacobian oracle.
template <class Model, class Cost>
struct PmpJetResidual {
  using Layout = PmpLayout<Model>;
  using Point = CollocationPoint<Model::kStates, Model::kReferenced>;

  const Model* model;
  const Cost* cost;
  PmpScales scales;
  double horizon;
  Point point;
  ControlBox<Model::kControls> box;

  template <class T>
  bool operator()(T const* const* params, T* residuals) const {
    StateVector<T, Model::kStates> x_o;
    ReferenceVector<T, Model::kReferenced> x_r;
    for (int i = 0; i < Model::kStates; ++i) x_o[i] = T(point.x_o[i]);
    for (int j = 0; j < Model::kReferenced; ++j) x_r[j] = T(point.x_r[j]);
    const T t(point.t_hat);
    const auto at_t = model->template Evaluate<Layout::kTransientDegree>(params[0], t, x_o, x_r);
    const auto at_final =
        model->template Evaluate<Layout::kTerminalDegree>(params[0], T(horizon), x_o, x_r);
    PmpResiduals<Model, Cost, T, Layout::kTransientDegree, Layout::kTerminalDegree>(
        *model, *cost, scales.AtPoint(*model, point), t, at_t, at_final, x_r, residuals, box);
    return true;
  }
};

/// The PMP residuals of a shard of points with the fast reverse-pass Jacobian.
template <class Model, class Cost>
class PmpCostFunction final : public ceres::CostFunction {
 public:
  using Layout = PmpLayout<Model>;
  using Point = CollocationPoint<Model::kStates, Model::kReferenced>;

  PmpCostFunction(const Model* model, const Cost* cost, const PmpScales& scales, double horizon,
                  std::vector<Point> points, const ControlBox<Model::kControls>& box = {})
      : model_(model), cost_(cost), scales_(scales), horizon_(horizon),
        points_(std::move(points)), box_(box) {
    set_num_residuals(Layout::kResiduals * static_cast<int>(points_.size()));
    mutable_parameter_block_sizes()->push_back(model_->num_params());
  }

  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override {
    const int params = model_->num_params();
    for (std::size_t i = 0; i < points_.size(); ++i) {
      double* jacobian_rows = nullptr;
      if (jacobians != nullptr && jacobians[0] != nullptr)
        jacobian_rows = jacobians[0] + i * Layout::kResiduals * params;
      if (!EvaluatePoint(points_[i], parameters[0], residuals + i * Layout::kResiduals,
                         jacobian_rows))
        return false;
    }
    return true;
  }

  /// Residuals of one point and, when `jacobian` is not null, their kResiduals x num_params()
  /// row-major Jacobian.
  bool EvaluatePoint(const Point& point, const double* params, double* residuals,
                     double* jacobian) const;

 private:
  static constexpr int P = Model::kPrimitives, N = Model::kStates, R = Model::kReferenced;
  static constexpr int KT = Layout::kTransientDegree, KF = Layout::kTerminalDegree;
  static constexpr int KUT = KT - Model::kOrder, KUF = KF - Model::kOrder;
  static constexpr int S = Layout::kResiduals;
  // Local variables the Jets differentiate with respect to: state-generator output coefficients
  // at t̂ and t_f, co-state-generator output coefficients at t̂ and t_f.
  static constexpr int kGt = 0, kLt = kGt + P * (KT + 1), kGf = kLt + N * (KUT + 1),
                       kLf = kGf + P * (KF + 1), kLocal = kLf + N * (KUF + 1);
  using J = ceres::Jet<double, kLocal>;

  const Model* model_;
  const Cost* cost_;
  PmpScales scales_;
  double horizon_;
  std::vector<Point> points_;
  ControlBox<Model::kControls> box_;
  // Scratch, reused across points. Ceres never evaluates one residual block on two threads.
  mutable MlpTape<KT> state_tape_t_;
  mutable MlpTape<KF> state_tape_f_;
  mutable MlpTape<KUT> costate_tape_t_;
  mutable MlpTape<KUF> costate_tape_f_;
};

namespace internal {
template <class To, class From, std::size_t Size>
std::array<To, Size> CastArray(const std::array<From, Size>& a) {
  std::array<To, Size> out;
  for (std::size_t i = 0; i < Size; ++i) out[i] = To(a[i]);
  return out;
}
}  // namespace internal

template <class Model, class Cost>
bool PmpCostFunction<Model, Cost>::EvaluatePoint(const Point& point, const double* params,
                                                 double* residuals, double* jacobian) const {
  const Model& model = *model_;
  const auto masked = model.Mask(point.x_o, point.x_r);
  typename Model::template MaskedInputs<J> masked_j;
  masked_j.shift = internal::CastArray<J>(masked.shift);
  masked_j.observed = internal::CastArray<J>(masked.observed);
  masked_j.reference = internal::CastArray<J>(masked.reference);
  const double* costate_params = params + model.costate_offset();

  // One side (t̂ or t_f): state generator on doubles, the head between the networks on Jets
  // seeded at the generator's outputs, co-state generator on doubles, its outputs seeded too.
  auto side = [&](auto degree, double t, int g_seed, int l_seed, auto& state_tape,
                  auto& costate_tape, auto* prediction, auto* costate_input) {
    constexpr int K = decltype(degree)::value;
    constexpr int KU = K - Model::kOrder;
    state_tape.Clear();
    costate_tape.Clear();
    const SeriesMatrix<double, P, K> g = model.state_generator().template Forward<K>(
        params, model.template StateGeneratorInput<K>(t, masked), state_tape);
    SeriesMatrix<J, P, K> g_j;
    for (int i = 0; i < P; ++i)
      for (int m = 0; m <= K; ++m) g_j(i, m) = J(g(i, m), g_seed + i * (K + 1) + m);
    std::array<Taylor<J, K>, P> q_masked;
    model.PredictStateAndControl(J(t), masked_j, g_j, prediction, &q_masked);
    *costate_input = model.CostateGeneratorInput(J(t), masked_j, q_masked, prediction->control);
    const auto cin = costate_input->unaryExpr([](const J& v) { return v.a; }).eval();
    const SeriesMatrix<double, N, KU> lambda =
        model.costate_generator().template Forward<KU>(costate_params, cin, costate_tape);
    SeriesMatrix<J, N, KU> lambda_j;
    for (int i = 0; i < N; ++i)
      for (int m = 0; m <= KU; ++m) lambda_j(i, m) = J(lambda(i, m), l_seed + i * (KU + 1) + m);
    Model::SetCostate(lambda_j, prediction);
  };

  typename Model::template PredictionType<J, KT> at_t;
  typename Model::template PredictionType<J, KF> at_final;
  SeriesMatrix<J, Model::CostateGenerator::kIn, KUT> cin_t;
  SeriesMatrix<J, Model::CostateGenerator::kIn, KUF> cin_f;
  side(std::integral_constant<int, KT>{}, point.t_hat, kGt, kLt, state_tape_t_, costate_tape_t_,
       &at_t, &cin_t);
  side(std::integral_constant<int, KF>{}, horizon_, kGf, kLf, state_tape_f_, costate_tape_f_,
       &at_final, &cin_f);

  std::array<J, S> r;
  PmpResiduals<Model, Cost, J, KT, KF>(model, *cost_, scales_.AtPoint(model, point),
                                       J(point.t_hat), at_t, at_final,
                                       internal::CastArray<J>(point.x_r), r.data(), box_);
  for (int s = 0; s < S; ++s) {
    residuals[s] = r[s].a;
    if (!std::isfinite(residuals[s])) return false;
  }
  if (jacobian == nullptr) return true;

  const int stride = model.num_params();
  std::fill(jacobian, jacobian + static_cast<std::ptrdiff_t>(S) * stride, 0.0);
  // Reverse through one side: co-state generator (weights and inputs), the head's Jacobian
  // d(co-state input)/d(state-generator output), then the state generator.
  auto reverse = [&](auto degree, int g_seed, int l_seed, const auto& state_tape,
                     const auto& costate_tape, const auto& costate_input) {
    constexpr int K = decltype(degree)::value;
    constexpr int KU = K - Model::kOrder;
    Eigen::MatrixXd lambda_cot(N, S * (KU + 1));
    for (int s = 0; s < S; ++s)
      for (int i = 0; i < N; ++i)
        for (int m = 0; m <= KU; ++m)
          lambda_cot(i, s * (KU + 1) + m) = r[s].v[l_seed + i * (KU + 1) + m];
    const Eigen::MatrixXd cin_cot = costate_tape.Backward(
        costate_params, lambda_cot, S, jacobian + model.costate_offset(), stride, true);
    Eigen::MatrixXd g_cot(P, S * (K + 1));
    for (int s = 0; s < S; ++s) {
      for (int i = 0; i < P; ++i) {
        for (int m = 0; m <= K; ++m) {
          const int seed = g_seed + i * (K + 1) + m;
          double d = r[s].v[seed];
          for (int row = 0; row < costate_input.rows(); ++row)
            for (int mm = 0; mm <= KU; ++mm)
              d += cin_cot(row, s * (KU + 1) + mm) * costate_input(row, mm).v[seed];
          g_cot(i, s * (K + 1) + m) = d;
        }
      }
    }
    state_tape.Backward(params, g_cot, S, jacobian, stride, false);
  };
  reverse(std::integral_constant<int, KT>{}, kGt, kLt, state_tape_t_, costate_tape_t_, cin_t);
  reverse(std::integral_constant<int, KF>{}, kGf, kLf, state_tape_f_, costate_tape_f_, cin_f);
  return true;
}

/// The oracle cost function of one point: Jets through everything.
template <class Model, class Cost, int Stride = 32>
ceres::CostFunction* MakeJetCostFunction(const Model* model, const Cost* cost,
                                         const PmpScales& scales, double horizon,
                                         const CollocationPoint<Model::kStates,
                                                                Model::kReferenced>& point,
                                         const ControlBox<Model::kControls>& box = {}) {
  using Functor = PmpJetResidual<Model, Cost>;
  auto* f = new ceres::DynamicAutoDiffCostFunction<Functor, Stride>(
      new Functor{model, cost, scales, horizon, point, box});
  f->AddParameterBlock(model->num_params());
  f->SetNumResiduals(PmpLayout<Model>::kResiduals);
  return f;
}

}  // namespace hion::train

#endif  // HION_TRAIN_PMP_COST_H_
