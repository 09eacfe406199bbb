#!/usr/bin/env python3
"""CLI fuzz of lindelta_ctrl: every flag of every subcommand, read from the
program's own --help (CLI11), against hostile values.

    cli_fuzz.py LINDELTA_CTRL --config CONFIG.yaml [--jobs N] [--timeout S]

Each flag (and positional) gets each of: the value missing, nan, inf, -1, 0,
1e308, abc, "" (a flag that takes no value gets them as a stray word after
it). Every invocation must end with exactly one line on stderr and one of the
non-zero exit statuses the --help footer documents (run/exit_status.hpp);
never a signal, a hang (per-invocation timeout), exit 0 or a run reporting
"completed". A value the flag accepts must then fail for the base command's
own reason, chosen to fail fast and late: run on the simulated bus with a
heartbeat loss injected on the path (after bring-up, planning and the approach), plan to
/dev/full, identify and plot on folders without run.csv, calibrate on a missing
MEAS.csv (its --poses flags: poses to /dev/full).
"""
import argparse
import os
import re
import shutil
import subprocess
import sys
import tempfile
from concurrent.futures import ThreadPoolExecutor

VALUES = [None, "nan", "inf", "-1", "0", "1e308", "abc", ""]  # None: the value is missing

# Per subcommand: the base arguments, as (flag, value-or-None) pairs; a pair is
# left out when its flag is the one under test. "{dir}" is the invocation's own
# empty working folder, "{config}" the config given.
BASE = {
    "": [("plan", None), ("--trajectory", "load-x"), ("--out", "/dev/full")],  # after a top-level flag
    "run": [("--config", "{config}"), ("--bus", "sim"), ("--no-pace", None), ("--no-plot", None),
            ("--no-realtime", None), ("--sim-fault", "heartbeat:1@path"), ("--out", "{dir}/out")],
    "plan": [("--config", "{config}"), ("--trajectory", "load-x"), ("--out", "/dev/full")],
    "identify": [("--config", "{config}"), ("{dir}/no-run", None), ("--out", "{dir}/id/ID.yaml")],
    "calibrate": [("--config", "{config}"), ("{dir}/no-meas.csv", None), ("--out", "{dir}/cal/CAL.yaml")],
    "plot": [],
}
# A flag that only means something with a pick-and-place job is fuzzed with
# one (the job's own flags left out when one is under test).
JOB = [("--pick-place", None), ("--pick", "0.1,0,-0.98"), ("--place", "-0.1,0.05,-0.98")]
JOB_FLAGS = {"--pick", "--place", "--lift", "--blend", "--cycles", "--profile", "--jerk", "--scaling"}
NOT_WITH_A_JOB = {"--trajectory", "--duration"}
# And once each with a good value but no job: a usage error naming it, never ignored.
GOOD = {"--pick": "0.1,0,-0.98", "--place": "-0.1,0.05,-0.98", "--lift": "0.02", "--blend": "0.01",
        "--cycles": "2", "--profile": "jerk-limited", "--jerk": "1000", "--scaling": "s.csv"}
# calibrate's pose flags are fuzzed writing poses (to /dev/full: it fails late),
# run's calibration flags with --trajectory calibration.
POSES_BASE = [("--config", "{config}"), ("--poses", "8"), ("--out", "/dev/full")]
POSES_FLAGS = {"--poses", "--uniform", "--seed"}
CALIBRATION_FLAGS = {"--poses", "--hold", "--poses-file"}
GOOD.update({"--poses": "20", "--hold": "0.5", "--poses-file": "poses.csv"})
# Flags left out of the fuzz and why.
SKIP = {"-h": "prints the help, exit 0", "--help": "prints the help, exit 0"}
# `run --bus X` for X not "sim" is refused with the sim-only base flags: fuzz it without them.
SIM_ONLY = {"--no-pace", "--sim-fault", "--sim-sdo-delay"}


def parse_help(text):
    """(options, positionals, subcommands, statuses) from a CLI11 help text."""
    options, positionals, subs, statuses = [], [], [], set()
    section = None
    for line in text.splitlines():
        if re.match(r"^[A-Z][A-Za-z ]*:$", line):
            section = line[:-1]
            continue
        if re.match(r"^ {6,}\S", line) and section == "Options" and options:  # the help of a long option
            names, tv, text = options[-1]
            options[-1] = (names, tv, text + " " + line.strip())
            continue
        m = re.match(r"^  (\S+)(?: +(\S+))?", line)
        if not m:
            continue
        first, second = m.group(1), m.group(2) or ""
        if section == "Options" and first.startswith("-"):
            takes_value = bool(re.match(r"^[A-Z]+", second))
            options.append((first.split(","), takes_value, line))
        elif section == "Positionals":
            positionals.append((first, line))
        elif section == "Subcommands":
            subs.append(first)
        elif section == "Exit status" and first.isdigit():
            statuses.add(int(first))
    return options, positionals, subs, statuses


def numeric_range(help_line):
    """(lo, lo_open, hi, hi_open, integer) of a numeric option from its help line, else None."""
    m = re.search(r"\bINT in \[([-0-9]+) - ([-0-9]+)\]", help_line)
    if m:
        return float(m.group(1)), False, float(m.group(2)), False, True
    m = re.search(r"\(in ([\[(])([-+0-9.e]+), ([-+0-9.e]+)([\])])", help_line)
    if m and re.search(r"\b(FLOAT|INT|NUMBER)\b", help_line):
        return float(m.group(2)), m.group(1) == "(", float(m.group(3)), m.group(4) == ")", False
    if re.search(r"^  \S+ +(FLOAT|INT|NUMBER)\b", help_line):
        sys.exit(f"cli_fuzz: a numeric option without a range in its help: {help_line.strip()}")
    return None


def in_range(value, r):
    """Whether `value` (text) is a number the range `r` accepts."""
    try:
        v = float(value)
    except ValueError:
        return False
    if v != v or v in (float("inf"), float("-inf")):
        return False
    lo, lo_open, hi, hi_open, integer = r
    if integer and v != int(v):
        return False
    return (v > lo if lo_open else v >= lo) and (v < hi if hi_open else v <= hi)


def help_of(exe, args):
    p = subprocess.run([exe] + args + ["--help"], capture_output=True, text=True, timeout=30)
    if p.returncode != 0:
        sys.exit(f"cli_fuzz: {' '.join(args)} --help exits {p.returncode}")
    return p.stdout


def cases(exe):
    """(subcommand, name, takes_value, positional) for every flag and positional."""
    top_opts, _, subs, statuses = parse_help(help_of(exe, []))
    out = [("", names[-1], tv, False, numeric_range(line)) for names, tv, line in top_opts]
    for sub in subs:
        opts, pos, _, _ = parse_help(help_of(exe, [sub]))
        out += [(sub, names[-1], tv, False, numeric_range(line)) for names, tv, line in opts]
        out += [(sub, p, True, True, numeric_range(line)) for p, line in pos]
    return [c for c in out if c[1] not in SKIP], subs, statuses


CONFIG = ""


def command(exe, sub, name, takes_value, positional, value, folder):
    if value and "/" not in value and value != "<no job>":  # a path value names a folder that exists and is not empty
        os.makedirs(os.path.join(folder, value, "keep"), exist_ok=True)
    base = BASE.get(sub, [])
    if name in JOB_FLAGS and sub in ("plan", "run") and value != "<no job>":
        base = [(f, v) for f, v in base if f not in NOT_WITH_A_JOB] + JOB
    if sub == "calibrate" and name in POSES_FLAGS:
        base = POSES_BASE
    if sub == "run" and name in CALIBRATION_FLAGS and value != "<no job>":
        base = base + [("--trajectory", "calibration")]
    if value == "<no job>":
        value = GOOD[name]
    base = [(f, v) for f, v in base if f != name]
    if sub == "run" and name == "--bus":
        base = [(f, v) for f, v in base if f not in SIM_ONLY]
    if positional:
        base = [(f, v) for f, v in base if not (f.startswith("{") and v is None)]  # the base's own positional
    args = [exe] + ([sub] if sub else [])
    if sub == "" and value is None:  # a top-level flag without its value: nothing after it
        args += [name]
    elif sub == "":  # a top-level flag goes before the subcommand (the config too, unless under test)
        if name != "--config":
            args += ["--config", "{config}"]
        tail = []
        for f, v in base:
            tail += [f] + ([v] if v is not None else [])
        mid = [name] + ([value] if value is not None else [])
        args += mid + tail
    else:
        for f, v in base:
            args += [f] + ([v] if v is not None else [])
        if positional:
            args += [] if value is None else [value]
        else:
            args += [name] + ([] if value is None else [value])  # last: "missing" means at the end
    return [a.replace("{dir}", folder).replace("{config}", CONFIG) for a in args]


def run_one(exe, case, value, root, timeout, statuses):
    sub, name, takes_value, positional, rng = case
    folder = tempfile.mkdtemp(dir=root)
    args = command(exe, sub, name, takes_value, positional, value, folder)
    label = f"{(sub + ' ') if sub else ''}{name} {'<missing>' if value is None else value if value == '<no job>' else repr(value)}"
    try:
        p = subprocess.run(args, capture_output=True, text=True, timeout=timeout, cwd=folder,
                           stdin=subprocess.DEVNULL)
    except subprocess.TimeoutExpired:
        return label, None, f"hang: no exit within {timeout} s", args, ""
    finally:
        shutil.rmtree(folder, ignore_errors=True)
    err = p.stderr.rstrip("\n")
    lines = err.split("\n") if err else []
    problem = None
    if p.returncode < 0:
        problem = f"killed by signal {-p.returncode}"
    elif p.returncode == 0:
        problem = "exit 0"
    elif "outcome: completed" in p.stdout:
        problem = "the run reports completed"
    elif p.returncode not in statuses:
        problem = f"exit {p.returncode} is not a documented status"
    elif len(lines) != 1 or not lines[0].strip():
        problem = f"{len(lines)} lines on stderr, expected one"
    elif p.returncode == 1:
        problem = "exit 1 (an error lindelta_ctrl did not classify)"
    elif value == "<no job>":
        if p.returncode != 2 or name not in lines[0]:
            problem = f"exit {p.returncode}: {name} without a job must be a usage error naming it"
    elif takes_value and (value is None or value == "" or (rng and not in_range(value, rng))):
        # Nothing, an empty word, or a number the flag's range (its --help) refuses: a usage error naming it.
        if p.returncode != 2:
            problem = f"exit {p.returncode}, expected 2 (usage) for this value"
        elif name not in lines[0]:
            problem = f"the message does not name {name}"
    elif takes_value and rng and p.returncode == 2 and name in lines[0]:
        problem = f"a value in the range of {name}'s --help refused as a usage error"
    return label, p.returncode, problem, args, err


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("exe")
    ap.add_argument("--config", required=True, help="a valid config (the base commands use it)")
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("--timeout", type=float, default=30)
    ap.add_argument("--min-cases", type=int, default=1,
                    help="fail unless --help yields at least this many invocations (a broken --help parse must not pass)")
    a = ap.parse_args()
    exe = os.path.abspath(a.exe)
    global CONFIG
    CONFIG = os.path.abspath(a.config)
    all_cases, subs, statuses = cases(exe)
    documented = sorted(s for s in statuses if s != 0)
    if not documented or 0 not in statuses:
        sys.exit("cli_fuzz: no exit-status table in --help")
    root = tempfile.mkdtemp(prefix="lindelta-cli-fuzz-")
    work = [(c, v) for c in all_cases for v in VALUES]
    work += [(c, "<no job>") for c in all_cases if c[0] in ("plan", "run") and c[1] in GOOD
             and (c[1] not in CALIBRATION_FLAGS or c[0] == "run")]
    if len(work) < a.min_cases:
        print(f"FAIL cli_fuzz: only {len(work)} invocations from --help ({len(all_cases)} flags and positionals of "
              f"{len(subs)} subcommands: {', '.join(subs) or 'none'}), fewer than --min-cases {a.min_cases}")
        return 1
    with ThreadPoolExecutor(max_workers=a.jobs) as pool:
        results = list(pool.map(lambda cv: run_one(exe, cv[0], cv[1], root, a.timeout, set(documented)), work))
    shutil.rmtree(root, ignore_errors=True)
    by_status = {}
    failures = [r for r in results if r[2]]
    for label, rc, problem, args, err in results:
        by_status[rc] = by_status.get(rc, 0) + 1
    flags = sorted({(c[0], c[1]) for c in all_cases})
    print(f"cli_fuzz: {len(results)} invocations: {len(flags)} flags and positionals of "
          f"{len(subs)} subcommands ({', '.join(subs)}) and the top level × {len(VALUES)} values, "
          f"and {len(results) - len(flags) * len(VALUES)} job flags without a job")
    print("cli_fuzz: exit statuses: " + ", ".join(f"{k}: {v}" for k, v in sorted(by_status.items(), key=lambda kv: (kv[0] is None, kv[0] or 0))))
    print(f"cli_fuzz: documented non-zero statuses (from --help): {documented}")
    accepted = [r[0] for r in results if not r[2] and r[1] != 2]
    print(f"cli_fuzz: {len(accepted)} invocations got past the command line (ending for the base command's reason):")
    for i in range(0, len(accepted), 6):
        print("  " + " · ".join(accepted[i:i + 6]))
    for label, rc, problem, args, err in failures:
        print(f"FAIL {label}: {problem}\n  command: {' '.join(repr(x) if not x or ' ' in x else x for x in args)}\n"
              f"  stderr: {err!r}")
    if failures:
        print(f"cli_fuzz: {len(failures)} of {len(results)} invocations failed")
        return 1
    print(f"cli_fuzz: all {len(results)} invocations ended with one line on stderr and a documented non-zero status")
    return 0


if __name__ == "__main__":
    sys.exit(main())
