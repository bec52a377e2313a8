"""cb::Error becomes clothbench.Error with the same message; bad arguments are TypeError or
ValueError; a refused action is an outcome."""

import numpy as np
import pytest

import clothbench as cb


def test_cb_error_keeps_its_message(tmp_path):
    missing = str(tmp_path / "missing.snap")
    with pytest.raises(cb.Error) as e:
        cb.make_cell(cb.cell_spec(snapshot=missing))
    assert str(e.value).startswith("snapshot " + missing + ":")
    assert isinstance(e.value, RuntimeError)
    bad = tmp_path / "camera.yaml"
    bad.write_text("%YAML:1.0\n---\nwidth: 640\n")
    with pytest.raises(cb.Error, match=str(bad) + ": missing field"):
        cb.read_camera_yaml(str(bad))
    with pytest.raises(cb.Error, match="no cloth state named 'exp9'"):
        cb.run_suite("flatten8", str(tmp_path / "run"), only=["exp9"])


def test_bad_arrays(exp1_frame):
    cam = exp1_frame.camera
    with pytest.raises(TypeError, match="depth: expected dtype float32 .*got float64"):
        cb.Frame(np.zeros((480, 640)), cam)
    with pytest.raises(ValueError, match=r"depth: expected a 2-D array .*\(480, 640, 1\)"):
        cb.Frame(np.zeros((480, 640, 1), np.float32), cam)
    with pytest.raises(TypeError, match="depth: expected a numpy array"):
        cb.Frame([[1.0]], cam)
    with pytest.raises(TypeError, match="mask: expected dtype uint8"):
        cb.Frame(np.zeros((480, 640), np.float32), cam, mask=np.zeros((480, 640), bool))
    with pytest.raises(ValueError, match="frame: "):
        cb.Frame(np.zeros((240, 320), np.float32), cam)  # disagrees with the camera
    with pytest.raises(ValueError, match="rgb: expected 3 channels"):
        cb.Frame(np.zeros((480, 640), np.float32), cam, rgb=np.zeros((480, 640, 4), np.uint8))


def test_unknown_names(exp1_frame, tmp_path):
    with pytest.raises(ValueError, match="geometry"):
        cb.parse(exp1_frame, method="sift")
    with pytest.raises(ValueError, match="no_wrinkle"):
        cb.Decision(halt="tired")
    with pytest.raises(ValueError, match="unknown suite 'flatten9'"):
        cb.run_suite("flatten9", str(tmp_path))
    with pytest.raises(ValueError, match="follow_cloth"):
        cb.cell_spec(framing="sideways")
    with pytest.raises(ValueError, match="unknown state"):
        cb.flatten8_state("exp42")


def test_a_refused_action_is_an_outcome(exp1_spec):
    cell = cb.make_cell(exp1_spec)
    before = cell.ground_truth().node_positions()
    out = cell.execute(cb.PullAction(grasp_point=[0, 0, 0], displacement=[0.1, 0], speed=-1))
    assert out.status == "refused" and not out.ok
    assert out.reason == "pull: speed must be positive"
    out = cell.execute(cb.RobotMotionAction(arms=[]))
    assert out.status == "refused" and out.reason == "robot_motion: no arm moves"
    np.testing.assert_array_equal(cell.ground_truth().node_positions(), before)
