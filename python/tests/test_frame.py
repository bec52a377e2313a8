"""Frames as numpy arrays: views without a copy, the round trip through arrays and files."""

import numpy as np
import pytest

import clothbench as cb


def test_capture_gives_views_of_the_frame(exp1_frame):
    f = exp1_frame
    assert f.depth.dtype == np.float32 and f.depth.shape == (480, 640)
    assert f.mask.dtype == np.uint8 and f.mask.shape == (480, 640)
    assert f.rgb.dtype == np.uint8 and f.rgb.shape == (480, 640, 3)
    # two reads are views of the same pixels: no copy was made
    assert np.shares_memory(f.depth, f.depth) and np.shares_memory(f.rgb, f.rgb)
    assert not f.depth.flags.writeable
    with pytest.raises(ValueError):
        f.depth[0, 0] = 1.0
    cloth = f.mask == 255
    assert cloth.sum() > 10000
    # metres: the cloth lies on the table about 1 m below the camera; no data is NaN
    assert 0.9 < float(np.nanmedian(f.depth[cloth])) < 1.01
    assert np.isfinite(f.depth[cloth]).all()


def test_camera_as_arrays(exp1_frame):
    cam = exp1_frame.camera
    k = cam.K
    assert k.shape == (3, 3) and k[0, 0] == cam.fx and k[1, 2] == cam.cy and k[2, 2] == 1
    t = cam.world_T_camera
    assert t.shape == (4, 4)
    np.testing.assert_allclose(t[:3, :3] @ t[:3, :3].T, np.eye(3), atol=1e-12)
    c = cb.CameraModel.default_overhead()
    c.world_T_camera = t
    np.testing.assert_array_equal(c.world_T_camera, t)
    with pytest.raises(ValueError, match="world_T_camera"):
        c.world_T_camera = np.diag([2.0, 1, 1, 1])


def test_round_trip_through_arrays_and_files(exp1_frame, tmp_path):
    f = exp1_frame
    g = cb.Frame(np.array(f.depth), f.camera, mask=np.array(f.mask), rgb=np.array(f.rgb),
                 timestamp=f.timestamp)
    np.testing.assert_array_equal(g.depth, f.depth)  # NaN where NaN
    np.testing.assert_array_equal(g.mask, f.mask)
    np.testing.assert_array_equal(g.rgb, f.rgb)
    np.testing.assert_array_equal(g.camera.K, f.camera.K)
    np.testing.assert_array_equal(g.camera.world_T_camera, f.camera.world_T_camera)
    # a strided input is copied correctly too
    h = cb.Frame(np.asfortranarray(f.depth), f.camera)
    np.testing.assert_array_equal(h.depth, f.depth)
    # on disk: depth PNG16 in millimetres (docs/formats.md), so equal to 0.5 mm
    g.save(str(tmp_path))
    r = cb.load_frame_dir(str(tmp_path))
    np.testing.assert_array_equal(np.isnan(r.depth), np.isnan(f.depth))
    ok = np.isfinite(f.depth)
    assert np.abs(r.depth[ok] - f.depth[ok]).max() <= 0.0005 + 1e-6
    np.testing.assert_array_equal(r.mask, f.mask)
    np.testing.assert_array_equal(r.rgb, f.rgb)
