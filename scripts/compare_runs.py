#!/usr/bin/env python3
"""Compares two suite runs trial by trial (docs/hardware.md, "The emulated cell").

Reads <run>/trials.jsonl of both runs (the one record format, docs/trials_format.md) and writes a
Markdown table: per trial the halt, the actions, the wrinkles perception saw at each iteration,
the gripper touch after each action, the final referee figures, simulated and wall time; and
whether the two runs made the same decisions. Usage:
    scripts/compare_runs.py RUN_A RUN_B --names A B [--out FILE]
"""
import argparse
import json
import sys


def load(run):
    trials = {}
    with open(run + "/trials.jsonl") as f:
        for line in f:
            t = json.loads(line)
            trials[t["trial_id"]] = t
    return trials


def summary(t):
    its = t.get("iterations", [])
    wrinkles = [(it.get("perception") or {}).get("wrinkle_count") for it in its]
    actions = [(a.get("label"), a["outcome"]["status"], a["outcome"].get("touch"))
               for it in its for a in it.get("actions", [])]
    decisions = [((it.get("decision") or {}).get("details") or {}).get("kind") for it in its]
    referee = (its[-1].get("referee") if its else None) or {}
    return {
        "halt": t.get("halt"), "status": t.get("status"), "wrinkles": wrinkles,
        "actions": actions, "decisions": decisions,
        "height_mm": referee.get("max_wrinkle_height", float("nan")) * 1e3,
        "coverage": referee.get("coverage", float("nan")),
        "sim_s": t.get("sim_time_s"), "wall_s": t["timings"]["wall_time_s"],
    }


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("run_a")
    ap.add_argument("run_b")
    ap.add_argument("--names", nargs=2, default=["A", "B"])
    ap.add_argument("--out")
    args = ap.parse_args()
    a, b = load(args.run_a), load(args.run_b)
    ids = sorted(set(a) | set(b))
    na, nb = args.names
    lines = [f"| trial | halt {na} / {nb} | actions (label, status, touch) {na} / {nb} same | "
             f"wrinkles per iteration {na} / {nb} | final max wrinkle height [mm] {na} / {nb} | "
             f"final coverage {na} / {nb} | sim time [s] {na} / {nb} | wall time [s] {na} / {nb} |",
             "|---|---|---|---|---|---|---|---|"]
    same = 0
    for i in ids:
        if i not in a or i not in b:
            lines.append(f"| {i} | only in {na if i in a else nb} | | | | | | |")
            continue
        x, y = summary(a[i]), summary(b[i])
        decided_alike = (x["halt"] == y["halt"] and x["actions"] == y["actions"] and
                         x["wrinkles"] == y["wrinkles"] and x["decisions"] == y["decisions"])
        same += decided_alike
        lines.append(
            f"| {i} | {x['halt']} / {y['halt']} | {len(x['actions'])} / {len(y['actions'])} "
            f"{'yes' if x['actions'] == y['actions'] else 'NO'} | {x['wrinkles']} / {y['wrinkles']} | "
            f"{x['height_mm']:.2f} / {y['height_mm']:.2f} | {x['coverage']:.4f} / {y['coverage']:.4f} | "
            f"{x['sim_s']:.3f} / {y['sim_s']:.3f} | {x['wall_s']:.1f} / {y['wall_s']:.1f} |")
    both = sum(1 for i in ids if i in a and i in b)
    text = (f"Same decisions (halt, perceived wrinkles, decision kinds, actions with their "
            f"outcomes and touch) in {same} of {both} trials.\n\n" + "\n".join(lines) + "\n")
    if args.out:
        with open(args.out, "w") as f:
            f.write(text)
    sys.stdout.write(text)


if __name__ == "__main__":
    main()
