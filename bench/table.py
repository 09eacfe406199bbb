#!/usr/bin/env python3
"""Runs a Google Benchmark binary with repetitions and prints a Markdown table:
min / median / max over the repetitions of each benchmark's time per
iteration (wall, or the manual time of UseManualTime benchmarks) and the
median CPU time; with --ratio-to, each benchmark's median and min over that
benchmark's (e.g. Pinocchio's routes over lindelta's, measured in the same
run). Repetitions are interleaved at random across benchmarks, so a burst of
load on a shared machine is spread over all of them rather than one.

    bench/table.py build/bench/bench_model [--repetitions 10]
    bench/table.py build/bench/pinocchio/bench_peer --repetitions 10 --ratio-to Lindelta
    bench/table.py build/bench/bench_cycle --repetitions 10 --filter WholeCycle
"""
import argparse
import json
import os
import platform
import statistics
import subprocess
import sys


def cpu_model():
    try:
        with open("/proc/cpuinfo") as f:
            for line in f:
                if line.startswith("model name"):
                    return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return platform.processor() or "unknown CPU"


def ns(value, unit):
    return value * {"ns": 1.0, "us": 1e3, "ms": 1e6, "s": 1e9}[unit]


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("binary")
    ap.add_argument("--repetitions", type=int, default=10)
    ap.add_argument("--filter", default="")
    ap.add_argument("--ratio-to", default="", help="substring naming the benchmark the others are compared with")
    args = ap.parse_args()
    cmd = [args.binary, f"--benchmark_repetitions={args.repetitions}", "--benchmark_enable_random_interleaving=true",
           "--benchmark_format=json"]
    if args.filter:
        cmd.append(f"--benchmark_filter={args.filter}")
    load_before = os.getloadavg()
    out = subprocess.run(cmd, check=True, capture_output=True, text=True)
    load_after = os.getloadavg()
    sys.stderr.write(out.stderr)
    runs = json.loads(out.stdout)["benchmarks"]
    if any(r.get("error_occurred") for r in runs):
        sys.exit("table: a benchmark reported an error: " +
                 "; ".join(r.get("error_message", "") for r in runs if r.get("error_occurred")))
    reps = {}
    runs.sort(key=lambda r: (r.get("family_index", 0), r.get("per_family_instance_index", 0)))
    for r in runs:
        if r.get("run_type") != "iteration":
            continue
        t = reps.setdefault(r["run_name"], {"wall": [], "cpu": []})
        t["wall"].append(ns(r["real_time"], r["time_unit"]))
        t["cpu"].append(ns(r["cpu_time"], r["time_unit"]))
    if not reps:
        sys.exit("table: no benchmark ran")
    base = None
    if args.ratio_to:
        base = next((t for n, t in reps.items() if args.ratio_to in n), None)
        if base is None:
            sys.exit(f"table: no benchmark named like '{args.ratio_to}'")
    shown = " ".join(os.path.relpath(c) if i == 0 else c for i, c in enumerate(cmd) if "format" not in c)
    print(f"{cpu_model()}, {os.cpu_count()} cores, load average {load_before[0]:.2f} before / "
          f"{load_after[0]:.2f} after; `{shown}`")
    print()
    head = "| benchmark | min ns | median ns | max ns | median CPU ns |"
    rule = "|---|---:|---:|---:|---:|"
    if base:
        head += " × (median) | × (min) |"
        rule += "---:|---:|"
    print(head)
    print(rule)
    for name, t in reps.items():
        w = t["wall"]
        row = (f"| {name} | {min(w):.0f} | {statistics.median(w):.0f} | {max(w):.0f} | "
               f"{statistics.median(t['cpu']):.0f} |")
        if base:
            row += (f" {statistics.median(w) / statistics.median(base['wall']):.1f} |"
                    f" {min(w) / min(base['wall']):.1f} |")
        print(row)


if __name__ == "__main__":
    main()
