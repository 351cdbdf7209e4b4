"""Groups: the exact laws equal `lie group --json`, vectorised calls equal
loops, the group axioms hold, errors have their class."""

import numpy as np
import pytest

import liesys

CASES = [
    ("heisenberg", "first", None),
    ("heisenberg", "second", ["a3", "a1", "a2"]),
    ("rigid-body", "first", None),
    ("rigid-body", "second", None),
    ("kinematic-car", "second", None),
    ("chained:5", "second", None),
    ("free-nilpotent:2,3", "first", None),
]

FIELDS = [
    "coords",
    "order",
    "product",
    "inverse",
    "adjoint",
    "right_trivialized",
    "left_trivialized",
    "to_first_kind",
    "from_first_kind",
]


def cli_args(name, coords, order):
    args = ["group", name, "--coords", coords]
    if order:
        args += ["--order", ",".join(order)]
    return args


@pytest.mark.parametrize("name,coords,order", CASES)
def test_law_equals_cli(cli, name, coords, order):
    want = cli(*cli_args(name, coords, order))
    law = liesys.group(name, coords=coords, order=order).law()
    for f in FIELDS:
        assert law[f] == want[f], f


def batch(rng, m, n, scale=1.0):
    return rng.uniform(-scale, scale, size=(m, n))


ALL = CASES + [("se2", "first", None), ("so3", "first", None), ("so3", "second", None), ("sl2", "second", None)]


@pytest.mark.parametrize("name,coords,order", ALL)
def test_vectorised_equals_loop(name, coords, order):
    g = liesys.group(name, coords=coords, order=order)
    rng = np.random.default_rng(7)
    x = batch(rng, 300, g.dim, 0.5)  # above the size where the GIL is released
    y = batch(rng, 300, g.dim, 0.5)
    z = g.compose(x, y)
    assert z.shape == x.shape and z.dtype == np.float64
    for i in range(0, 300, 17):
        np.testing.assert_array_equal(z[i], g.compose(x[i], y[i]))
    np.testing.assert_array_equal(g.compose(x[0], y)[5], g.compose(x[0], y[5]))
    np.testing.assert_array_equal(g.compose(x, y[0])[5], g.compose(x[5], y[0]))
    for method in ("inverse", "exp", "log"):
        f = getattr(g, method)
        out = f(x)
        assert out.shape == x.shape
        for i in range(0, 300, 29):
            np.testing.assert_array_equal(out[i], f(x[i]))
    for method in ("adjoint", "right_trivialized", "left_trivialized"):
        f = getattr(g, method)
        out = f(x)
        assert out.shape == (300, g.dim, g.dim)
        for i in range(0, 300, 31):
            np.testing.assert_array_equal(out[i], f(x[i]))


@pytest.mark.parametrize("name,coords,order", ALL)
def test_group_axioms(name, coords, order):
    g = liesys.group(name, coords=coords, order=order)
    rng = np.random.default_rng(11)
    x, y, z = (batch(rng, 50, g.dim, 0.4) for _ in range(3))
    e = g.identity()
    tol = 1e-9
    np.testing.assert_allclose(g.compose(g.compose(x, y), z), g.compose(x, g.compose(y, z)), atol=tol)
    np.testing.assert_allclose(g.compose(x, e), x, atol=tol)
    np.testing.assert_allclose(g.compose(x, g.inverse(x)), np.zeros_like(x), atol=tol)
    np.testing.assert_allclose(g.exp(g.log(x)), x, atol=tol)
    # Ad is a homomorphism: Ad(xy) = Ad(x) Ad(y).
    np.testing.assert_allclose(g.adjoint(g.compose(x, y)), g.adjoint(x) @ g.adjoint(y), atol=1e-8)


def test_exact_law_strings_evaluate_to_compose():
    # The printed product of the Heisenberg group, evaluated, is compose.
    g = liesys.group("heisenberg", coords="second")
    law = g.law()
    x, y = np.array([0.3, -1.2, 0.7]), np.array([2.0, 0.5, -0.25])
    env = {f"x{i+1}": x[i] for i in range(3)} | {f"y{i+1}": y[i] for i in range(3)}
    printed = [eval(p.replace("^", "**"), {}, env) for p in law["product"]]
    np.testing.assert_allclose(g.compose(x, y), printed, rtol=1e-14)


def test_numeric_group_has_no_exact_law():
    g = liesys.group("so3")
    assert not g.is_exact
    with pytest.raises(liesys.NoSolutionError, match="nilpotent"):
        g.law()


def test_errors():
    g = liesys.group("rigid-body")
    with pytest.raises(liesys.DimensionError):
        g.compose([1.0, 2.0], [0.0, 0.0, 0.0, 0.0])
    with pytest.raises(liesys.DimensionError):
        g.compose(np.zeros((3, 4)), np.zeros((2, 4)))
    with pytest.raises(liesys.DimensionError):
        g.exp(np.zeros((2, 2, 4)))
    with pytest.raises(liesys.DomainError, match="not finite"):
        g.inverse([0.0, np.nan, 0.0, 0.0])
    with pytest.raises(liesys.DomainError):
        g.exp(np.array([[0, 0, 0, 0], [0, 0, np.inf, 0]]))
    with pytest.raises(liesys.SpecError):
        g.exp("not numbers")
    with pytest.raises(liesys.SpecError, match="coords"):
        liesys.group("heisenberg", coords="third")
    with pytest.raises(liesys.SpecError, match="order"):
        liesys.group("heisenberg", coords="first", order=["a1", "a2", "a3"])
    with pytest.raises(liesys.SpecError):
        liesys.group("heisenberg", coords="second", order=["a1", "a1", "a3"])
    with pytest.raises(liesys.SpecError):
        liesys.group("no-such-algebra")


def test_lists_are_accepted():
    g = liesys.group("heisenberg")
    np.testing.assert_array_equal(g.compose([1, 0, 0], [0, 1, 0]), g.compose(np.array([1.0, 0, 0]), np.array([0.0, 1, 0])))
