// Independent integrators for the costs the transcription and the baselines report of their own
// plans: a plain classic RK4 and a composite Simpson rule written here, apart from hion::Rk4Step
// and ocp::IntegrateInterval (whose stage weights are what such a cost goes through), so that a
// test of a reported cost does not check that code against itself. The dynamics and the
// Lagrangian are callables the test writes out by hand.
#ifndef HION_TESTS_ZOH_ROLLOUT_H_
#define HION_TESTS_ZOH_ROLLOUT_H_

#include <array>
#include <cstddef>
#include <vector>

namespace hion::testing {

/// One classic RK4 step of x' = f(x, u) over h, u held.
template <std::size_t N, class U, class F>
std::array<double, N> Rk4(F&& f, const std::array<double, N>& x, const U& u, double h) {
  const auto shifted = [&](const std::array<double, N>& k, double s) {
    std::array<double, N> y;
    for (std::size_t i = 0; i < N; ++i) y[i] = x[i] + s * k[i];
    return y;
  };
  const std::array<double, N> k1 = f(x, u);
  const std::array<double, N> k2 = f(shifted(k1, h / 2), u);
  const std::array<double, N> k3 = f(shifted(k2, h / 2), u);
  const std::array<double, N> k4 = f(shifted(k3, h), u);
  std::array<double, N> y;
  for (std::size_t i = 0; i < N; ++i) y[i] = x[i] + h / 6 * (k1[i] + 2 * k2[i] + 2 * k3[i] + k4[i]);
  return y;
}

/// A zero-order-hold plan played from x_o: the states at the moves' starts and at the end, and
/// J = ∫ L by composite Simpson on the RK4 nodes of each move (`steps` per move, even; the
/// panels never straddle a move's jump).
template <std::size_t N>
struct ZohRollout {
  std::vector<std::array<double, N>> nodes;
  double cost = 0.0;
};

template <std::size_t N, class U, class F, class L>
ZohRollout<N> RolloutZoh(F&& f, L&& lagrangian, std::array<double, N> x,
                         const std::vector<U>& moves, double move_length, int steps) {
  ZohRollout<N> out;
  out.nodes.push_back(x);
  const double h = move_length / steps;
  for (const U& u : moves) {
    double sum = lagrangian(x, u);
    for (int i = 1; i <= steps; ++i) {
      x = Rk4(f, x, u, h);
      sum += (i == steps ? 1.0 : (i % 2 ? 4.0 : 2.0)) * lagrangian(x, u);
    }
    out.cost += sum * h / 3;
    out.nodes.push_back(x);
  }
  return out;
}

/// ∫ L over one interval of length `length` from x by `steps` RK4 steps of the state with L
/// appended as one more state: the discrete cost of a shooting interval, written out.
template <std::size_t N, class U, class F, class L>
double AugmentedRk4Cost(F&& f, L&& lagrangian, const std::array<double, N>& x, const U& u,
                        double length, int steps) {
  using Augmented = std::array<double, N + 1>;
  const auto g = [&](const Augmented& y, const U& v) {
    std::array<double, N> s;
    for (std::size_t i = 0; i < N; ++i) s[i] = y[i];
    const std::array<double, N> ds = f(s, v);
    Augmented dy;
    for (std::size_t i = 0; i < N; ++i) dy[i] = ds[i];
    dy[N] = lagrangian(s, v);
    return dy;
  };
  Augmented y{};
  for (std::size_t i = 0; i < N; ++i) y[i] = x[i];
  for (int i = 0; i < steps; ++i) y = Rk4(g, y, u, length / steps);
  return y[N];
}

}  // namespace hion::testing

#endif  // HION_TESTS_ZOH_ROLLOUT_H_
