#!/usr/bin/env python3
"""Checks boost steps against the goals of docs/cascade/boost_controller.md ("Against the goals"),
on the unrounded figures of boost_step --json, so that a verdict is produced from the program and
not read off a rounded table.

  scripts/boost_goals.py BOOST_STEP --rpm 3000 --steps 1.20:130:170 1.59:170:210 [-- OPTIONS]
  scripts/boost_goals.py BOOST_STEP --held-3000 [-- --tc-speed 0.05 --tc-boost 0.3 --band 800]
  scripts/boost_goals.py --csv boost_sweep.csv

Each step is LOAD:FROM:TO at --rpm, the load in g/rev (0: wide-open throttle) and the boost in
kPa; the options after "--" go to every boost_step run (a tuning, --all, --setpoint ...), whose
traces go to one directory per step under --out. --held-3000 adds the nine held-air-mass steps
at 3000 rpm of the docs' table, --wot-3000 ten wide-open ones there. --csv checks the rows of the
sweep's CSV instead: its t90 and the limit's are whole milliseconds of the 1 ms trace, written
exactly, so t90 / limit is the run's; the fractions and the settling time have six decimals,
the steady-state error two (in kPa).

The goals, per cascade (the baseline is listed without a verdict):
  t90 at most 1.15 times the physical limit's, and at most 1.0 s at 3000 rpm;
  overshoot at most 5 % of the step;
  within 2 % of the step no later than 1.0 s after t90;
  steady-state error below 1 kPa;
  no sustained oscillation (half the peak-to-peak of the last second at most 2 % of the step,
  BoostStepMetrics::oscillating()).
Prints one line per step and controller with the missed goals, and a count per controller."""
import argparse
import csv
import json
import math
import os
import subprocess
import sys

HELD_3000 = ["1.20:130:170", "1.30:140:180", "1.40:150:190", "1.40:145:195", "1.50:160:200",
             "1.50:155:205", "1.59:165:205", "1.59:170:210", "1.70:180:220"]
WOT_3000 = ["0:120:160", "0:120:180", "0:120:200", "0:130:170", "0:120:190", "0:140:200",
            "0:130:210", "0:160:200", "0:150:210", "0:140:220"]


def missed(rpm, ratio, t90, overshoot, settling, sse_kpa, oscillation):
    """The goals a step misses, each with its figure; a missing figure misses its goal."""
    out = []
    if ratio is None or not ratio <= 1.15:
        out.append("t90/limit " + (f"{ratio:.3f}" if ratio is not None else "never" if t90 is None else "no limit"))
    if rpm == 3000 and (t90 is None or not t90 <= 1.0):
        out.append("t90 " + ("never" if t90 is None else f"{t90:.3f} s"))
    if overshoot is None or not overshoot <= 0.05:
        out.append("overshoot " + ("n/a" if overshoot is None else f"{100 * overshoot:.2f} %"))
    if settling is None or not settling <= 1.0:
        out.append("settling " + ("not within the run" if settling is None else f"{settling:.3f} s"))
    if sse_kpa is None or not abs(sse_kpa) < 1.0:
        out.append("steady-state error " + ("n/a" if sse_kpa is None else f"{sse_kpa:.2f} kPa"))
    if oscillation is None or not oscillation <= 0.02:
        out.append("oscillation " + ("n/a" if oscillation is None else f"{100 * oscillation:.1f} %"))
    return out


def percent(v):
    return " n/a" if v is None else f"{100 * v:4.1f}"


def line(rpm, load, a, b, name, figures, counts):
    ratio, t90, overshoot, settling, sse, osc = figures
    step = f"{rpm:.0f} rpm, {'wide open' if load == 0 else f'{load:.2f} g/rev'}, {a:.0f} -> {b:.0f} kPa"
    shown = f"{ratio:.3f}" if ratio is not None else "never" if t90 is None else "n/a"
    head = f"{step:36s} {name:44s} t90/limit {shown:>6s}, overshoot {percent(overshoot)} %, settling " + \
           ("  -  " if settling is None else f"{settling:5.3f}") + " s"
    if name.startswith("baseline"):
        print(head)
        return
    m = missed(rpm, ratio, t90, overshoot, settling, sse, osc)
    ok, total = counts.get(name, (0, 0))
    counts[name] = (ok + (not m), total + 1)
    print(head + ("  every goal met" if not m else "  misses: " + "; ".join(m)))


def from_runs(a, steps, counts):
    for rpm, spec in steps:
        try:
            load, lo, hi = (float(v) for v in spec.split(":"))
        except ValueError:
            sys.exit(f"boost_goals: a step is LOAD:FROM:TO, not {spec!r}")
        out = os.path.join(a.out, f"{rpm:g}_{load:g}_{lo:g}_{hi:g}")
        os.makedirs(out, exist_ok=True)
        cmd = [a.boost_step, "--rpm", str(rpm), "--load", str(load), "--from", str(lo), "--to", str(hi), "--json",
               "--out", out] + a.options
        run = subprocess.run(cmd, capture_output=True, text=True)
        if run.returncode != 0:
            sys.exit(f"boost_goals: {' '.join(cmd)} failed: {run.stderr.strip()}")
        if run.stderr.strip():
            print(run.stderr.strip(), file=sys.stderr)
        d = json.loads(run.stdout)
        for name, c in d["controllers"].items():
            line(rpm, load, lo, hi, name, (c["t90_over_limit"], c["t90_s"], c["overshoot"], c["settling_after_t90_s"],
                                          c["steady_state_error_kpa"], c["oscillation"]), counts)


def number(v):
    """A finite figure, or None (an empty, nan or inf field)."""
    try:
        x = float(v)
    except (TypeError, ValueError):
        return None
    return x if math.isfinite(x) else None


def from_csv(path, counts):
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    for r in rows:
        t90, limit = number(r["t90_s"]), number(r["limit_t90_s"])
        ratio = t90 / limit if t90 is not None and limit else None
        figures = (ratio, t90, number(r["overshoot"]), number(r["settling_after_t90_s"]),
                   number(r["steady_state_error_kpa"]), number(r["oscillation"]))
        line(float(r["engine_speed_rpm"]), float(r["air_per_rev_g"]), float(r["boost_from_kpa"]),
             float(r["boost_to_kpa"]), r["controller"], figures, counts)


def main():
    argv = sys.argv[1:]
    options = argv[argv.index("--") + 1:] if "--" in argv else []
    argv = argv[:argv.index("--")] if "--" in argv else argv
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("boost_step", nargs="?", help="the boost_step program")
    ap.add_argument("--rpm", type=float, default=3000.0)
    ap.add_argument("--steps", nargs="+", default=[], metavar="LOAD:FROM:TO")
    ap.add_argument("--held-3000", action="store_true", help="the nine held-air-mass steps at 3000 rpm")
    ap.add_argument("--wot-3000", action="store_true", help="ten wide-open steps at 3000 rpm")
    ap.add_argument("--csv", help="check the rows of boost_step --sweep's CSV instead")
    ap.add_argument("--out", default=".", help="where boost_step writes its traces, a directory per step")
    a = ap.parse_args(argv)
    a.options = options
    counts = {}
    if a.csv:
        from_csv(a.csv, counts)
    else:
        if not a.boost_step:
            ap.error("the boost_step program is needed unless --csv is given")
        steps = [(a.rpm, v) for v in a.steps]
        steps += [(3000.0, v) for v in (HELD_3000 if a.held_3000 else []) + (WOT_3000 if a.wot_3000 else [])]
        if not steps:
            ap.error("no steps: --steps, --held-3000 or --wot-3000")
        from_runs(a, steps, counts)
    for name, (ok, total) in counts.items():
        print(f"{name}: every goal met on {ok} of {total} steps")


if __name__ == "__main__":
    main()
