// The double integrator's bounded optimum in closed form, for the tests of bounded controls
// (PMP residuals, direct transcription): derived here, independently of the code under test.
#ifndef HION_TESTS_SATURATED_OPTIMUM_H_
#define HION_TESTS_SATURATED_OPTIMUM_H_

#include <algorithm>
#include <cmath>

namespace hion::testing {

// A bounded optimum, derived here: the double integrator with L = u^2/2 (no speed term),
// q(t_f) = r, q'(t_f) free and |u| <= U. H = u^2/2 + l1 v + l2 u gives l1 = c (constant),
// l2' = -l1 so l2 = c (t_f - t) with l2(t_f) = 0, and u minimising H over the box is
// u = Π(-l2) = clip(-c (t_f - t), -U, U): saturated at -sign(c) U while |c| (t_f - t) > U (up to
// t_s = t_f - U/|c|), then a ramp to 0 at t_f. c is fixed by q(t_f) = r (bisection below; q(t_f)
// falls as c grows).
struct SaturatedOptimum {
  double q0, v0, r, horizon, bound, c = 0.0;

  SaturatedOptimum(double q0_, double v0_, double r_, double horizon_, double bound_)
      : q0(q0_), v0(v0_), r(r_), horizon(horizon_), bound(bound_) {
    double lo = -1e3, hi = 1e3;  // q_f(lo) > r > q_f(hi) for any reachable r
    for (int i = 0; i < 200; ++i) {
      c = 0.5 * (lo + hi);
      (FinalPosition(c) > r ? lo : hi) = c;
    }
  }
  double SwitchTime(double cc) const {
    return cc == 0.0 ? 0.0 : std::max(0.0, horizon - bound / std::abs(cc));
  }
  double Saturated(double cc) const { return cc > 0 ? -bound : bound; }
  /// q, q', u and u' at t for multiplier cc (n = 0..3).
  double Q(int n, double t, double cc) const {
    const double ts = SwitchTime(cc), us = Saturated(cc);
    if (t <= ts) {
      const double q[4] = {q0 + v0 * t + us * t * t / 2, v0 + us * t, us, 0.0};
      return q[n];
    }
    const double vs = v0 + us * ts, qs = q0 + v0 * ts + us * ts * ts / 2;
    const double l = horizon - ts, s = t - ts;  // the ramp u = -cc (l - s)
    const double q[4] = {qs + vs * s - cc * (l * s * s / 2 - s * s * s / 6),
                         vs - cc * (l * s - s * s / 2), -cc * (l - s), cc};
    return q[n];
  }
  double FinalPosition(double cc) const { return Q(0, horizon, cc); }
  double Q(int n, double t) const { return Q(n, t, c); }
  /// J = ∫ u^2 / 2 dt: U^2 t_s / 2 on the saturated arc, c^2 l^3 / 6 on the ramp of length l.
  double Cost() const {
    const double ts = SwitchTime(c), l = horizon - ts;
    return bound * bound * ts / 2 + c * c * l * l * l / 6;
  }
};

}  // namespace hion::testing

#endif  // HION_TESTS_SATURATED_OPTIMUM_H_
