"""The GIL is released while a cell simulates, renders or parses: another Python thread runs
meanwhile (the speed-up itself is measured by examples/python/two_threads.py)."""

import threading
import time

import clothbench as cb


def _spins_while(work):
    t = threading.Thread(target=work)
    spins, t0 = 0, time.perf_counter()
    t.start()
    while t.is_alive():
        spins += 1
        time.sleep(0.001)
    t.join()
    return spins, time.perf_counter() - t0


def test_python_runs_while_an_episode_runs_in_cpp(exp1_spec):
    cell = cb.make_cell(exp1_spec)
    cell.capture()  # the OSMesa context, outside the timing
    rec = {}
    spins, seconds = _spins_while(
        lambda: rec.update(cb.run_episode(cell, cb.SingleArmPullPolicy(), max_iterations=2)))
    assert rec["actions"] == 2
    # held GIL: the main thread would wait for the whole episode (a handful of wake-ups);
    # released: it wakes about every millisecond (allow a 20x slower, loaded machine)
    assert seconds > 0.2 and spins > 50 * seconds, (spins, seconds)


def test_python_runs_while_a_frame_is_parsed(exp1_frame):
    out = []
    spins, seconds = _spins_while(lambda: out.extend(cb.parse(exp1_frame, maps=True)
                                                     for _ in range(3)))
    assert len(out) == 3 and spins > 50 * seconds, (spins, seconds)
