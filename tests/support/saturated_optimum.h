// The double integrator's bounded optimum in closed form, for the tests of bounded controls
// (PMP residuals, direct transcription, training): derived here, independently of the code under
// test, for any box — symmetric, asymmetric, one-sided.
#ifndef HION_TESTS_SATURATED_OPTIMUM_H_
#define HION_TESTS_SATURATED_OPTIMUM_H_

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

namespace hion::testing {

// The double integrator q'' = u with L = u^2/2 (no speed term), q(0) = q0, q'(0) = v0,
// q(t_f) = r, q'(t_f) free and lo <= u <= hi (lo < hi; either may be infinite).
// H = u^2/2 + l1 v + l2 u gives l1 = c (constant), l2' = -l1 so l2 = c (t_f - t) with
// l2(t_f) = 0 (q'(t_f) free), and u minimising H over the box is
//
//   u(t) = Π(-l2(t)) = clip(s(t), lo, hi),   s(t) = -c (t_f - t):
//
// s is a line through 0 at t_f, so the clip cuts it at most where it crosses lo and hi, at
// t = t_f + b/c for a bound b: u is piecewise linear, at most three pieces (a bound, the line, the
// other bound), and q, q' and J integrate exactly piece by piece. With lo < 0 < hi only the bound
// on the side of -sign(c) can be reached: a saturated arc from t = 0 to the switch t_s =
// t_f - |b|/|c|, then the line, a ramp to 0 at t_f. c is fixed by q(t_f) = r: q(t_f) = q0 + v0 t_f
// + ∫ (t_f - t) u dt falls strictly as c grows where the line is unclipped (bisection below).
struct SaturatedOptimum {
  static constexpr double kInfinity = std::numeric_limits<double>::infinity();
  double q0, v0, r, horizon, lo, hi, c = 0.0;

  /// The box [lo, hi] (±kInfinity for a side without a bound).
  SaturatedOptimum(double q0_, double v0_, double r_, double horizon_, double lo_, double hi_)
      : q0(q0_), v0(v0_), r(r_), horizon(horizon_), lo(lo_), hi(hi_) {
    double below = -1e3, above = 1e3;  // q_f(below) > r > q_f(above) for any reachable r
    for (int i = 0; i < 200; ++i) {
      c = 0.5 * (below + above);
      (FinalPosition(c) > r ? below : above) = c;
    }
  }
  /// The symmetric box |u| <= bound.
  SaturatedOptimum(double q0_, double v0_, double r_, double horizon_, double bound)
      : SaturatedOptimum(q0_, v0_, r_, horizon_, -bound, bound) {}

  /// One piece of u: from `start`, u = u0 + slope (t - start).
  struct Piece {
    double start, u0, slope;
  };
  /// The pieces of u for multiplier cc, in time order; the first starts at 0.
  std::vector<Piece> Pieces(double cc) const {
    std::vector<double> cuts = {0.0, horizon};
    for (double b : {lo, hi}) {
      if (cc == 0.0 || !std::isfinite(b)) continue;
      const double t = horizon + b / cc;
      if (t > 0.0 && t < horizon) cuts.push_back(t);
    }
    std::sort(cuts.begin(), cuts.end());
    std::vector<Piece> pieces;
    for (std::size_t i = 0; i + 1 < cuts.size(); ++i) {
      const double a = cuts[i], mid = 0.5 * (cuts[i] + cuts[i + 1]);
      const double line = -cc * (horizon - mid);
      if (line < lo) pieces.push_back({a, lo, 0.0});
      else if (line > hi) pieces.push_back({a, hi, 0.0});
      else pieces.push_back({a, -cc * (horizon - a), cc});
    }
    return pieces;
  }
  /// End of the opening arc on a bound (0 when u starts inside the box).
  double SwitchTime(double cc) const {
    const std::vector<Piece> p = Pieces(cc);
    return p.size() > 1 && p[0].slope == 0.0 ? p[1].start : 0.0;
  }
  /// q, q', u and u' at t for multiplier cc (n = 0..3), integrated piece by piece.
  double Q(int n, double t, double cc) const {
    const std::vector<Piece> pieces = Pieces(cc);
    double q = q0, v = v0;
    for (std::size_t i = 0; i < pieces.size(); ++i) {
      const Piece& p = pieces[i];
      const double end = i + 1 < pieces.size() ? pieces[i + 1].start : horizon;
      const double s = std::min(t, end) - p.start;
      const double qs = q + v * s + p.u0 * s * s / 2 + p.slope * s * s * s / 6;
      const double vs = v + p.u0 * s + p.slope * s * s / 2;
      if (t <= end || i + 1 == pieces.size()) {
        const double values[4] = {qs, vs, p.u0 + p.slope * s, p.slope};
        return values[n];
      }
      q = qs;
      v = vs;
    }
    return 0.0;  // not reached: there is always a piece
  }
  double FinalPosition(double cc) const { return Q(0, horizon, cc); }
  double Q(int n, double t) const { return Q(n, t, c); }
  /// The co-states at t: l1 = c, l2 = c (t_f - t).
  double Costate(int i, double t) const { return i == 0 ? c : c * (horizon - t); }
  /// J = ∫ u^2 / 2 dt, piece by piece: ∫_0^l (u0 + k s)^2 / 2 ds.
  double Cost() const {
    const std::vector<Piece> pieces = Pieces(c);
    double j = 0.0;
    for (std::size_t i = 0; i < pieces.size(); ++i) {
      const Piece& p = pieces[i];
      const double l = (i + 1 < pieces.size() ? pieces[i + 1].start : horizon) - p.start;
      j += (p.u0 * p.u0 * l + p.u0 * p.slope * l * l + p.slope * p.slope * l * l * l / 3) / 2;
    }
    return j;
  }
};

}  // namespace hion::testing

#endif  // HION_TESTS_SATURATED_OPTIMUM_H_
