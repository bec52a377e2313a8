#!/usr/bin/env python3
"""Two Python threads, one cell each: the GIL is released while a cell simulates, renders or
parses, so the two run on two cores. Prints the wall time of the work done one cell after the
other and on two threads, and the speed-up.

  python3 examples/python/two_threads.py [--pulls 2]
"""

import argparse
import threading
import time

import clothbench as cb


def work(state, pulls, out):
    cell = cb.make_cell(cb.cell_spec(snapshot=cb.flatten8_state(state), framing="follow_cloth",
                                     table_size=(4, 4), render_rgb=False))
    policy = cb.SingleArmPullPolicy()
    rec = cb.run_episode(cell, policy, max_iterations=pulls)
    out.append(rec["actions"])


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--pulls", type=int, default=2, help="actions per cell")
    a = ap.parse_args()
    # warm up (first OSMesa context, imports) outside the timing
    work("exp1", 0, [])

    done = []
    t0 = time.perf_counter()
    work("exp1", a.pulls, done)
    work("exp2", a.pulls, done)
    serial = time.perf_counter() - t0

    done2 = []
    t0 = time.perf_counter()
    threads = [threading.Thread(target=work, args=(s, a.pulls, done2)) for s in ("exp1", "exp2")]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    parallel = time.perf_counter() - t0
    print("one after the other: %.2f s, two threads: %.2f s, speed-up %.2fx (actions %s / %s)"
          % (serial, parallel, serial / parallel, done, sorted(done2)))


if __name__ == "__main__":
    main()
