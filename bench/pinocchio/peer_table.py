#!/usr/bin/env python3
"""Runs bench_peer and prints the README table: median ns per call, ratio to lindelta.

    bench/pinocchio/peer_table.py build/bench/pinocchio/bench_peer [--repetitions N]
"""
import argparse
import json
import os
import platform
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


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("binary")
    ap.add_argument("--repetitions", type=int, default=5)
    args = ap.parse_args()
    cmd = [args.binary, f"--benchmark_repetitions={args.repetitions}",
           "--benchmark_report_aggregates_only=true", "--benchmark_format=json"]
    out = subprocess.run(cmd, check=True, capture_output=True, text=True)
    sys.stderr.write(out.stderr)
    runs = json.loads(out.stdout)["benchmarks"]
    med = {r["run_name"]: r for r in runs if r.get("aggregate_name") == "median"}
    if any(r.get("error_occurred") for r in runs) or not med:
        sys.exit("peer_table: benchmark reported an error (routes disagree?)")
    base = next((r for n, r in med.items() if "Lindelta" in n), None)
    if base is None:
        sys.exit("peer_table: no lindelta benchmark in the output")
    print(f"{cpu_model()}, {os.cpu_count()} cores, load average {os.getloadavg()[0]:.2f}; "
          f"`{' '.join(cmd[:3])}`")
    print()
    print("| benchmark | median ns/call (wall) | median ns/call (CPU) | × lindelta (wall) | × lindelta (CPU) |")
    print("|---|---:|---:|---:|---:|")
    for name, r in med.items():
        print(f"| {name} | {r['real_time']:.0f} | {r['cpu_time']:.0f} | "
              f"{r['real_time'] / base['real_time']:.1f} | {r['cpu_time'] / base['cpu_time']:.1f} |")


if __name__ == "__main__":
    main()
