"""The perception core from Python gives the C++ results on the same depth map."""

import json
import os
import subprocess

import numpy as np
import pytest

import clothbench as cb


def _without_timings(parse_json):
    j = json.loads(parse_json) if isinstance(parse_json, str) else parse_json
    j.pop("timings_ms")
    return j


@pytest.fixture(scope="module")
def saved_frame(exp1_frame, tmp_path_factory):
    d = tmp_path_factory.mktemp("exp1_frame")
    exp1_frame.save(str(d))
    return d


@pytest.mark.parametrize("method", ["geometry", "clustering"])
def test_parse_equals_the_command_line(saved_frame, tmp_path, method):
    exe = os.environ.get("CLOTHBENCH_EXE")
    assert exe and os.path.exists(exe), "CLOTHBENCH_EXE must name the clothbench program"
    d = saved_frame
    out = tmp_path / "p.json"
    subprocess.run([exe, "parse", str(d / "depth.png"), "--camera", str(d / "camera.yaml"),
                    "--mask", str(d / "mask.png"), "--method", method, "--json", str(out)],
                   check=True, capture_output=True)
    frame = cb.load_frame(str(d / "depth.png"), str(d / "camera.yaml"), str(d / "mask.png"))
    p = cb.parse(frame, method=method)
    expected = _without_timings(out.read_text())
    assert _without_timings(p.to_json()) == expected
    assert len(p.wrinkles) == len(expected["wrinkles"]) > 0
    # the objects carry the same numbers as the JSON
    w, e = p.wrinkles[0], expected["wrinkles"][0]
    assert w.polyline_px.shape[1] == 2 and w.polyline.shape[1] == 3
    assert w.length == pytest.approx(e["length_m"])


def test_maps_on_request(exp1_frame):
    plain = cb.parse(exp1_frame)
    assert plain.maps == {}
    p = cb.parse(exp1_frame, maps=True)
    m = p.maps
    for name in ("mean_curvature", "gaussian_curvature", "k_max", "k_min", "shape_index",
                 "ridges", "contours", "height", "valid"):
        assert m[name].shape == (480, 640), name
    assert m["k_max"].dtype == np.float32 and m["ridges"].dtype == np.uint8
    valid = m["valid"] == 255
    si = m["shape_index"][valid]
    assert np.nanmin(si) >= -1 and np.nanmax(si) <= 1
    assert (m["k_max"][valid] >= m["k_min"][valid]).all()
    assert (m["ridges"] > 0).sum() > 0
    # the maps do not change the result
    assert _without_timings(p.to_json()) == _without_timings(plain.to_json())
    assert len(p.grasps) > 0 and all(g.wrinkle_index >= 0 for g in p.grasps)
    assert p.wrinkles[0].triplets[0].width > 0
    assert 0 <= p.flatness.global_percent <= 100


def test_parse_is_deterministic(exp1_frame):
    a = cb.parse(exp1_frame).to_json()
    b = cb.parse(exp1_frame).to_json()
    assert _without_timings(a) == _without_timings(b)
