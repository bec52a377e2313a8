"""Cells from Python (actions, ground truth, snapshots) and the Gymnasium-style episode."""

import math

import numpy as np

import clothbench as cb


def test_snapshot_round_trip_and_ground_truth(exp1_spec, tmp_path):
    cell = cb.make_cell(exp1_spec)
    gt = cell.ground_truth()
    nodes = gt.node_positions()
    assert nodes.shape[1] == 3 and gt.triangles().shape[1] == 3 and gt.flat_area > 0
    path = str(tmp_path / "copy.snap")
    cell.save_snapshot(path)
    again = cb.make_cell(cb.cell_spec(snapshot=path, framing="follow_cloth",
                                      table_size=(4.0, 4.0)))
    np.testing.assert_array_equal(again.ground_truth().node_positions(), nodes)
    np.testing.assert_array_equal(again.capture().depth, cell.capture().depth)
    ref = cell.referee()
    assert 0 < ref["coverage"] <= 1.0 + 1e-9 and ref["max_layers"] >= 1


def test_step_by_step_episode():
    env = cb.FlattenEnv("exp1", max_steps=1)
    obs, info = env.reset(seed=3)
    assert obs["depth"].shape == (480, 640) and len(obs["parse"].wrinkles) > 0
    before = info["flatness"]
    # pull the largest wrinkle's centre 5 cm along +x (a crude, valid action)
    frame = obs["frame"]
    u, v = obs["parse"].wrinkles[0].centre_px
    z = float(frame.depth[int(round(v)), int(round(u))])
    p = frame.camera.world_T_camera @ np.append(frame.camera.backproject(u, v, z), 1.0)
    obs, reward, terminated, truncated, info = env.step(
        cb.PullAction(grasp_point=p[:3], displacement=[0.05, 0.0]))
    assert info["outcome"].ok, info["outcome"].reason
    assert math.isfinite(reward) and reward == info["flatness"] - before
    assert truncated and not terminated
    # the same seed gives the same start, another seed another one
    a = env.reset(seed=3)[0]["depth"]
    b = cb.FlattenEnv("exp1").reset(seed=3)[0]["depth"]
    c = cb.FlattenEnv("exp1").reset(seed=4)[0]["depth"]
    np.testing.assert_array_equal(a, b)
    assert not np.array_equal(np.nan_to_num(a), np.nan_to_num(c))
