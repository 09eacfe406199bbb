#!/usr/bin/env python3
"""The jerk of a planned motion from its samples alone: `lindelta_ctrl plan
... --out F.csv` writes P (x, y, z) and each slider's d, d', d'' (d1..3,
dd1..3, ddd1..3) every 1/rate; the jerk is the third difference of the
positions (platform: |third difference of P|; slider i: of d_i) times rate^3,
and for the sliders also the first difference of d''. Prints max and p99 of
each. Plain Python (no numpy).

    bench/motion/plan_jerk.py F.csv
"""
import csv
import math
import sys


def third_differences(x, dt):
    return [(x[k + 2] - 3 * x[k + 1] + 3 * x[k] - x[k - 1]) / dt ** 3 for k in range(1, len(x) - 2)]


def p99(values):
    s = sorted(values)
    return s[min(len(s) - 1, int(math.ceil(0.99 * len(s))) - 1)]


def main():
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    with open(sys.argv[1]) as f:
        rows = list(csv.DictReader(f))
    col = {c: [float(r[c]) for r in rows] for c in rows[0]}
    t = col["t"]
    dt = t[1] - t[0]
    jx, jy, jz = (third_differences(col[c], dt) for c in "xyz")
    platform = [math.sqrt(a * a + b * b + c * c) for a, b, c in zip(jx, jy, jz)]
    print(f"{sys.argv[1]}: {len(t)} samples every {dt * 1e3:.3g} ms; jerk [m/s^3], max / p99")
    print(f"  platform (third differences of x, y, z): {max(platform):.0f} / {p99(platform):.0f}")
    for i in (1, 2, 3):
        pos = [abs(v) for v in third_differences(col[f"d{i}"], dt)]
        acc = [abs(col[f"ddd{i}"][k + 1] - col[f"ddd{i}"][k]) / dt for k in range(len(t) - 1)]
        print(f"  slider {i}: third differences of d {max(pos):.0f} / {p99(pos):.0f}; "
              f"first differences of d'' {max(acc):.0f} / {p99(acc):.0f}")


if __name__ == "__main__":
    main()
