#!/usr/bin/env python3
"""Draw the time scaling of a planned motion, as TOPP-RA plots it: the path
speed ds/dt along each rest-to-rest segment beside the largest speed the limits
allow there (the maximum velocity curve: torque, slider speed and slider
acceleration together) and the slider-speed bound alone. Reads the CSV that
`lindelta_ctrl plan --scaling FILE.csv` writes; writes FILE.png beside it
(Debian's python3-matplotlib).

Every failure is one line on stderr and an exit status lindelta_ctrl reads:
2 usage, 3 matplotlib missing, 4 the CSV unreadable or malformed, 5 the PNG not written."""
import csv
import sys
from pathlib import Path

try:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
except ImportError as e:
    print(f"plot_scaling.py: {e}: install python3-matplotlib", file=sys.stderr)
    sys.exit(3)


def main(argv):
    if len(argv) != 2:
        print("usage: plot_scaling.py FILE.csv", file=sys.stderr)
        return 2
    src = Path(argv[1])
    try:
        with open(src, newline="") as f:
            rows = list(csv.DictReader(f))
        segs = {}
        for r in rows:
            segs.setdefault(int(r["segment"]), []).append(
                (float(r["s"]), float(r["sd"]), float(r["sd_max"]), float(r["sd_speed_limit"])))
    except (OSError, UnicodeDecodeError) as e:
        print(f"plot_scaling.py: {src}: {e.strerror if isinstance(e, OSError) else e}", file=sys.stderr)
        return 4
    except (KeyError, ValueError, TypeError, csv.Error) as e:
        print(f"plot_scaling.py: {src}: not a lindelta scaling file ({type(e).__name__}: {e})", file=sys.stderr)
        return 4
    if not segs:
        print(f"plot_scaling.py: {src}: no segments", file=sys.stderr)
        return 4
    n = len(segs)
    cols = min(n, 3)
    nrows = (n + cols - 1) // cols
    fig, axes = plt.subplots(nrows, cols, figsize=(4.2 * cols, 3.4 * nrows), squeeze=False)
    for ax in axes.flat[n:]:
        ax.set_visible(False)
    for ax, (k, pts) in zip(axes.flat, sorted(segs.items())):
        s = [p[0] for p in pts]
        top = max(max(p[2] for p in pts), max(p[1] for p in pts))
        ax.plot(s, [p[3] for p in pts], color="0.6", lw=1, ls="--", label="slider-speed bound")
        ax.plot(s, [p[2] for p in pts], color="tab:red", lw=1.2, label="max. velocity curve (all limits)")
        ax.plot(s, [p[1] for p in pts], color="tab:blue", lw=1.8, label="planned ds/dt")
        ax.set_ylim(0, 1.15 * top)
        ax.set_title(f"segment {k}")
        ax.set_xlabel("s along the path [m]")
        ax.set_ylabel("ds/dt [m/s]")
        ax.grid(True, alpha=0.3)
    axes.flat[0].legend(loc="lower center", fontsize=8)
    fig.suptitle(f"time scaling: {src.name}")
    fig.tight_layout()
    png = src.with_suffix(".png")
    try:
        fig.savefig(png, dpi=110)
    except OSError as e:
        print(f"plot_scaling.py: {png}: {e.strerror}", file=sys.stderr)
        return 5
    print(f"plot: {png}")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
