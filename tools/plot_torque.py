#!/usr/bin/env python3
"""Draw DIR/torque.png from DIR/run.csv: per motor, measured against model torque
over time, as in the paper's Fig. 12 / Fig. 13 (Debian's python3-matplotlib).

Every failure is one line on stderr and an exit status lindelta_ctrl reads:
1 nothing to plot, 2 usage, 3 matplotlib missing, 4 run.csv unreadable or malformed."""
import csv
import sys
from pathlib import Path

try:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
except ImportError as e:
    print(f"plot_torque.py: {e}: install python3-matplotlib", file=sys.stderr)
    sys.exit(3)


def main(argv):
    if len(argv) != 2:
        print("usage: plot_torque.py DIR", file=sys.stderr)
        return 2
    out = Path(argv[1])
    csv_path = out / "run.csv"
    try:
        with open(csv_path, newline="") as f:
            # "segment" (older records: "phase"): which part of the motion a row is.
            rows = [r for r in csv.DictReader(f) if r.get("segment", r.get("phase")) in ("approach", "path", "stop")]
        t = [float(r["t"]) for r in rows]
        model = [[float(r[f"tau_model{i}"]) for r in rows] for i in (1, 2, 3)]
        meas = [[float(r[f"tau_meas{i}"]) for r in rows] for i in (1, 2, 3)]
    except (OSError, UnicodeDecodeError) as e:
        print(f"plot_torque.py: {csv_path}: {e.strerror if isinstance(e, OSError) else e}", file=sys.stderr)
        return 4
    except (KeyError, ValueError, TypeError, csv.Error) as e:
        print(f"plot_torque.py: {csv_path}: not a lindelta run record ({type(e).__name__}: {e})", file=sys.stderr)
        return 4
    if not rows:
        print(f"plot_torque.py: {csv_path}: no motion rows to plot", file=sys.stderr)
        return 1
    fig, axes = plt.subplots(3, 1, sharex=True, figsize=(9, 8))
    for i, ax in enumerate(axes, start=1):
        ax.plot(t, model[i - 1], label="model (theory)", lw=1.6)
        ax.plot(t, meas[i - 1], label="measured", lw=0.9, alpha=0.85)
        ax.set_ylabel(f"motor {i} torque [N·m]")
        ax.grid(True, alpha=0.3)
    path = [ti for ti, r in zip(t, rows) if r.get("segment", r.get("phase")) == "path"]
    if path:
        for ax in axes:
            ax.axvspan(path[0], path[-1], color="0.92", zorder=0)
    axes[0].legend(loc="upper right")
    axes[-1].set_xlabel("time [s] (shaded: the trajectory; before and after: approach and stop)")
    report = out / "report.txt"
    try:
        title = report.read_text().splitlines()[0] if report.is_file() else str(out)  # never a FIFO
    except (OSError, UnicodeDecodeError, IndexError):
        title = str(out)
    fig.suptitle(title)
    fig.tight_layout()
    try:
        fig.savefig(out / "torque.png", dpi=110)
    except OSError as e:
        print(f"plot_torque.py: {out / 'torque.png'}: {e.strerror}", file=sys.stderr)
        return 5
    print(f"plot: {out / 'torque.png'}")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
