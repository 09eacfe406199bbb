#!/usr/bin/env python3
"""Draw the before/after figure of `lindelta_ctrl identify --validate`: per motor,
measured torque against the torque predicted by the model before and after
identification, as in the paper's Fig. 12/13 (Debian's python3-matplotlib).

    plot_identification.py VALIDATE.csv OUT.png [TITLE]"""
import csv
import math
import sys


def main(argv):
    if len(argv) < 3:
        print("usage: plot_identification.py VALIDATE.csv OUT.png [TITLE]", file=sys.stderr)
        return 2
    try:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError as e:
        print(f"plot_identification.py: {e} (install python3-matplotlib)", file=sys.stderr)
        return 3
    try:
        rows = list(csv.DictReader(open(argv[1], newline="")))
        t = [float(r["t"]) for r in rows]
        col = {k: [float(r[k]) for r in rows] for k in rows[0] if k != "t"}
    except (OSError, KeyError, ValueError, IndexError) as e:
        print(f"plot_identification.py: {argv[1]}: cannot read ({e})", file=sys.stderr)
        return 4
    fig, axes = plt.subplots(3, 2, sharex=True, sharey="row", figsize=(12, 8))
    for i in range(3):
        meas = col[f"tau_meas{i + 1}"]
        for j, (key, label) in enumerate((("before", "model"), ("after", "identified model"))):
            pred = col[f"tau_{key}{i + 1}"]
            rms = math.sqrt(sum((m - p) ** 2 for m, p in zip(meas, pred)) / len(meas))
            ax = axes[i][j]
            ax.plot(t, meas, label="measured", lw=0.7, color="0.55")
            ax.plot(t, pred, label=label, lw=1.3)
            ax.set_title(f"motor {i + 1}: {label}, rms(measured − predicted) {rms:.4f} N·m", fontsize=9)
            ax.grid(True, alpha=0.3)
            if j == 0:
                ax.set_ylabel("torque [N·m]")
            if i == 0:
                ax.legend(loc="upper right", fontsize=8)
    for ax in axes[-1]:
        ax.set_xlabel("time [s]")
    fig.suptitle(argv[3] if len(argv) > 3 else "measured vs predicted torque, before and after identification")
    fig.tight_layout()
    try:
        fig.savefig(argv[2], dpi=100)
    except OSError as e:
        print(f"plot_identification.py: cannot write {argv[2]}: {e}", file=sys.stderr)
        return 5
    print(f"plot: {argv[2]}")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
