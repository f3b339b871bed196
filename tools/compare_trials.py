#!/usr/bin/env python3
"""Compare the trials of one campaign export (CSV) with another's: every trial of the first,
found by its key (shape, config_id, condition_index, repeat_index, engine) in the second, must
have the same conditions and measures. `make demo` uses it to check its fresh campaign against
the committed reference database. An export written before the engine column holds Bullet
trials (as the store's reader reads such a database). Prints one line; exit 1 when a trial
differs or is missing."""
import csv
import sys

KEY = ("shape", "config_id", "condition_index", "repeat_index", "engine")


def rows(path):
    with open(path, newline="") as f:
        trials = list(csv.DictReader(f))
    for r in trials:
        r.setdefault("engine", "bullet")
    return {tuple(r[k] for k in KEY): r for r in trials}


def main(new_path, ref_path):
    new, ref = rows(new_path), rows(ref_path)
    missing = [k for k in new if k not in ref]
    differ = []
    for k, r in new.items():
        if k in ref:
            cols = [c for c in r if r[c] != ref[k].get(c)]
            if cols:
                differ.append((k, cols))
    same = len(new) - len(missing) - len(differ)
    print(f"compare: {same} of {len(new)} trials of {new_path} identical to {ref_path}"
          f" ({len(differ)} differ, {len(missing)} not in it)")
    for k, cols in differ[:5]:
        print(f"  differs: {'/'.join(k)}: {', '.join(cols[:6])}")
    return 0 if same == len(new) else 1


if __name__ == "__main__":
    if len(sys.argv) != 3:
        sys.exit("usage: compare_trials.py NEW.csv REFERENCE.csv")
    sys.exit(main(sys.argv[1], sys.argv[2]))
