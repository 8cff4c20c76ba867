#!/usr/bin/env python3
"""Compares two Monte Carlo reports (drm1-server montecarlo --report) run by run.

    bench/compare_montecarlo.py BEFORE.json AFTER.json [--tolerance-m 1.0]

Each run of one report is matched with the same run (and seed) of the other: the touchdown
points (touchdown_east_m, touchdown_north_m) must lie within the tolerance of each other and the
outcome (landed, crashed) must be the same. Prints the largest differences of the touchdown
point, the release point and the propellant left; exits 1 when a run differs beyond the
tolerance, changes outcome, or is missing from one report.
"""
import argparse
import json
import math
import sys


def by_run(report):
    return {s["run"]: s for s in report["samples"]}


def distance(a, b, east, north):
    if any(s.get(k) is None for s in (a, b) for k in (east, north)):
        return math.nan
    return math.hypot(a[east] - b[east], a[north] - b[north])


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("before")
    ap.add_argument("after")
    ap.add_argument("--tolerance-m", type=float, default=1.0)
    args = ap.parse_args()
    with open(args.before) as f:
        before = json.load(f)
    with open(args.after) as f:
        after = json.load(f)
    b, a = by_run(before), by_run(after)
    failures = []
    if set(b) != set(a):
        failures.append(f"runs differ: {sorted(set(b) ^ set(a))[:10]}")
    worst = {"touchdown": (0.0, None), "release": (0.0, None), "propellant": (0.0, None)}
    identical = 0
    for run in sorted(set(b) & set(a)):
        x, y = b[run], a[run]
        if x["seed"] != y["seed"]:
            failures.append(f"run {run}: seeds differ")
            continue
        if (x["landed"], x["crashed"]) != (y["landed"], y["crashed"]):
            failures.append(f"run {run}: landed/crashed {x['landed']}/{x['crashed']} -> "
                            f"{y['landed']}/{y['crashed']}")
        d = distance(x, y, "touchdown_east_m", "touchdown_north_m")
        if x["landed"] and not (d <= args.tolerance_m):
            failures.append(f"run {run}: touchdown {d:.4g} m apart")
        r = distance(x, y, "release_downrange_m", "release_crossrange_m")
        p = abs((x.get("propellant_left_kg") or 0.0) - (y.get("propellant_left_kg") or 0.0))
        for key, value in (("touchdown", d), ("release", r), ("propellant", p)):
            if not math.isnan(value) and value > worst[key][0]:
                worst[key] = (value, run)
        identical += x == y
    print(f"runs compared: {len(set(b) & set(a))}, identical samples: {identical}")
    print(f"landed {before['landed']} -> {after['landed']}, crashed {before['crashed']} -> "
          f"{after['crashed']}, failed {before['failed']} -> {after['failed']}")
    for key, unit in (("touchdown", "m"), ("release", "m"), ("propellant", "kg")):
        value, run = worst[key]
        print(f"largest {key} difference: {value:.3g} {unit}" + (f" (run {run})" if run is not None else ""))
    for line in failures[:20]:
        print("FAIL", line)
    if failures:
        print(f"{len(failures)} failures (tolerance {args.tolerance_m} m)")
        return 1
    print(f"every touchdown within {args.tolerance_m} m, outcomes the same")
    return 0


if __name__ == "__main__":
    sys.exit(main())
