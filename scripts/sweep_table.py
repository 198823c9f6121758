#!/usr/bin/env python3
"""Prints boost_step's sweep CSV (boost_sweep.csv) as the Markdown table of
docs/cascade/boost_controller.md, so that the table is produced from the program, not typed.

  ./build/release/examples/boost_step --sweep --out DIR && scripts/sweep_table.py DIR/boost_sweep.csv
  scripts/sweep_table.py --controller "cascade physical + imc" --travel DEFAULT.csv FAST.csv
  scripts/sweep_table.py --controller "cascade physical + imc" --travel NO_RISE.csv \
      --travel-match "cascade physical + imc (no rise phase)" --travel-label "without the rise phase" DEFAULT.csv

--controller keeps one controller's rows (and drops the column); --travel adds the wastegate
travel, with the travel of the same step and controller in DEFAULT.csv in brackets
(--travel-match: of that controller instead; --travel-label: what the column's heading calls
DEFAULT.csv, "default tuning" unless given)."""
import argparse
import csv
import math


def controller_name(name):
    if name.startswith("baseline"):
        return "baseline"
    return name.removeprefix("cascade ").replace("imc", "IMC")


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("csv")
    ap.add_argument("--controller", help="only this controller's rows, as the CSV names it")
    ap.add_argument("--travel", metavar="DEFAULT_CSV", help="add the wastegate travel, DEFAULT_CSV's in brackets")
    ap.add_argument("--travel-match", metavar="NAME", help="the controller of DEFAULT_CSV to compare with")
    ap.add_argument("--travel-label", default="default tuning", help="the heading's name for DEFAULT_CSV")
    a = ap.parse_args()
    rows = list(csv.DictReader(open(a.csv, newline="")))
    key = lambda r: (r["engine_speed_rpm"], r["air_per_rev_g"], r["boost_from_kpa"], r["boost_to_kpa"], r["controller"])
    default = {key(r): r for r in csv.DictReader(open(a.travel, newline=""))} if a.travel else {}
    head = ["rpm", "load", "step [kPa]", "limit t90 [s]"] + ([] if a.controller else ["controller"])
    head += ["t90 [s]", "t90 / limit", "overshoot", "settling after t90 [s]", "ss error [kPa]", "oscillation"]
    if a.travel:
        head.append(f"wastegate travel ({a.travel_label})")
    print("| " + " | ".join(head) + " |")
    print("|" + "---|" * len(head))
    for r in rows:
        if a.controller and r["controller"] != a.controller:
            continue
        load = float(r["air_per_rev_g"])
        settle = float(r["settling_after_t90_s"])
        cells = [r["engine_speed_rpm"], "wide open" if load <= 0 else f"{load:.2f} g/rev",
                 f'{r["boost_from_kpa"]} -> {r["boost_to_kpa"]}', f'{float(r["limit_t90_s"]):.3f}']
        if not a.controller:
            cells.append(controller_name(r["controller"]))
        cells += [f'{float(r["t90_s"]):.3f}', f'{float(r["t90_over_limit"]):.2f}', f'{100 * float(r["overshoot"]):.1f} %',
                  "not settled" if math.isnan(settle) else f"{settle:.2f}", f'{float(r["steady_state_error_kpa"]):.2f}',
                  f'{100 * float(r["oscillation"]):.1f} %']
        if a.travel:
            d = default.get(key(r)[:-1] + (a.travel_match or r["controller"],))
            cells.append(f'{float(r["wastegate_travel"]):.2f}' + (f' ({float(d["wastegate_travel"]):.2f})' if d else ""))
        print("| " + " | ".join(cells) + " |")


if __name__ == "__main__":
    main()
