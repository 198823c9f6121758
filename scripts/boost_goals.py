#!/usr/bin/env python3
"""Checks boost steps against the goals of docs/cascade/boost_controller.md ("Against the goals"),
on the unrounded figures of boost_step --json, so that a verdict is produced from the program and
not read off a rounded table.

  scripts/boost_goals.py BOOST_STEP --rpm 3000 --steps 1.20:130:170 1.59:170:210 [-- OPTIONS]
  scripts/boost_goals.py BOOST_STEP --held-3000 [-- --tc-speed 0.05 --tc-boost 0.3 --band 800]
  scripts/boost_goals.py --csv boost_sweep.csv

Each step is LOAD:FROM:TO, the load in g/rev (0: wide-open throttle) and the boost in kPa; the
options after "--" go to every boost_step run (a tuning, --all, --setpoint ...). --held-3000 runs
the nine held-air-mass steps at 3000 rpm of the docs' table, --wot-3000 the ten wide-open ones.
--csv checks the rows of the sweep's CSV instead (its t90 / limit from the two rounded times).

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
import subprocess
import sys

HELD_3000 = ["1.20:130:170", "1.30:140:180", "1.40:150:190", "1.40:145:195", "1.50:160:200",
             "1.50:155:205", "1.59:165:205", "1.59:170:210", "1.70:180:220"]
WOT_3000 = ["0:120:160", "0:120:180", "0:120:200", "0:130:170", "0:120:190", "0:140:200",
            "0:130:210", "0:160:200", "0:150:210", "0:140:220"]


def missed(rpm, ratio, t90, overshoot, settling, sse_kpa, oscillation):
    """The goals a step misses, each with its figure."""
    out = []
    if ratio is None or not ratio <= 1.15:
        out.append("t90/limit " + ("never" if ratio is None else f"{ratio:.3f}"))
    if rpm == 3000 and (t90 is None or not t90 <= 1.0):
        out.append("t90 " + ("never" if t90 is None else f"{t90:.3f} s"))
    if not overshoot <= 0.05:
        out.append(f"overshoot {100 * overshoot:.2f} %")
    if settling is None or not settling <= 1.0:
        out.append("settling " + ("not within the run" if settling is None else f"{settling:.3f} s"))
    if sse_kpa is None or not abs(sse_kpa) < 1.0:
        out.append("steady-state error " + ("n/a" if sse_kpa is None else f"{sse_kpa:.2f} kPa"))
    if not oscillation <= 0.02:
        out.append(f"oscillation {100 * oscillation:.1f} %")
    return out


def line(rpm, load, a, b, name, figures, counts):
    ratio, t90, overshoot, settling, sse, osc = figures
    step = f"{rpm:.0f} rpm, {'wide open' if load == 0 else f'{load:.2f} g/rev'}, {a:.0f} -> {b:.0f} kPa"
    shown = "never" if ratio is None else f"{ratio:.3f}"
    head = f"{step:36s} {name:44s} t90/limit {shown:>6s}, overshoot {100 * overshoot:4.1f} %, settling " + \
           ("  -  " if settling is None else f"{settling:5.3f}") + " s"
    if name.startswith("baseline"):
        print(head)
        return
    m = missed(rpm, ratio, t90, overshoot, settling, sse, osc)
    ok, total = counts.get(name, (0, 0))
    counts[name] = (ok + (not m), total + 1)
    print(head + ("  every goal met" if not m else "  misses: " + "; ".join(m)))


def from_runs(a, counts):
    for spec in a.steps:
        try:
            load, lo, hi = (float(v) for v in spec.split(":"))
        except ValueError:
            sys.exit(f"boost_goals: a step is LOAD:FROM:TO, not {spec!r}")
        cmd = [a.boost_step, "--rpm", str(a.rpm), "--load", str(load), "--from", str(lo), "--to", str(hi), "--json",
               "--out", a.out] + a.options
        run = subprocess.run(cmd, capture_output=True, text=True)
        if run.returncode != 0:
            sys.exit(f"boost_goals: {' '.join(cmd)} failed: {run.stderr.strip()}")
        if run.stderr.strip():
            print(run.stderr.strip(), file=sys.stderr)
        d = json.loads(run.stdout)
        for name, c in d["controllers"].items():
            line(a.rpm, load, lo, hi, name, (c["t90_over_limit"], c["t90_s"], c["overshoot"], c["settling_after_t90_s"],
                                            c["steady_state_error_kpa"], c["oscillation"]), counts)


def number(v):
    return None if v in ("", "nan", "inf") else float(v)


def from_csv(path, counts):
    for r in csv.DictReader(open(path, newline="")):
        t90, limit = number(r["t90_s"]), number(r["limit_t90_s"])
        ratio = t90 / limit if t90 is not None and limit else None
        line(float(r["engine_speed_rpm"]), float(r["air_per_rev_g"]), float(r["boost_from_kpa"]), float(r["boost_to_kpa"]),
             r["controller"], (ratio, t90, float(r["overshoot"]), number(r["settling_after_t90_s"]),
                               number(r["steady_state_error_kpa"]), float(r["oscillation"])), counts)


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
    ap.add_argument("--out", default=".", help="where boost_step writes its traces (default: here)")
    a = ap.parse_args(argv)
    a.options = options
    counts = {}
    if a.csv:
        from_csv(a.csv, counts)
    else:
        if not a.boost_step:
            ap.error("the boost_step program is needed unless --csv is given")
        if a.held_3000 or a.wot_3000:
            a.rpm = 3000.0
        a.steps += (HELD_3000 if a.held_3000 else []) + (WOT_3000 if a.wot_3000 else [])
        if not a.steps:
            ap.error("no steps: --steps, --held-3000 or --wot-3000")
        from_runs(a, counts)
    for name, (ok, total) in counts.items():
        print(f"{name}: every goal met on {ok} of {total} steps")


if __name__ == "__main__":
    main()
