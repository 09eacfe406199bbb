#!/usr/bin/env python3
"""Independent reference for the identification library's numerics (scipy).

    scipy_oracle.py BATCH   one case a line, each one of
        butter ORDER CUTOFF_HZ RATE_HZ OUT      -> b line, a line
        filtfilt ORDER CUTOFF_HZ RATE_HZ IN OUT -> one value a line
        nnls IN OUT                             -> x, one value a line
IN for nnls: first line "m n", then m rows of A followed by b on its own line.
Exits non-zero (with the reason) if scipy is missing: the test then fails."""
import sys

import numpy as np
from scipy import optimize, signal


def write(path, rows):
    with open(path, "w") as f:
        for r in rows:
            f.write(" ".join(repr(float(v)) for v in np.atleast_1d(r)) + "\n")


def case(argv):
    cmd = argv[1]
    if cmd in ("butter", "filtfilt"):
        order, cutoff, rate = int(argv[2]), float(argv[3]), float(argv[4])
        b, a = signal.butter(order, cutoff / (rate / 2))
        if cmd == "butter":
            write(argv[5], [b, a])
        else:
            x = np.loadtxt(argv[5])
            write(argv[6], signal.filtfilt(b, a, x))
    elif cmd == "nnls":
        with open(argv[2]) as f:
            m, n = (int(v) for v in f.readline().split())
            rows = [[float(v) for v in line.split()] for line in f if line.strip()]
        A, b = np.array(rows[:m]), np.array(rows[m])
        x, _ = optimize.nnls(A, b)
        write(argv[3], [[v] for v in x])
    else:
        print(f"unknown command {cmd}", file=sys.stderr)
        return 2
    return 0


def main(argv):
    with open(argv[1]) as f:
        for line in f:
            if line.strip() and case([argv[0]] + line.split()) != 0:
                return 1
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
