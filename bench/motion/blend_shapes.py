#!/usr/bin/env python3
"""Corner blend shapes compared (docs/motion.md, "The corner blend: why this
shape"): for a corner of angle TURN between two lines, blended from R before
to R after the corner, the peak |P''| and |P'''| of

  - the quintic with P'' = 0 at both ends (lindelta's blend before),
  - the clothoid pair (curvature linear in arc length, up and down),
  - the degree-7 polynomial with P'' = P''' = 0 at both ends (lindelta's),

the polynomials over a parameter interval equal to their arc length (as
lindelta builds them), and the constant speed each allows under a jerk and
an acceleration bound (|P'''| v^3 <= j, |P''| v^2 <= a). Plain Python.

    bench/motion/blend_shapes.py [--turn 90] [--r 0.0125] [--jerk 2000] [--acc 30]
"""
import argparse
import math


def solve(a, b):
    n = len(a)
    m = [row[:] + [b[i]] for i, row in enumerate(a)]
    for c in range(n):
        p = max(range(c, n), key=lambda r: abs(m[r][c]))
        m[c], m[p] = m[p], m[c]
        for r in range(n):
            if r != c:
                f = m[r][c] / m[c][c]
                for k in range(c, n + 1):
                    m[r][k] -= f * m[c][k]
    return [m[i][n] / m[i][i] for i in range(n)]


def deriv_row(t, d, deg):
    return [math.factorial(k) / math.factorial(k - d) * t ** (k - d) if k >= d else 0.0 for k in range(deg + 1)]


def ev(c, t, d):
    return sum(math.factorial(k) / math.factorial(k - d) * c[k] * t ** (k - d) for k in range(d, len(c)))


def polynomial(deg, p0, u1, p1, u2, T):
    """Per axis: P, P' given at both ends, derivatives 2 .. (deg - 1) / 2 zero there."""
    coef = []
    for ax in range(2):
        rows, rhs = [], []
        for t, p, u in ((0.0, p0, u1), (T, p1, u2)):
            rows += [deriv_row(t, 0, deg), deriv_row(t, 1, deg)]
            rhs += [p[ax], u[ax]]
            for d in range(2, (deg + 1) // 2):
                rows.append(deriv_row(t, d, deg))
                rhs.append(0.0)
        coef.append(solve(rows, rhs))
    return coef


def polynomial_blend(deg, turn, r, n=400):
    u1, u2 = (1.0, 0.0), (math.cos(turn), math.sin(turn))
    p0, p1 = (-r, 0.0), (r * u2[0], r * u2[1])
    T = 2 * r
    for _ in range(20):  # parameter interval = arc length
        c = polynomial(deg, p0, u1, p1, u2, T)
        T = sum(math.hypot(ev(c[0], (k + 0.5) * T / n, 1), ev(c[1], (k + 0.5) * T / n, 1)) for k in range(n)) * T / n
    c = polynomial(deg, p0, u1, p1, u2, T)
    m2 = max(math.hypot(ev(c[0], k * T / n, 2), ev(c[1], k * T / n, 2)) for k in range(n + 1))
    m3 = max(math.hypot(ev(c[0], k * T / n, 3), ev(c[1], k * T / n, 3)) for k in range(n + 1))
    return T, m2, m3


def clothoid_pair(turn, r, n=4000):
    """Curvature c s up to the middle (half length L), then down: |P'''| = sqrt(kappa'^2 + kappa^4)."""
    x = y = 0.0
    for k in range(n):  # unit half length, total turn `turn`
        s = (k + 0.5) / n
        x += math.cos(turn * s * s / 2) / n
        y += math.sin(turn * s * s / 2) / n
    half = r / (x + y * math.tan(turn / 2))
    rate = turn / half ** 2
    kappa = rate * half
    return 2 * half, kappa, math.sqrt(rate ** 2 + kappa ** 4)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--turn", type=float, default=90.0, help="corner angle [deg]")
    ap.add_argument("--r", type=float, default=0.0125, help="blend distance from the corner [m]")
    ap.add_argument("--jerk", type=float, default=2000.0, help="[m/s^3]")
    ap.add_argument("--acc", type=float, default=30.0, help="[m/s^2]")
    a = ap.parse_args()
    turn = math.radians(a.turn)
    print(f"corner {a.turn:g} deg, r = {a.r * 1e3:g} mm; speed under {a.jerk:g} m/s^3 and {a.acc:g} m/s^2")
    print("| shape | length [mm] | max |P''| [1/m] | max |P'''| [1/m^2] | speed [m/s] |")
    for name, (T, m2, m3) in (("quintic, P'' = 0 at the ends", polynomial_blend(5, turn, a.r)),
                              ("clothoid pair", clothoid_pair(turn, a.r)),
                              ("degree 7, P'' = P''' = 0 at the ends", polynomial_blend(7, turn, a.r))):
        v = min(math.sqrt(a.acc / m2), (a.jerk / m3) ** (1 / 3))
        print(f"| {name} | {T * 1e3:.1f} | {m2:.0f} | {m3:.0f} | {v:.3f} |")


if __name__ == "__main__":
    main()
