#!/usr/bin/env python3
"""The two-bang reachability estimate of docs/training.md ("Bounded controls") for Van der Pol
(mu = 1): the share of a config-like sampling (q_o ~ U(-Q, Q), q'_o ~ N(0, SIGMA),
x_r = q_o + N(0, 1)) whose reference lies outside the states reached at t_f under u = -U and
u = +U held throughout — references no control within |u| <= U reaches (an estimate: the two
bang end points bound the reachable q(t_f) of this monotone second-order system closely, not
exactly).

    weights/experiments/reachability.py U Q [SIGMA [SAMPLES [HORIZON]]]   (defaults 1, 300, 2.5)
"""
import random
import sys


def end_position(q, v, u, horizon, dt=2e-3):
    f = lambda q, v: (v, (1 - q * q) * v - q + u)
    for _ in range(int(round(horizon / dt))):
        k1 = f(q, v)
        k2 = f(q + dt / 2 * k1[0], v + dt / 2 * k1[1])
        k3 = f(q + dt / 2 * k2[0], v + dt / 2 * k2[1])
        k4 = f(q + dt * k3[0], v + dt * k3[1])
        q += dt / 6 * (k1[0] + 2 * k2[0] + 2 * k3[0] + k4[0])
        v += dt / 6 * (k1[1] + 2 * k2[1] + 2 * k3[1] + k4[1])
    return q


def main():
    if not 3 <= len(sys.argv) <= 6:
        sys.exit(__doc__)
    bound, box = float(sys.argv[1]), float(sys.argv[2])
    sigma = float(sys.argv[3]) if len(sys.argv) > 3 else 1.0
    samples = int(sys.argv[4]) if len(sys.argv) > 4 else 300
    horizon = float(sys.argv[5]) if len(sys.argv) > 5 else 2.5
    rng = random.Random(1)
    out = 0
    for _ in range(samples):
        q, v = rng.uniform(-box, box), rng.gauss(0, sigma)
        r = q + rng.gauss(0, 1)
        out += not end_position(q, v, -bound, horizon) <= r <= end_position(q, v, bound, horizon)
    print(f"|u| <= {bound:g}, |q| <= {box:g}, q' ~ N(0, {sigma:g}), t_f {horizon:g}: "
          f"{100 * out / samples:.2g} % of {samples} references unreachable")


if __name__ == "__main__":
    main()
