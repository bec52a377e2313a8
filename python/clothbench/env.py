"""A step-by-step episode in the Gymnasium style (docs/python.md, "Step by step"), without the
gymnasium package: reset(seed) -> (obs, info), step(action) -> (obs, reward, terminated,
truncated, info), as gymnasium.Env does.

The reward is the referee's gain in global flatness, in percentage points: the referee's
global_percent (docs/referee.md: an ideal render of the whole cloth from the simulator's ground
truth, on the perception calibration's scale) after the action minus before it. A cell without
ground truth falls back to the perception's own global flatness of the new frame.
"""

import math

from . import _clothbench as _cb


def _flatness(cell, parse):
    ref = cell.referee()
    if ref is not None and ref.get("global_percent") is not None:
        return float(ref["global_percent"]), ref
    value = parse.flatness.global_percent
    return (float(value) if value is not None else math.nan), None


class FlattenEnv:
    """The flattening task on one simulated cell.

    state: a flatten8 state name ("exp1".."exp8") or a snapshot path; reset(seed) applies a
    seeded rigid perturbation of it in the table plane (sim/perturb.h) unless seed is None.
    method: the perception method of the observations ("geometry" or "clustering").
    max_steps: actions per episode (then truncated). The cell is the flatten8 suite's: camera
    following the cloth, a 4 x 4 m table, no colour rendering.

    An observation is a dict: "depth" (H x W float32 [m], NaN = no data), "mask" (H x W uint8),
    "frame" (Frame) and "parse" (Parse, without maps or grasps, as the suite's policy sees it).
    terminated: the parse finds no wrinkle (thesis 3.6's halting) or the action failed.
    truncated: max_steps actions were taken. A refused action is not an error: info["outcome"]
    says so and the cloth is unchanged (reward 0).
    """

    metadata = {"render_modes": []}

    def __init__(self, state="exp1", method="geometry", max_steps=30, camera=None):
        from . import flatten8_state, cell_spec  # late: the package imports this module
        if method not in ("geometry", "clustering"):
            raise ValueError("FlattenEnv: unknown method %r (expected 'geometry' or "
                             "'clustering')" % (method,))
        if int(max_steps) < 1:
            raise ValueError("FlattenEnv: max_steps must be >= 1, got %r" % (max_steps,))
        self._snapshot = flatten8_state(state) if str(state).startswith("exp") else str(state)
        self._cell_spec = cell_spec
        self.method = method
        self.max_steps = int(max_steps)
        self.camera = camera
        self.cell = None
        self.steps = 0
        self._flat = math.nan

    def _observe(self):
        frame = self.cell.capture()
        p = _cb.parse(frame, method=self.method, maps=False, grasps=False)
        return {"depth": frame.depth, "mask": frame.mask, "frame": frame, "parse": p}

    def reset(self, seed=None, options=None):
        """A new episode from the state (perturbed by `seed` when given): (obs, info)."""
        del options
        spec = self._cell_spec(snapshot=self._snapshot, perturb_seed=seed, camera=self.camera,
                               framing="follow_cloth", render_rgb=False,
                               table_size=(4.0, 4.0))
        self.cell = _cb.make_cell(spec)
        self.steps = 0
        obs = self._observe()
        self._flat, ref = _flatness(self.cell, obs["parse"])
        return obs, {"flatness": self._flat, "referee": ref}

    def step(self, action):
        """Executes one action: (obs, reward, terminated, truncated, info)."""
        if self.cell is None:
            raise RuntimeError("FlattenEnv: call reset() before step()")
        outcome = self.cell.execute(action)
        self.steps += 1
        obs = self._observe()
        flat, ref = _flatness(self.cell, obs["parse"])
        reward = flat - self._flat
        self._flat = flat
        terminated = outcome.status == "failed" or len(obs["parse"].wrinkles) == 0
        truncated = not terminated and self.steps >= self.max_steps
        info = {"outcome": outcome, "flatness": flat, "referee": ref, "steps": self.steps}
        return obs, reward, terminated, truncated, info

    def close(self):
        self.cell = None
