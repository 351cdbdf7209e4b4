"""Algebras: the same structure as `lie algebra --json`, exact brackets
as Fractions, and the laws of a Lie algebra."""

import random
from fractions import Fraction

import pytest

import liesys

NAMES = [
    "heisenberg",
    "rigid-body",
    "kinematic-car",
    "chained:5",
    "free-nilpotent:2,3",
    "se2",
    "so3",
    "sl2",
    "aff1",
]


@pytest.mark.parametrize("name", NAMES)
def test_structure_equals_cli(cli, name):
    want = cli("algebra", name)
    g = liesys.algebra(name)
    assert g.dim == want["dim"]
    assert g.basis == want["basis"]
    assert g.brackets == want["brackets"]
    assert g.is_nilpotent == want["nilpotent"]
    assert g.is_solvable == want["solvable"]
    assert g.step == want["step"]
    assert g.derived_series == want["derived_series"]
    assert g.lower_central_series == want["lower_central_series"]
    assert g.upper_central_series == want["upper_central_series"]
    assert [g.element(c) for c in want["center"]] == g.center()
    assert g.killing_form() == [[Fraction(c) for c in row] for row in want["killing_form"]]


def test_spec_file_equals_cli(cli, examples):
    path = examples / "rigid-body.toml"
    want = cli("algebra", str(path))
    g = liesys.algebra(path)  # an os.PathLike
    assert g.basis == want["basis"]
    assert g.brackets == want["brackets"]
    assert g.step == want["step"]


@pytest.mark.parametrize("name", NAMES)
def test_basis_brackets_equal_cli_values(cli, name):
    g = liesys.algebra(name)
    for b in cli("algebra", name)["brackets"]:
        got = g.bracket(b["left"], b["right"])
        assert got == g.element(b["value"])
        assert all(isinstance(c, Fraction) for c in got.values())


def random_element(rng, g):
    return [Fraction(rng.randint(-5, 5), rng.randint(1, 4)) for _ in range(g.dim)]


def add(*dicts):
    out = {}
    for d in dicts:
        for k, v in d.items():
            out[k] = out.get(k, 0) + v
    return {k: v for k, v in out.items() if v != 0}


@pytest.mark.parametrize("name", NAMES)
def test_antisymmetry_and_jacobi(name):
    g = liesys.algebra(name)
    rng = random.Random(name)
    for _ in range(10):
        x, y, z = (random_element(rng, g) for _ in range(3))
        assert add(g.bracket(x, y), g.bracket(y, x)) == {}
        jacobi = add(
            g.bracket(x, g.bracket(y, z)),
            g.bracket(y, g.bracket(z, x)),
            g.bracket(z, g.bracket(x, y)),
        )
        assert jacobi == {}


@pytest.mark.parametrize("name", NAMES)
def test_center_is_central(name):
    g = liesys.algebra(name)
    for c in g.center():
        for a in g.basis:
            assert g.bracket(c, a) == {}


def test_element_forms_agree():
    g = liesys.algebra("rigid-body")
    as_text = g.element("2*a1 - a3/2")
    assert as_text == {"a1": Fraction(2), "a3": Fraction(-1, 2)}
    assert g.element({"a1": 2, "a3": "-1/2"}) == as_text
    assert g.element([2, 0, Fraction(-1, 2), 0]) == as_text
    assert g.element([2.0, 0, -0.5, 0]) == as_text  # floats, exactly
    assert g.bracket("a1", "a2") == {"a3": Fraction(1)}


def test_ad_columns_are_brackets():
    g = liesys.algebra("kinematic-car")
    x = "a1 + 3*a2"
    ad = g.ad(x)
    for j, a in enumerate(g.basis):
        col = {g.basis[i]: ad[i][j] for i in range(g.dim) if ad[i][j] != 0}
        assert col == g.bracket(x, a)


def test_errors():
    with pytest.raises(liesys.SpecError, match="unknown algebra"):
        liesys.algebra("no-such-algebra")
    g = liesys.algebra("heisenberg")
    with pytest.raises(liesys.SpecError):
        g.bracket("a1 +* a2", "a1")
    with pytest.raises(liesys.SpecError, match="not a basis element"):
        g.bracket({"zz": 1}, "a1")
    with pytest.raises(liesys.DimensionError):
        g.bracket([1, 2], "a1")
    with pytest.raises(liesys.SpecError):
        g.bracket([float("nan"), 0, 0], "a1")
    with pytest.raises(liesys.ParameterError):
        liesys.algebra("chained:1")
    assert issubclass(liesys.SpecError, liesys.LieError)


def test_bad_spec_file_names_line(tmp_path):
    bad = tmp_path / "bad.toml"
    bad.write_text('basis = ["a", "b"]\n[brackets]\n"[a,b]" = "a +* b"\n')
    with pytest.raises(liesys.SpecError, match=r"bad.toml:3:"):
        liesys.algebra(str(bad))
