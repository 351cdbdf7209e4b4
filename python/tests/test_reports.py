"""wei_norman, reduce and plan return the content of the CLI's JSON."""

import json

import numpy as np
import pytest

import liesys
from conftest import assert_json_close

WEI_NORMAN = [
    ("rigid-body", None, ["a1", "a2"]),
    ("rigid-body", ["a4", "a3", "a2", "a1"], None),
    ("kinematic-car", None, ["a1", "a2"]),
    ("heisenberg", ["auto"], None),
    ("se2", None, None),
    ("so3", None, None),
    ("sl2", None, None),
]


@pytest.mark.parametrize("name,order,inputs", WEI_NORMAN)
def test_wei_norman_equals_cli(cli, name, order, inputs):
    args = ["wei-norman", name]
    if order:
        args += ["--order", ",".join(order)]
    if inputs:
        args += ["--inputs", ",".join(inputs)]
    assert liesys.wei_norman(name, order=order, inputs=inputs) == cli(*args)


REDUCE = [
    ("rigid-body", ["a4"], "first", ["a1", "a2"]),
    ("rigid-body", ["a4"], "second", None),
    ("kinematic-car", ["a4"], "second", ["a1", "a2"]),
    ("heisenberg", ["a3"], "first", None),
]


@pytest.mark.parametrize("name,subgroup,coords,inputs", REDUCE)
def test_reduce_equals_cli(cli, name, subgroup, coords, inputs):
    args = ["reduce", name, "--subgroup", ",".join(subgroup), "--coords", coords]
    if inputs:
        args += ["--inputs", ",".join(inputs)]
    assert liesys.reduce(name, subgroup, coords=coords, inputs=inputs) == cli(*args)


def small_scene():
    """An open lot with one box between start and goal (plans in milliseconds)."""
    return {
        "car": {"length": 4.5, "width": 1.8, "wheelbase": 2.7, "rear_overhang": 0.9},
        "start": [0.0, 0.0, 0.0, 0.0],
        "goal": [12.0, 3.0, 0.0, 0.0],
        "bounds": {"min": [-4.0, -6.0], "max": [18.0, 9.0]},
        "limits": {"phi_max": 0.6, "theta_max": 1.2},
        "obstacles": [{"cuboid": {"center": [6.0, 0.0], "half_extents": [1.0, 1.0], "angle": 0.0}}],
    }


def test_plan_equals_cli(cli, tmp_path):
    scene = small_scene()
    path = tmp_path / "scene.json"
    path.write_text(json.dumps(scene))
    want = cli("plan", "kinematic-car", "--scene", str(path), "--seed", "0")
    got = liesys.plan(scene, seed=0)
    assert got["found"] == want["found"] is True
    assert isinstance(got["controls"], liesys.Controls)
    # The CLI's numbers, to a few ulps (see conftest.assert_json_close).
    assert_json_close(got["controls"].to_dict(), want["controls"], rtol=1e-9, atol=1e-12)
    np.testing.assert_allclose(got["path"], want["path"], rtol=1e-9, atol=1e-12)
    np.testing.assert_allclose(got["t"], want["t"], rtol=1e-12, atol=1e-14)
    np.testing.assert_allclose(got["waypoints"], want["waypoints"], rtol=1e-9, atol=1e-12)
    for k in ("final_error", "min_clearance", "certified_clearance", "max_phi", "max_theta"):
        assert abs(got[k] - want[k]) <= 1e-9 * (1 + abs(want[k])), k
    for k, v in want["stats"].items():
        if k != "seconds":
            assert got["stats"][k] == v, k
    # From the file, the same plan.
    again = liesys.plan(path, seed=0)
    np.testing.assert_array_equal(again["path"], got["path"])
    # The controls drive the car (chained inputs) along the path.
    car = liesys.system("kinematic-car", wheelbase=2.7)
    _, x = car.simulate(scene["start"], got["controls"], samples=4)
    np.testing.assert_allclose(x[-1], scene["goal"], atol=1e-6)


def test_errors(tmp_path):
    with pytest.raises(liesys.SpecError):
        liesys.wei_norman("heisenberg", order=["a1", "a1", "a2"])
    with pytest.raises(liesys.SpecError):
        liesys.wei_norman("heisenberg", inputs=["zz"])
    with pytest.raises(liesys.SpecError):
        liesys.reduce("rigid-body", ["a9"])
    with pytest.raises(liesys.SpecError, match="coords"):
        liesys.reduce("rigid-body", ["a4"], coords="third")
    bad = small_scene()
    bad["car"]["width"] = -1.0
    with pytest.raises(liesys.SpecError):
        liesys.plan(bad)
    with pytest.raises(liesys.SpecError, match="cannot read"):
        liesys.plan(tmp_path / "missing.json")
    colliding = small_scene()
    colliding["goal"] = [6.0, 0.0, 0.0, 0.0]
    # A goal in collision is an error or `found: false`, never a path.
    try:
        got = liesys.plan(colliding)
    except liesys.LieError:
        return
    assert not got["found"] and got["controls"] is None
