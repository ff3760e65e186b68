// Hion OCP — a Lagrangian as the sum of squares a least-squares solver minimises: the cost
// terms of the direct transcription (direct_transcription.h) and of SLMPC's Gauss–Newton model.
#ifndef HION_OCP_LAGRANGIAN_RESIDUALS_H_
#define HION_OCP_LAGRANGIAN_RESIDUALS_H_

#include <cmath>
#include <string>
#include <vector>

#include "hion/cost.h"
#include "hion/scalar.h"
#include "hion/system.h"

namespace hion::ocp {

/// A Lagrangian written as a sum of squares, L = Σ_i ℓ_i², the form a least-squares solver
/// minimises. Specialise this for a cost type other than QuadraticCost; the specialisation
/// provides the constructor from the cost, `bool Valid(std::string* error) const`,
/// `int size() const` and `template <class T> void operator()(t, x, x_r, u, T* terms) const`.
template <class Cost>
class LagrangianResiduals {
  static_assert(sizeof(Cost) == 0,
                "hion::ocp::LagrangianResiduals has no specialisation for this cost type");
};

/// QuadraticCost as residuals: sqrt(w) x_i, sqrt(w) (x_{referenced[j]} − x_r[j]),
/// sqrt(w) (u_c − u_origin,c(x_r)).
/// Zero weights contribute no residual.
template <int N, int M, int R>
class LagrangianResiduals<QuadraticCost<N, M, R>> {
 public:
  explicit LagrangianResiduals(const QuadraticCost<N, M, R>& cost) : cost_(cost) {
    for (int i = 0; i < N; ++i) Add(Term::kState, i, cost.state_weight[i]);
    for (int j = 0; j < R; ++j) Add(Term::kError, j, cost.error_weight[j]);
    for (int c = 0; c < M; ++c) Add(Term::kControl, c, cost.control_weight[c]);
  }

  /// False, with a reason, unless every weight is finite and non-negative and every referenced
  /// index names a state.
  bool Valid(std::string* error) const {
    const auto bad = [](double w) { return !std::isfinite(w) || w < 0.0; };
    for (double w : cost_.state_weight) {
      if (bad(w)) return Fail(error, "cost: state weights must be finite and >= 0");
    }
    for (double w : cost_.error_weight) {
      if (bad(w)) return Fail(error, "cost: error weights must be finite and >= 0");
    }
    for (double w : cost_.control_weight) {
      if (bad(w)) return Fail(error, "cost: control weights must be finite and >= 0");
    }
    for (int r : cost_.referenced) {
      if (r < 0 || r >= N) return Fail(error, "cost: referenced state index out of range");
    }
    return true;
  }

  /// Number of terms ℓ_i.
  int size() const { return static_cast<int>(terms_.size()); }

  /// Writes the size() terms ℓ_i with Σ ℓ_i² = L(t, x, x_r, u).
  template <class T>
  void operator()(const T& /*t*/, const StateVector<T, N>& x, const ReferenceVector<T, R>& x_r,
                  const ControlVector<T, M>& u, T* out) const {
    const ControlVector<double, M> origin = cost_.ControlOrigin(x_r);
    for (const Term& term : terms_) {
      T value = Constant<T>(0);
      switch (term.kind) {
        case Term::kState: value = x[term.index]; break;
        case Term::kControl:
          value = cost_.control_origin.empty() ? u[term.index]
                                               : u[term.index] - Constant<T>(origin[term.index]);
          break;
        case Term::kError:
          if constexpr (R > 0) {  // x_r has no entries to index when R = 0
            value = x[cost_.referenced[term.index]] - x_r[term.index];
          }
          break;
      }
      *out++ = Constant<T>(term.sqrt_weight) * value;
    }
  }

 private:
  struct Term {
    enum Kind { kState, kError, kControl } kind;
    int index;
    double sqrt_weight;
  };
  void Add(typename Term::Kind kind, int index, double weight) {
    // Non-finite or negative weights are kept out and reported by Valid().
    if (weight > 0.0 && std::isfinite(weight)) terms_.push_back({kind, index, std::sqrt(weight)});
  }
  static bool Fail(std::string* error, const char* what) {
    if (error != nullptr) *error = what;
    return false;
  }

  QuadraticCost<N, M, R> cost_;
  std::vector<Term> terms_;
};

}  // namespace hion::ocp

#endif  // HION_OCP_LAGRANGIAN_RESIDUALS_H_
