"""Systems: simulate and steer equal `lie simulate/steer --json`; batches
and vectorised calls equal loops; errors have their class."""

import json

import numpy as np
import pytest

import liesys
from conftest import ROOT, assert_json_close

SIMULATIONS = [
    ("rigid-body", [0.1, 0.2, 0.3], "controls-rigid-body.json", "exact", {}),
    ("rigid-body", [0.1, 0.2, 0.3], "controls-rigid-body.json", "direct", {}),
    ("kinematic-car", [0.0, 0.0, 0.0, 0.0], "controls-car.json", "exact", {"wheelbase": 2.7}),
    ("riccati", [0.0], "controls-riccati.json", "exact", {}),
    ("brockett", [0.5, -0.5, 0.1], "controls-rigid-body.json", "exact", {}),
]


@pytest.mark.parametrize("name,x0,controls,method,params", SIMULATIONS)
def test_simulate_equals_cli(cli, examples, name, x0, controls, method, params):
    path = examples / controls
    args = ["simulate", name, "--x0", ",".join(map(str, x0)), "--controls", str(path),
            "--method", method, "--samples", "20"]
    if "wheelbase" in params:
        args += ["--wheelbase", str(params["wheelbase"])]
    want = cli(*args)
    sys = liesys.system(name, **params)
    doc = json.loads(path.read_text())
    t, x = sys.simulate(x0, doc, method=method, samples=20)
    assert t.shape == (21,) and x.shape == (21, sys.dim)
    # The CLI's numbers, to a few ulps (see conftest.assert_json_close).
    np.testing.assert_allclose(t, want["t"], rtol=1e-13, atol=1e-15)
    np.testing.assert_allclose(x, want["states"], rtol=1e-12, atol=1e-14)
    np.testing.assert_allclose(x[-1], want["final"], rtol=1e-12, atol=1e-14)
    assert sys.state_names == want["state_names"]


STEERS = [
    ("brockett", [0, 0, 0], [1, 0.5, -0.3], None, {}),
    ("rigid-body", [0.1, 0.2, 0.3], [1.0, -0.5, 0.8], None, {}),
    ("kinematic-car", [0, 0, 0, 0], [1, 0.5, 0.2, 0.1], None, {"wheelbase": 2.7}),
    ("unicycle", [0, 0, 0], [1, 2, -0.5], 0.5, {}),
]


@pytest.mark.parametrize("name,a,b,bound,params", STEERS)
def test_steer_equals_cli(cli, name, a, b, bound, params):
    args = ["steer", name, "--from", ",".join(map(str, a)), "--to", ",".join(map(str, b))]
    if bound is not None:
        args += ["--bound", str(bound)]
    if "wheelbase" in params:
        args += ["--wheelbase", str(params["wheelbase"])]
    want = cli(*args)
    sys = liesys.system(name, **params)
    c = sys.steer(a, b, bound=bound)
    assert isinstance(c, liesys.Controls)
    assert_json_close(c.to_dict(), want["controls"], rtol=1e-9, atol=1e-12)
    _, x = sys.simulate(a, c, samples=4)
    np.testing.assert_allclose(x[-1], want["final"], atol=1e-12)
    assert np.max(np.abs(x[-1] - np.asarray(b, float))) < 1e-8
    if bound is not None:
        ts = np.linspace(0, c.total_time, 200)
        assert np.max(np.abs(c.sample(ts))) <= bound * (1 + 1e-12)


# The trailer's inverse is Newton's method from the nearest state mapped
# before, so its pieces depend on what was mapped first: equal to the CLI's
# only for the car (closed-form inverse).
@pytest.mark.parametrize("name,params,as_cli", [("kinematic-car", {"wheelbase": 2.7}, True),
                                                ("examples/systems/trailer.toml", {}, False)])
def test_steer_in_physical_inputs_reaches_the_goal_directly(cli, name, params, as_cli):
    a, b = [0, 0, 0, 0], [1, 0.5, 0.2, 0.1]
    name = str(ROOT / name) if name.endswith(".toml") else name
    args = ["steer", name, "--from", "0,0,0,0", "--to", "1,0.5,0.2,0.1", "--inputs", "physical"]
    if "wheelbase" in params:
        args += ["--wheelbase", str(params["wheelbase"])]
    want = cli(*args)
    sys = liesys.system(name, **params)
    c = sys.steer(a, b, inputs="physical")
    if as_cli:
        assert_json_close(c.to_dict(), want["controls"], rtol=1e-9, atol=1e-12)
    # The physical equations integrated directly, no feedback applied.
    _, x = sys.simulate(a, c, method="direct", inputs="physical", samples=4)
    assert np.max(np.abs(x[-1] - np.asarray(b, float))) < 1e-8
    # The chained controls are different ones.
    chained = sys.steer(a, b)
    assert chained.to_dict() != c.to_dict()
    with pytest.raises(liesys.ParameterError):
        sys.steer(a, b, optimal=True, inputs="physical")
    with pytest.raises(liesys.SpecError):
        sys.steer(a, b, inputs="newtonian")


def energy(c):
    """The integral of |u|^2 over the controls, by Gauss-Legendre per segment."""
    total, t0 = 0.0, 0.0
    nodes, weights = np.polynomial.legendre.leggauss(40)
    for seg in c.to_dict()["segments"]:
        d = seg["duration"]
        ts = t0 + (nodes + 1) * d / 2
        # Inside the segment, away from the breakpoints.
        ts = np.clip(ts, t0 + 1e-12 * d, t0 + d * (1 - 1e-12))
        u = c.sample(ts)
        total += d / 2 * float(np.sum(weights * np.sum(u * u, axis=-1)))
        t0 += d
    return total


def test_optimal_steering_reaches_the_goal_cheaper_than_exact():
    sys = liesys.system("brockett")
    a, b = [0.0, 0.0, 0.0], [1.0, 0.0, 0.5]
    opt = sys.steer(a, b, optimal=True, horizon=2.0)
    _, x = sys.simulate(a, opt, samples=4)
    assert np.max(np.abs(x[-1] - np.asarray(b))) < 1e-9
    assert opt.total_time == pytest.approx(2.0)
    # Dido: the circular arc over the chord 1 enclosing the area 1/2 of
    # dz = 1/2, cost L^2 / T; never above the exact steering at the same horizon.
    exact = sys.steer(a, b)
    scale = exact.total_time / 2.0
    assert energy(opt) <= energy(exact) * scale * (1 + 1e-6)
    # Every start on every lift: never dearer than the first local minimum,
    # and on this pair it reaches the cheaper minimum (8.665) that the
    # default search, stopping at its first local minimum (10.29), misses.
    rb = liesys.system("rigid-body")
    a, b = [0.6003, -0.9361, 0.4447], [0.3633, -0.3513, -0.1175]
    first = rb.steer(a, b, optimal=True)
    every = rb.steer(a, b, optimal=True, exhaustive=True)
    assert energy(every) <= energy(first) * (1 + 1e-9)
    assert energy(every) < 8.7
    # chained:4 from the atlas of extremals and without it: the same minimum.
    c4 = liesys.system("chained:4")
    a, b = [0.3, -0.7, 0.2, 0.9], [-0.4, 0.5, -0.6, 0.1]
    charted = energy(c4.steer(a, b, optimal=True))
    uncharted = energy(c4.steer(a, b, optimal=True, atlas=False))
    assert abs(charted - uncharted) <= 1e-9 * uncharted


def random_controls(rng, segments, inputs):
    return liesys.Controls.polynomial(
        [(float(rng.uniform(0.1, 0.5)), rng.uniform(-1, 1, size=(inputs, 3)).tolist()) for _ in range(segments)]
    )


@pytest.mark.parametrize("name,method", [("rigid-body", "exact"), ("brockett", "exact"),
                                         ("chained:5", "exact"), ("kinematic-car", "exact"),
                                         ("unicycle", "exact"), ("rigid-body", "direct")])
def test_batch_equals_loop(name, method):
    sys = liesys.system(name)
    rng = np.random.default_rng(3)
    m = 40
    x0s = rng.uniform(-0.3, 0.3, size=(m, sys.dim))
    k = len(sys.input_names)
    if name == "unicycle":  # its closed form needs a constant turn rate
        cs = [liesys.Controls.constant([(0.4, rng.uniform(-1, 1, size=k).tolist()) for _ in range(3)])
              for _ in range(m)]
    else:
        cs = [random_controls(rng, 4, k) for _ in range(m)]
    out = sys.simulate_batch(x0s, cs, method=method)
    assert out.shape == (m, sys.dim)
    for i in range(m):
        _, x = sys.simulate(x0s[i], cs[i], method=method, samples=1)
        np.testing.assert_allclose(out[i], x[-1], rtol=0, atol=1e-12)
    # One controls for every start.
    same = sys.simulate_batch(x0s, cs[0], method=method)
    _, x = sys.simulate(x0s[7], cs[0], method=method, samples=1)
    np.testing.assert_allclose(same[7], x[-1], atol=1e-12)


def test_batch_exact_equals_direct():
    sys = liesys.system("rigid-body")
    rng = np.random.default_rng(5)
    x0s = rng.uniform(-1, 1, size=(20, 3))
    cs = [random_controls(rng, 3, 2) for _ in range(20)]
    np.testing.assert_allclose(sys.simulate_batch(x0s, cs), sys.simulate_batch(x0s, cs, method="direct"),
                               atol=1e-8)


def test_rhs_vectorised_equals_loop():
    sys = liesys.system("kinematic-car", wheelbase=2.0)
    rng = np.random.default_rng(1)
    x = rng.uniform(-0.5, 0.5, size=(25, 4))
    u = rng.uniform(-1, 1, size=(25, 2))
    out = sys.rhs(x, u)
    assert out.shape == (25, 4)
    for i in range(25):
        np.testing.assert_array_equal(out[i], sys.rhs(x[i], u[i]))
    np.testing.assert_array_equal(sys.rhs(x, u[3])[2], sys.rhs(x[2], u[3]))
    # The Brockett integrator's equations, as the design states them.
    b = liesys.system("brockett")
    np.testing.assert_array_equal(b.rhs([1.0, 2.0, 3.0], [0.5, -1.0]), [0.5, -1.0, 1.0 * -1.0 - 2.0 * 0.5])


def test_errors(tmp_path, examples):
    with pytest.raises(liesys.SpecError, match="unknown system"):
        liesys.system("car")
    with pytest.raises(liesys.ParameterError, match="wheelbase"):
        liesys.system("kinematic-car", wheelbase=-1.0)
    with pytest.raises(liesys.ParameterError, match="unknown parameter"):
        liesys.system("brockett", speed=2)
    with pytest.raises(liesys.SpecError, match="not a parameter"):
        liesys.system(examples / "systems" / "trailer.toml", q=1)
    with pytest.raises(liesys.SpecError, match="not a number"):
        liesys.system(examples / "systems" / "trailer.toml", d="x")
    sys = liesys.system("rigid-body")
    c = liesys.Controls.constant([(1.0, [1.0, 0.5])])
    with pytest.raises(liesys.DimensionError):
        sys.simulate([0.0, 0.0], c)
    with pytest.raises(liesys.DimensionError):
        sys.simulate([0.0, 0.0, 0.0], liesys.Controls.constant([(1.0, [1.0, 0.5, 2.0])]))
    with pytest.raises(liesys.DomainError):
        sys.simulate([0.0, np.nan, 0.0], c)
    with pytest.raises(liesys.SpecError, match="method"):
        sys.simulate([0.0, 0.0, 0.0], c, method="euler")
    with pytest.raises(liesys.ParameterError):
        sys.simulate([0.0, 0.0, 0.0], c, samples=0)
    with pytest.raises(liesys.DimensionError):
        sys.simulate_batch(np.zeros((3, 3)), [c, c])
    with pytest.raises(liesys.ParameterError, match="horizon"):
        sys.steer([0, 0, 0], [1, 0, 0], optimal=True, horizon=0.0)
    with pytest.raises(liesys.ParameterError, match="bound"):
        sys.steer([0, 0, 0], [1, 0, 0], optimal=True, bound=1.0)
    with pytest.raises(liesys.ParameterError, match="exhaustive"):
        sys.steer([0, 0, 0], [1, 0, 0], exhaustive=True)
    with pytest.raises(liesys.ParameterError, match="atlas"):
        sys.steer([0, 0, 0], [1, 0, 0], atlas=False)
    with pytest.raises(liesys.NoSolutionError):
        liesys.system("unicycle").steer([0, 0, 0], [1, 0, 0], optimal=True)
    with pytest.raises(liesys.ParameterError):
        sys.steer([0, 0, 0], [1, 0, 0], bound=-1.0)
    car = liesys.system("kinematic-car")
    with pytest.raises(liesys.DomainError):
        car.simulate([0, 0, 2.0, 0], liesys.Controls.constant([(1.0, [1.0, 0.0])]))
    with pytest.raises(liesys.DomainError, match="trajectory 1"):
        car.simulate_batch([[0, 0, 0, 0], [0, 0, 2.0, 0]], liesys.Controls.constant([(1.0, [1.0, 0.0])]))
    with pytest.raises(liesys.NoSolutionError):
        car.simulate([0, 0, 0, 0], liesys.Controls.constant([(1.0, [1.0, 0.0])]), inputs="physical")
    uni = liesys.system("unicycle")
    fourier = {"segments": [{"duration": 1.0, "u": [1.0, {"fourier": {"c0": 0.0, "terms": [[1.0, 0.5, 0.0]]}}]}]}
    with pytest.raises(liesys.NoSolutionError):
        uni.simulate([0, 0, 0], fourier)
    with pytest.raises(liesys.DomainError):
        car.rhs([0, 0, 2.0, 0], [1.0, 0.0])
    with pytest.raises(liesys.DomainError):
        car.steer([0, 0, 0, 0], [1.0, 0.0, 2.0, 0.0])


def test_spec_systems(examples):
    """A spec file is a system: the trailer through its lie_form, the car spec
    against the built-in car, a parameter by keyword or params=."""
    trailer = liesys.system(examples / "systems" / "trailer.toml")
    assert trailer.state_names == ["x", "y", "theta", "psi"]
    c = liesys.Controls.constant([(1.0, [1.0, 0.3]), (1.0, [1.0, -0.6])])
    _, exact = trailer.simulate([0.0, 0.0, 0.0, 0.0], c, samples=4)
    _, direct = trailer.simulate([0.0, 0.0, 0.0, 0.0], c, method="direct", samples=4)
    np.testing.assert_allclose(exact, direct, atol=1e-8)
    car = liesys.system(str(examples / "systems" / "kinematic-car.toml"), l=2.7)
    same = liesys.system(examples / "systems" / "kinematic-car.toml", params={"l": "27/10"})
    builtin = liesys.system("kinematic-car", wheelbase=2.7)
    x0 = [0.0, 0.0, 0.1, 0.0]
    for s in (same, builtin):
        np.testing.assert_allclose(car.simulate(x0, c, samples=4)[1], s.simulate(x0, c, samples=4)[1], atol=1e-10)
