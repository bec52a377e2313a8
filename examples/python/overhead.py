#!/usr/bin/env python3
"""The binding's overhead: capture() at VGA from Python against the same loop inside C++, and a
flatten8 trial driven by a Python policy (deciding as the built-in one) against the built-in
policy, as wall-time ratios. Timings depend on the machine and its load: report them with both.

  python3 examples/python/overhead.py [--captures 40] [--max-iterations 30] [--state exp1]
"""

import argparse
import json
import tempfile
import time

import clothbench as cb


class PythonSingleArm:
    """The built-in single-arm pull's decisions, made through a Python object."""
    name = "python-single-arm"

    def __init__(self):
        self.inner = cb.SingleArmPullPolicy()

    def reset(self):
        self.inner.reset()

    def decide(self, obs):
        d = self.inner.decide(obs)
        return cb.Decision(actions=list(d.actions), halt=d.halt, why=d.why, kind=d.kind,
                           details=d.details)


def trial_wall(out, state, iters, policy):
    cb.run_suite("flatten8", out, policy=policy, only=[state], methods=["geometry"],
                 max_iterations=iters, write_strips=False, write_report=False)
    with open(out + "/trials.jsonl") as f:
        rec = json.loads(f.readline())
    return rec["timings"]["wall_time_s"], cb.without_timings(rec)


def describe(rec):
    return "%d actions, halt %s" % (rec["actions"], rec["halt"])


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--captures", type=int, default=40)
    ap.add_argument("--max-iterations", type=int, default=30)
    ap.add_argument("--state", default="exp1")
    a = ap.parse_args()

    for rgb in (False, True):
        spec = cb.cell_spec(snapshot=cb.flatten8_state(a.state), framing="follow_cloth",
                            table_size=(4, 4), render_rgb=rgb)
        cell = cb.make_cell(spec)
        cell.capture()  # the first frame makes the OSMesa context
        cpp = cb._capture_loop_seconds(cell, a.captures)
        t0 = time.perf_counter()
        for _ in range(a.captures):
            f = cell.capture()
            f.depth, f.mask  # the arrays, as a user would read them
        py = time.perf_counter() - t0
        print("capture() 640x480%s: C++ %.2f ms, Python %.2f ms per call (ratio %.3f)"
              % (" + rgb" if rgb else "", 1e3 * cpp / a.captures, 1e3 * py / a.captures, py / cpp))

    d = tempfile.mkdtemp(prefix="clothbench_overhead_")
    w_cpp, r_cpp = trial_wall(d + "/built_in", a.state, a.max_iterations, None)
    w_py, r_py = trial_wall(d + "/python", a.state, a.max_iterations, PythonSingleArm)
    r_cpp.pop("policy")
    r_py.pop("policy")
    print("flatten8 %s/geometry (%s), %d actions at most: built-in %.2f s, Python policy %.2f s "
          "(ratio %.3f); records equal: %s"
          % (a.state, describe(r_cpp), a.max_iterations, w_cpp, w_py, w_py / w_cpp,
             r_cpp == r_py))


if __name__ == "__main__":
    main()
