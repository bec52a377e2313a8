"""clothbench from Python: cells, frames as numpy arrays, the perception core, policies written
in Python running the same suites and reports, and a step-by-step episode interface.

See docs/python.md. Units are SI (metres, seconds, radians) everywhere.
"""

import json as _json
import os as _os


def _find_data_dir():
    # The C++ side looks beside the running program (cell/data_dir.h); for Python the program is
    # the interpreter, so point it at the data folder beside this package: the build tree's
    # build/share/clothbench (this package is build/python/clothbench) or an installed
    # <prefix>/share/clothbench (this package is <prefix>/lib/python3/dist-packages/clothbench).
    here = _os.path.dirname(_os.path.abspath(__file__))
    for up in (2, 4):
        root = here
        for _ in range(up):
            root = _os.path.dirname(root)
        candidate = _os.path.join(root, "share", "clothbench")
        if _os.path.isdir(_os.path.join(candidate, "scenes")):
            return candidate
    return None


if not _os.environ.get("CLOTHBENCH_DATA_DIR"):
    _found = _find_data_dir()
    if _found:
        _os.environ["CLOTHBENCH_DATA_DIR"] = _found

from ._clothbench import (  # noqa: E402
    ArmTrajectory, CameraModel, Cell, CellSpec, Decision, DualArmFlatteningPolicy, Error,
    Flatness, Frame, GraspCandidate, GraspLiftDropAction, GripperCommand, GroundTruth,
    JointWaypoint, Observation, Outcome, Parse, Policy, PullAction, RobotMotionAction, RobotState,
    SettleAction, SimStateSpec, SingleArmPullPolicy, Triplet, Wrinkle, action_kind,
    data_path, halt_names, load_frame, load_frame_dir, make_cell, parse, read_camera_yaml,
    run_episode, run_suite, without_timings)
from ._clothbench import _capture_loop_seconds  # noqa: E402,F401  (docs/python.md, "Overhead")
from .env import FlattenEnv  # noqa: E402

__all__ = [
    "ArmTrajectory", "CameraModel", "Cell", "CellSpec", "Decision", "DualArmFlatteningPolicy",
    "Error", "FlattenEnv",
    "Flatness", "Frame", "GraspCandidate", "GraspLiftDropAction", "GripperCommand",
    "GroundTruth", "JointWaypoint", "Observation", "Outcome", "Parse", "Policy", "PullAction",
    "RobotMotionAction", "RobotState", "SettleAction", "SimStateSpec", "SingleArmPullPolicy",
    "Triplet", "Wrinkle", "action_kind", "cell_spec", "data_path", "flatten8_state",
    "halt_names", "load_frame", "load_frame_dir", "make_cell", "parse", "read_camera_yaml",
    "run_episode", "run_suite", "without_timings",
]


def flatten8_state(name):
    """The snapshot file of a committed flatten8 state ("exp1".."exp8"), from the manifest
    (docs/formats.md, "flatten8 manifest")."""
    folder = data_path("scenes/flatten8")
    with open(_os.path.join(folder, "manifest.json")) as f:
        states = _json.load(f)["states"]
    names = ["exp%d" % (k + 1) for k in range(len(states))]
    if name not in names:
        raise ValueError("flatten8_state: unknown state %r (expected one of %s)"
                         % (name, ", ".join(names)))
    return _os.path.join(folder, states[names.index(name)]["file"])


def cell_spec(snapshot=None, material=None, drops=0, drop_seed=0, perturb_seed=None,
              camera=None, framing="fixed", render_rgb=True, table_size=None, urdf="",
              solver_iterations=None):
    """A CellSpec from keywords. The state is `snapshot` (a .snap file, continued bit for bit),
    else a flat cloth of `material` (a material YAML; default the cotton preset), then `drops`
    random grasp-lift-drops from `drop_seed`, then a seeded rigid perturbation (`perturb_seed`)."""
    spec = CellSpec()
    if snapshot:
        spec.state.snapshot = str(snapshot)
    if material:
        spec.state.material = str(material)
    spec.state.drops = int(drops)
    spec.state.drop_seed = int(drop_seed)
    spec.state.perturb_seed = perturb_seed
    spec.camera = camera
    spec.camera_framing = framing
    spec.render_rgb = bool(render_rgb)
    spec.table_size = None if table_size is None else [float(v) for v in table_size]
    spec.urdf = urdf
    spec.solver_iterations = solver_iterations
    return spec
