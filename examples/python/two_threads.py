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
    ap.add_argument("--pulls", type=int, default=3, help="actions per cell")
    a = ap.parse_args()
    # warm up (first OSMesa context, imports) outside the timing
    work("exp1", 0, [])

    done = []
    t0, c0 = time.perf_counter(), time.process_time()
    work("exp1", a.pulls, done)
    work("exp2", a.pulls, done)
    serial, serial_cpu = time.perf_counter() - t0, time.process_time() - c0

    done2 = []
    t0, c0 = time.perf_counter(), time.process_time()
    threads = [threading.Thread(target=work, args=(s, a.pulls, done2)) for s in ("exp1", "exp2")]
    for t in threads:
        t.start()
    # Python work on the main thread meanwhile: it only advances while the workers have
    # released the GIL (they spend nearly all their time in C++)
    spins = 0
    while any(t.is_alive() for t in threads):
        spins += 1
        time.sleep(0.001)
    for t in threads:
        t.join()
    parallel, parallel_cpu = time.perf_counter() - t0, time.process_time() - c0
    print("one after the other: %.2f s wall (%.2f s CPU), two threads: %.2f s wall (%.2f s CPU, "
          "%.2f cores busy), speed-up %.2fx; main-thread wake-ups meanwhile %d; actions %s / %s"
          % (serial, serial_cpu, parallel, parallel_cpu, parallel_cpu / parallel,
             serial / parallel, spins, done, sorted(done2)))


if __name__ == "__main__":
    main()
