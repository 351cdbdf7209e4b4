"""No crash on bad input: every call with garbage either returns or raises
a LieError (or, for a value of the wrong Python type, a TypeError); a Rust
panic would surface as pyo3's PanicException, a BaseException, and fail
the test."""

import numpy as np
import pytest

import liesys

GARBAGE = [
    None,
    "",
    "a1 +",
    "x" * 10_000,
    [],
    [[]],
    [[1.0, 2.0], [3.0]],
    np.zeros((0, 3)),
    np.zeros((2, 0)),
    np.full(3, np.nan),
    np.full(4, np.inf),
    np.array([1e308, 1e308, 1e308, 1e308]),
    np.zeros((2, 2, 2)),
    {"segments": "no"},
    {"duration": 1},
    -1,
    1e300,
    object(),
]


def calls():
    g = liesys.group("rigid-body")
    so3 = liesys.group("so3")
    a = liesys.algebra("kinematic-car")
    car = liesys.system("kinematic-car")
    rb = liesys.system("rigid-body")
    ok_u = liesys.Controls.constant([(1.0, [1.0, 0.0])])
    return [
        lambda v: liesys.algebra(v),
        lambda v: liesys.group(v),
        lambda v: liesys.system(v),
        lambda v: liesys.wei_norman(v),
        lambda v: liesys.plan(v),
        lambda v: liesys.Controls(v),
        lambda v: a.bracket(v, "a1"),
        lambda v: a.element(v),
        lambda v: g.compose(v, v),
        lambda v: g.log(v),
        lambda v: so3.log(v),
        lambda v: so3.adjoint(v),
        lambda v: g.exp(v),
        lambda v: car.simulate(v, ok_u),
        lambda v: car.simulate([0, 0, 0, 0], v),
        lambda v: rb.simulate_batch(v, ok_u),
        lambda v: rb.simulate_batch(np.zeros((2, 3)), v),
        lambda v: car.steer([0, 0, 0, 0], v),
        lambda v: car.rhs(v, [0.0, 0.0]),
        lambda v: ok_u.sample(v),
    ]


@pytest.mark.parametrize("k", range(20))
def test_garbage_never_crashes(k):
    f = calls()[k]
    for v in GARBAGE:
        try:
            f(v)
        except (liesys.LieError, TypeError):
            pass


def test_empty_batch_is_empty():
    g = liesys.group("heisenberg")
    assert g.compose(np.zeros((0, 3)), np.zeros((0, 3))).shape == (0, 3)
    rb = liesys.system("rigid-body")
    assert rb.simulate_batch(np.zeros((0, 3)), []).shape == (0, 3)
