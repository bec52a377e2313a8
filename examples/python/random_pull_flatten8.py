#!/usr/bin/env python3
"""Run flatten8 with a random-pull policy written in Python: the same trials.jsonl, tables and
plots as `clothbench run flatten8` writes for the built-in policy.

  python3 examples/python/random_pull_flatten8.py [--out out/py_random] [--only exp1 exp2]
         [--max-iterations 30] [--jobs 2] [--seed 1]
"""

import argparse
import sys

import numpy as np

import clothbench as cb


class RandomPull:
    """Pulls a random cloth pixel by a random 2-8 cm in a random direction. Deterministic: the
    generator is re-seeded at every reset (one seed per trial, docs/architecture.md)."""

    name = "python-random-pull"

    def __init__(self, seed=1):
        self.seed = seed
        self.rng = np.random.default_rng(seed)

    def reset(self):
        self.rng = np.random.default_rng(self.seed)

    def decide(self, obs):
        if not obs.may_act:
            return cb.Decision(why="action budget spent")
        f = obs.frame
        vs, us = np.nonzero((f.mask == 255) & np.isfinite(f.depth))
        if len(us) == 0:
            return cb.Decision(halt="no_action", why="no cloth in view")
        k = self.rng.integers(len(us))
        u, v = float(us[k]), float(vs[k])
        z = f.depth[vs[k], us[k]]
        p = f.camera.world_T_camera @ np.append(f.camera.backproject(u, v, z), 1)
        angle, length = self.rng.uniform(0, 2 * np.pi), self.rng.uniform(0.02, 0.08)
        pull = cb.PullAction(grasp_point=p[:3],
                             displacement=[length * np.cos(angle), length * np.sin(angle)],
                             grasp_radius=0.015)
        return cb.Decision(actions=[pull], kind="pull", why="random",
                           details={"pixel": [u, v], "angle_rad": angle, "length_m": length})


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", default="out/py_random")
    ap.add_argument("--only", nargs="*", default=[])
    ap.add_argument("--max-iterations", type=int, default=30)
    ap.add_argument("--jobs", type=int, default=1)
    ap.add_argument("--seed", type=int, default=1)
    a = ap.parse_args()

    def progress(done, total, trial, failed):
        print("[%d/%d] %s%s" % (done, total, trial, " FAILED" if failed else ""),
              file=sys.stderr)

    s = cb.run_suite("flatten8", a.out, policy=lambda: RandomPull(a.seed), only=a.only,
                     max_iterations=a.max_iterations, jobs=a.jobs, progress=progress)
    print(s)
    print("tables:", a.out + "/tables.md")


if __name__ == "__main__":
    main()
