#!/usr/bin/env python3
"""Compares two run folders of one study (docs/cluster.md): a run made without shards and the
merge of its shards. Equal means: the trial records byte for byte once sorted by trial_id and
stripped of their timings (every "timings" member and "wall_time_s", as bench::WithoutTimings,
and members named *_ms or *_wall_s); every report file byte for byte, except what records how
and how fast the run was made: tables.md without what precedes its first section and without
its "How this was produced" and timing sections, summary.json without "run" and the timings, the
CSVs without their *_ms and wall_time_s columns, and the timing plots.
Prints one line per file compared; exit code 1 at the first difference, named.

usage: compare_runs.py RUN_A RUN_B
"""
import csv
import io
import json
import os
import sys

PROVENANCE_SECTIONS = ("## How this was produced", "## Median timings", "## Timing")
TIMING_COLUMNS = ("wall_time_s",)
SKIPPED = {"run.json", "timings.svg", "timings.png"}


def is_timing(key):
    return key in ("timings", "wall_time_s", "median_timings_ms") or key.endswith(
        ("_ms", "_wall_s"))


def without_timings(j):
    if isinstance(j, dict):
        return {k: without_timings(v) for k, v in j.items() if not is_timing(k)}
    if isinstance(j, list):
        return [without_timings(v) for v in j]
    return j


def records(path):
    out = []
    with open(path, encoding="utf-8") as f:
        for line in f:
            if line.strip():
                out.append(json.loads(line))
    out.sort(key=lambda r: r["trial_id"])
    return [json.dumps(without_timings(r), sort_keys=True) for r in out]


def tables(path):
    # the title and what precedes the first section (the dual-arm report's provenance) too
    keep, lines = False, []
    with open(path, encoding="utf-8") as f:
        for line in f:
            if line.startswith("## "):
                keep = not line.startswith(PROVENANCE_SECTIONS)
            if keep:
                lines.append(line)
    return "".join(lines)


def summary(path):
    with open(path, encoding="utf-8") as f:
        j = json.load(f)
    j.pop("run", None)
    return json.dumps(without_timings(j), sort_keys=True)


def table_csv(path):
    with open(path, encoding="utf-8", newline="") as f:
        rows = list(csv.reader(f))
    if not rows:
        return ""
    keep = [i for i, name in enumerate(rows[0])
            if not name.endswith("_ms") and name not in TIMING_COLUMNS]
    out = io.StringIO()
    csv.writer(out).writerows([[r[i] for i in keep if i < len(r)] for r in rows])
    return out.getvalue()


def raw(path):
    with open(path, "rb") as f:
        return f.read()


def view(rel, path):
    name = os.path.basename(rel)
    if rel == "trials.jsonl":
        return records(path)
    if name == "tables.md":
        return tables(path)
    if name == "summary.json":
        return summary(path)
    if name.endswith(".csv"):
        return table_csv(path)
    return raw(path)


def files(root):
    out = set()
    for d, _, names in os.walk(root):
        for n in names:
            rel = os.path.relpath(os.path.join(d, n), root)
            if rel not in SKIPPED:
                out.add(rel)
    return out


def main():
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    a, b = sys.argv[1], sys.argv[2]
    fa, fb = files(a), files(b)
    if fa != fb:
        print(f"compare: different files: only in {a}: {sorted(fa - fb)}; "
              f"only in {b}: {sorted(fb - fa)}")
        return 1
    for rel in sorted(fa):
        va, vb = view(rel, os.path.join(a, rel)), view(rel, os.path.join(b, rel))
        if va != vb:
            if isinstance(va, list):
                first = next((i for i, (x, y) in enumerate(zip(va, vb)) if x != y),
                             min(len(va), len(vb)))
                print(f"compare: {rel} differs at sorted record {first + 1}")
            else:
                print(f"compare: {rel} differs")
            return 1
        print(f"compare: {rel} equal")
    print(f"compare: {len(fa)} files equal ({a} vs {b})")
    return 0


if __name__ == "__main__":
    sys.exit(main())
