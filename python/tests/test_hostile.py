"""The hostile sweep: every public function and method of ``liesys`` with
malformed and extreme inputs in every argument (wrong types, wrong arity,
NaN and infinities, huge sizes, bad files, unknown names).

The contract (also in ``liesys``'s docstring): every error the library
finds is a ``liesys.LieError`` subclass with the library's message; an
argument Python cannot convert to the parameter's type (a string for a
number, a negative or huge integer for a count, a missing or extra
argument) raises what Python's own functions raise for it, ``TypeError``
or ``OverflowError``. Nothing else: a Rust panic would surface as pyo3's
``PanicException`` (a ``BaseException``) and fail the sweep, and an abort
would end the interpreter and the run. Sizes are bounded so the sweep takes
seconds.
"""

import math
import os
import tempfile

import numpy as np
import pytest

import liesys

from conftest import EXAMPLES

SCENE = EXAMPLES / "scenes" / "bay-parking.json"

# What Python raises when it cannot convert an argument.
CONVERSION = (TypeError, OverflowError)
ALLOWED = (liesys.LieError,) + CONVERSION


def _bad_file(text):
    fd, path = tempfile.mkstemp(suffix=".toml")
    with os.fdopen(fd, "w") as f:
        f.write(text)
    return path


BAD_FILES = [
    _bad_file(""),
    _bad_file("basis = [\"a\", \"b\"]\n[brackets]\n\"[a,b]\" = \"a +* b\"\n"),
    # An abelian algebra of 500 elements: large; its analysis, reduction
    # and Wei-Norman system cost what its (absent) brackets cost.
    _bad_file("basis = [" + ", ".join(f'"a{i}"' for i in range(500)) + "]\n"),
    _bad_file("\x00\xff garbage [[[\n"),
    _bad_file("[system]\nstate = [\"x\"]\nfields = [[\"" + "(" * 100_000 + "x\"]]\n"),
    "/nonexistent/spec.toml",
    tempfile.gettempdir(),
]

# Values a hostile but fair caller passes where any argument goes.
HOSTILE = [
    None,
    "",
    "nonexistent-algebra",
    "chained:0",
    "chained:100000",
    "chained:-1",
    "free-nilpotent:2,40",
    "x" * 100_000,
    "(" * 10_000,
    -1,
    0,
    2**64,
    -(2**70),
    1e308,
    math.nan,
    math.inf,
    -math.inf,
    [],
    [[]],
    [math.nan] * 4,
    [1e308] * 4,
    [[1.0, 2.0], [3.0]],
    ["a1", 3],
    np.zeros((0, 4)),
    np.zeros((2, 0)),
    np.zeros((2, 2, 2)),
    np.full(4, np.inf),
    np.array(["a", "b"]),
    {"segments": "no"},
    {"segments": [{"duration": 1e308, "u": [1e308, 1e308]}] * 3},
    {"segments": [{"duration": -1, "u": [1, 0]}]},
    {"duration": 1},
    object(),
    b"\xff\xfe",
] + BAD_FILES


def _subjects():
    """Each public callable with arguments that work, by name."""
    h = liesys.algebra("heisenberg")
    g = liesys.group("rigid-body")
    g2 = liesys.group("kinematic-car", coords="second")
    so3 = liesys.group("so3")
    car = liesys.system("kinematic-car")
    rb = liesys.system("rigid-body")
    u = liesys.Controls.constant([(1.0, [1.0, 0.0])])
    x3 = [0.1, 0.2, 0.3]
    x4 = [0.0, 0.0, 0.0, 0.0]
    return {
        "algebra": (liesys.algebra, ["heisenberg"], {}),
        "group": (liesys.group, ["heisenberg"], {"coords": "first", "order": None}),
        "system": (liesys.system, ["kinematic-car"], {}),
        "system(wheelbase)": (liesys.system, ["kinematic-car"], {"wheelbase": 1.0}),
        "wei_norman": (liesys.wei_norman, ["kinematic-car"], {"order": None, "inputs": None}),
        "reduce": (liesys.reduce, ["rigid-body", ["a3", "a4"]], {"coords": "first"}),
        "plan": (liesys.plan, [str(SCENE)], {"seed": 0, "max_iterations": 5}),
        "Controls": (liesys.Controls, [{"segments": [{"duration": 1, "u": [1, 0]}]}], {}),
        "Controls.constant": (liesys.Controls.constant, [[(1.0, [1.0])]], {}),
        "Controls.polynomial": (liesys.Controls.polynomial, [[(1.0, [[1.0, 2.0]])]], {}),
        "Controls.sample": (u.sample, [0.5], {}),
        "Controls.to_json": (u.to_json, [], {}),
        "Controls.to_dict": (u.to_dict, [], {}),
        "Algebra.element": (h.element, ["a1 + 2*a3"], {}),
        "Algebra.bracket": (h.bracket, ["a1", "a2"], {}),
        "Algebra.ad": (h.ad, ["a1"], {}),
        "Algebra.center": (h.center, [], {}),
        "Algebra.killing_form": (h.killing_form, [], {}),
        "Group.compose": (g.compose, [x3 + [0.0], x3 + [0.0]], {}),
        "Group.inverse": (g.inverse, [x3 + [0.0]], {}),
        "Group.exp": (g2.exp, [x4], {}),
        "Group.log": (so3.log, [x3], {}),
        "Group.adjoint": (so3.adjoint, [x3], {}),
        "Group.right_trivialized": (g.right_trivialized, [x3 + [0.0]], {}),
        "Group.left_trivialized": (g.left_trivialized, [x3 + [0.0]], {}),
        "Group.law": (g.law, [], {}),
        "System.rhs": (car.rhs, [x4, [0.0, 0.0]], {}),
        "System.simulate": (rb.simulate, [x3, u], {"method": "exact", "samples": 4, "inputs": None, "rtol": 1e-8}),
        "System.simulate_batch": (rb.simulate_batch, [np.zeros((2, 3)), u], {"method": "direct", "rtol": 1e-8}),
        "System.steer": (car.steer, [x4, [0.1, 0.0, 0.0, 0.0]], {"optimal": False, "bound": None, "horizon": None}),
    }


SUBJECTS = sorted(_subjects())


def _call(f, args, kwargs):
    try:
        f(*args, **kwargs)
    except ALLOWED:
        pass


@pytest.mark.parametrize("name", SUBJECTS)
def test_the_working_call_works(name):
    f, args, kwargs = _subjects()[name]
    if name == "plan":
        # Five iterations may not find a path: an answer or NoSolutionError.
        try:
            f(*args, **kwargs)
        except liesys.NoSolutionError:
            pass
    else:
        f(*args, **kwargs)


@pytest.mark.parametrize("name", SUBJECTS)
def test_every_argument_hostile(name):
    f, args, kwargs = _subjects()[name]
    for i in range(len(args)):
        for v in HOSTILE:
            _call(f, args[:i] + [v] + args[i + 1 :], kwargs)
    for key in kwargs:
        for v in HOSTILE:
            _call(f, args, {**kwargs, key: v})


@pytest.mark.parametrize("name", SUBJECTS)
def test_wrong_arity_and_keywords_are_type_errors(name):
    f, args, kwargs = _subjects()[name]
    with pytest.raises(TypeError):
        f(*args, *([0] * (len(args) + len(kwargs) + 1)))
    # `system` takes the spec's parameters as keywords: an unknown one is
    # the library's error; elsewhere Python's.
    unknown = liesys.LieError if name.startswith("system") else TypeError
    with pytest.raises(unknown):
        f(*args, no_such_keyword=1, **kwargs)
    if args:
        try:
            f(*args[:-1])
        except ALLOWED:
            pass


def test_library_errors_are_lie_errors_with_short_messages():
    # A megabyte of input echoed in an error is cut to a short message.
    for f in (
        lambda: liesys.algebra("x" * 1_000_000),
        lambda: liesys.Controls("{" + "x" * 1_000_000),
        lambda: liesys.algebra("heisenberg").element("a1 +" + "x" * 1_000_000),
    ):
        with pytest.raises(liesys.LieError) as e:
            f()
        assert len(str(e.value)) < 2_000, str(e.value)[:300]


def test_huge_sizes_are_limits_not_crashes():
    rb = liesys.system("rigid-body")
    u = liesys.Controls.constant([(1.0, [1.0, 0.0])])
    with pytest.raises(liesys.LieError):
        rb.simulate([0.0, 0.0, 0.0], u, samples=10**9)
    with pytest.raises(CONVERSION):
        rb.simulate([0.0, 0.0, 0.0], u, samples=2**64)
    with pytest.raises(liesys.LieError):
        liesys.group("chained:40")
    with pytest.raises(liesys.LieError):
        liesys.wei_norman("chained:400")
    many = {"segments": [{"duration": 1e-9, "u": [1.0, 0.0]}] * 2_000_000}
    with pytest.raises(liesys.LieError):
        liesys.Controls(many)
