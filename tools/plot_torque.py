#!/usr/bin/env python3
"""Draw DIR/torque.png from DIR/run.csv: per motor, measured against model torque
over time, as in the paper's Fig. 12 / Fig. 13 (Debian's python3-matplotlib)."""
import csv
import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def main(argv):
    if len(argv) != 2:
        print("usage: plot_torque.py DIR", file=sys.stderr)
        return 2
    out = Path(argv[1])
    rows = list(csv.DictReader(open(out / "run.csv", newline="")))
    rows = [r for r in rows if r["phase"] in ("approach", "path", "stop")]
    if not rows:
        print(f"{out / 'run.csv'}: no motion rows to plot", file=sys.stderr)
        return 1
    t = [float(r["t"]) for r in rows]
    fig, axes = plt.subplots(3, 1, sharex=True, figsize=(9, 8))
    for i, ax in enumerate(axes, start=1):
        ax.plot(t, [float(r[f"tau_model{i}"]) for r in rows], label="model (theory)", lw=1.6)
        ax.plot(t, [float(r[f"tau_meas{i}"]) for r in rows], label="measured", lw=0.9, alpha=0.85)
        ax.set_ylabel(f"motor {i} torque [N·m]")
        ax.grid(True, alpha=0.3)
    path = [float(r["t"]) for r in rows if r["phase"] == "path"]
    if path:
        for ax in axes:
            ax.axvspan(path[0], path[-1], color="0.92", zorder=0)
    axes[0].legend(loc="upper right")
    axes[-1].set_xlabel("time [s] (shaded: the trajectory; before and after: approach and stop)")
    report = out / "report.txt"
    title = report.read_text().splitlines()[0] if report.exists() else str(out)
    fig.suptitle(title)
    fig.tight_layout()
    fig.savefig(out / "torque.png", dpi=110)
    print(f"plot: {out / 'torque.png'}")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
