#!/usr/bin/env python3
"""Exit 0 when a merged Monte Carlo report is the whole run's, field by field and sample by
sample, except wall_time_s and runs_per_second (a merge's are the shards' summed time); else
print every difference and exit 1. With --shards, also check that those reports split the
runs between them (each holds some, none holds all), so that the merge had work to do.

    same_montecarlo_report.py WHOLE.json MERGED.json [--shards SHARD.json...]
"""
import json
import sys

MERGE_OWN = {"wall_time_s", "runs_per_second"}


def differences(a, b, where=""):
    if isinstance(a, dict) and isinstance(b, dict):
        for key in sorted(set(a) | set(b)):
            if where == "" and key in MERGE_OWN:
                continue
            if key not in b:
                yield f"{where}{key}: only in the whole run's report"
            elif key not in a:
                yield f"{where}{key}: only in the merged report"
            else:
                yield from differences(a[key], b[key], f"{where}{key}.")
    elif isinstance(a, list) and isinstance(b, list) and len(a) == len(b):
        for i, (x, y) in enumerate(zip(a, b)):
            yield from differences(x, y, f"{where.rstrip('.')}[{i}].")
    # bool is an int in Python: a true against a 1 is a difference all the same.
    elif a != b or isinstance(a, bool) != isinstance(b, bool):
        yield f"{where.rstrip('.')}: {json.dumps(a)} in the whole run, {json.dumps(b)} merged"


def main(argv):
    if len(argv) < 3 or (len(argv) > 3 and argv[3] != "--shards"):
        print(__doc__, file=sys.stderr)
        return 2
    with open(argv[1]) as f:
        whole = json.load(f)
    with open(argv[2]) as f:
        merged = json.load(f)
    found = list(differences(whole, merged))
    for d in found:
        print("differs:", d)
    if not whole.get("samples"):
        found.append("the whole run's report has no samples")
        print("the whole run's report has no samples: nothing was compared")
    for path in argv[4:]:
        with open(path) as f:
            shard = json.load(f)
        if not 0 < shard["runs"] < whole["runs"]:
            found.append(path)
            print(f"{path} holds {shard['runs']} of the {whole['runs']} runs: not a shard")
    if found:
        return 1
    print(f"same report: {whole['runs']} runs, {len(whole)} fields, every sample equal")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
