// Hion trainer — the Pontryagin (PMP) residuals of one collocation point (paper §3.3, Eq. 22).
//
// With T-mano the initial condition holds by construction (Taylor operator) and the ODE of every
// system with one control per equation holds by construction (control definition), so the
// residuals that remain are, per collocation point (t̂, x_o, x_r):
//
//   costate            lambda_h'(t̂) + dH/dx(t̂, x_h, u_h, lambda_h)       n values
//   stationarity       dH/du(t̂, x_h, u_h, lambda_h)                      m values
//                      (for a bounded control the natural residual u_h − Π(u_h − s dH/du),
//                      zero exactly where u_h minimises H over [u_min, u_max]; s = 1/(2 w_c)
//                      for a control weight w_c, else 1)
//   terminal_state     x_h[referenced[j]](t_f) - x_r[j]                   R values
//   terminal_costate   lambda_h[i](t_f) for the states i not referenced    n - R values
//
// Each group is scaled by sqrt(weight / (size * points)), so that Ceres' cost 1/2 sum r^2 is
// one half of the paper's loss: the weighted sum over groups of the mean over points of
// |group|^2 / size; optionally each point's relative to its distance from rest
// (PmpScales::AtPoint, residual_weights.relative_to_rest).
//
// One template serves both Jacobian paths: the Jet oracle instantiates it with
// T = ceres::Jet over all weights, the fast path with T = ceres::Jet over the networks' output
// coefficients.
#ifndef HION_TRAIN_PMP_RESIDUALS_H_
#define HION_TRAIN_PMP_RESIDUALS_H_

#include <array>
#include <cmath>

#include "hion/control_box.h"
#include "hion/cost.h"
#include "hion/ocp/hamiltonian.h"
#include "hion/tmano.h"
#include "hion/model/spec.h"

namespace hion::train {

/// Sizes of the residual groups of a model.
template <class Model>
struct PmpLayout {
  static constexpr int kStates = Model::kStates;
  static constexpr int kControls = Model::kControls;
  static constexpr int kReferenced = Model::kReferenced;
  static constexpr int kCostate = kStates;
  static constexpr int kStationarity = kControls;
  static constexpr int kTerminalState = kReferenced;
  static constexpr int kTerminalCostate = kStates - kReferenced;
  static constexpr int kResiduals = kCostate + kStationarity + kTerminalState + kTerminalCostate;
  /// Degree of the state series at t̂ (the co-state equation needs lambda', hence u', q^(k+1))
  /// and at t_f (u_h(t_f) needs q^(k)).
  static constexpr int kTransientDegree = Model::kOrder + 1;
  static constexpr int kTerminalDegree = Model::kOrder;
};

/// The multipliers sqrt(weight / (size * points)) of each group.
struct PmpScales {
  double costate = 0.0;
  double stationarity = 0.0;
  double terminal_state = 0.0;
  double terminal_costate = 0.0;
  /// ρ of ResidualWeights::relative_to_rest (0: every point as it is).
  double relative_to_rest = 0.0;

  /// The scales of one point (t̂, x_o, x_r). With ρ > 0 every group's multiplier times
  /// sqrt((1 + ρ²) / (d² + ρ²)), d = |x_o − x_rest| the distance of x_o from rest on the
  /// reference (x_rest = x_r on the referenced states, 0 on the others), in the states' own
  /// units: 1 at d = 1, 1/ρ-fold near rest. A problem's residuals scale with d near rest, so
  /// absolute residuals let the network be wrong by a constant there — cheap in the loss,
  /// fatal to a loop observed often, which re-plans from near rest all the time and settles
  /// where the plan's opening control error balances its feedback (the bounded tracker,
  /// weights/vdp-tracker-u20: 0.058 off x_r = 1 with absolute residuals).
  template <class Model, class Point>
  PmpScales AtPoint(const Model& model, const Point& point) const {
    if (!(relative_to_rest > 0.0)) return *this;
    std::array<double, Model::kStates> rest{};
    for (int j = 0; j < Model::kReferenced; ++j) rest[model.referenced()[j]] = point.x_r[j];
    double d2 = 0.0;
    for (int i = 0; i < Model::kStates; ++i) d2 += (point.x_o[i] - rest[i]) * (point.x_o[i] - rest[i]);
    const double rho2 = relative_to_rest * relative_to_rest;
    const double factor = std::sqrt((1.0 + rho2) / (d2 + rho2));
    PmpScales out = *this;
    out.costate *= factor;
    out.stationarity *= factor;
    out.terminal_state *= factor;
    out.terminal_costate *= factor;
    out.relative_to_rest = 0.0;
    return out;
  }

  template <class Model>
  static PmpScales For(const model::ResidualWeights& w, int points) {
    using L = PmpLayout<Model>;
    auto scale = [points](double weight, int size) {
      return size > 0 ? std::sqrt(weight / (static_cast<double>(size) * points)) : 0.0;
    };
    return {scale(w.costate, L::kCostate), scale(w.stationarity, L::kStationarity),
            scale(w.terminal_state, L::kTerminalState),
            scale(w.terminal_costate, L::kTerminalCostate), w.relative_to_rest};
  }
};

/// Writes the PmpLayout<Model>::kResiduals scaled residuals of one point, from the model's
/// predictions at t̂ (degree k + 1, with co-state) and at t_f (degree k, with co-state), for
/// controls bounded by `box` (unbounded: the paper's ∂H/∂u, bit for bit).
template <class Model, class Cost, class T, int KT, int KF>
void PmpResiduals(const Model& model, const Cost& cost, const PmpScales& scales, const T& t_hat,
                  const typename Model::template PredictionType<T, KT>& at_t,
                  const typename Model::template PredictionType<T, KF>& at_final,
                  const ReferenceVector<T, Model::kReferenced>& x_r, T* residuals,
                  const ControlBox<Model::kControls>& box = {}) {
  using L = PmpLayout<Model>;
  static_assert(KT >= Model::kOrder + 1, "the co-state equation needs u', so q to degree k+1");
  const auto x = at_t.State();
  const auto u = at_t.Control();
  const auto lambda = at_t.Costate();
  const auto dh = ocp::HamiltonianGradients(model.system(), cost, t_hat, x, x_r, u, lambda);
  T* r = residuals;
  for (int i = 0; i < L::kCostate; ++i)
    *r++ = Constant<T>(scales.costate) * (at_t.costate[i].c[1] + dh.dx[i]);
  for (int c = 0; c < L::kStationarity; ++c) {
    // Minimum of H over the box: u = Π(u − s ∂H/∂u) for any step s > 0. Inside the box this is
    // ∂H/∂u = 0; at a bound, ∂H/∂u may be anything that points out of the box. Its derivative
    // is that of s ∂H/∂u inside and that of u outside (Π's kinks are a set of measure zero).
    // s = 1/∂²H/∂u² = 1/(2 w_c) where the cost weighs u_c (exact for control-affine dynamics):
    // then u − s ∂H/∂u is H's unconstrained minimiser and the residual u − Π(that) measures
    // how far u is from the box's minimiser in u's own units; with s = 1 instead, a small
    // ∂H/∂u (a small w_c) leaves u anywhere in a large neighbourhood nearly free of residual
    // (measured on weights/experiments/vdp-compare-u20-w0.01.config.json, w = 0.01: the
    // trainer's held-out terminal error 4e-2 in stage 3 with s = 1, before this step existed;
    // 6e-3 with s = 50). s = 1 without a control weight.
    const double weight = ControlWeightOf(cost, c);
    const double step = weight > 0.0 ? 0.5 / weight : 1.0;
    const T stationarity = box.Bounded(c)
                               ? u[c] - box.Project(c, u[c] - Constant<T>(step) * dh.du[c])
                               : dh.du[c];
    *r++ = Constant<T>(scales.stationarity) * stationarity;
  }

  const auto x_final = at_final.State();
  const auto lambda_final = at_final.Costate();
  std::array<bool, Model::kStates> referenced{};
  for (int j = 0; j < Model::kReferenced; ++j) {
    const int state = model.referenced()[j];
    referenced[state] = true;
    *r++ = Constant<T>(scales.terminal_state) * (x_final[state] - x_r[j]);
  }
  for (int i = 0; i < Model::kStates; ++i)
    if (!referenced[i]) *r++ = Constant<T>(scales.terminal_costate) * lambda_final[i];
}

}  // namespace hion::train

#endif  // HION_TRAIN_PMP_RESIDUALS_H_
