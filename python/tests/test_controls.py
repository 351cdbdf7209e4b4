"""Controls: the controls document round-trips, sampling equals the
segments' inputs, bad documents raise SpecError naming the segment."""

import json

import numpy as np
import pytest

import liesys


def test_document_round_trip(examples):
    for name in ("controls-rigid-body.json", "controls-car.json", "controls-riccati.json"):
        doc = json.loads((examples / name).read_text())
        c = liesys.Controls(doc)
        again = liesys.Controls(c.to_dict())
        assert again == c
        assert liesys.Controls(c.to_json()) == c
        assert c.to_dict()["segments"][0]["duration"] == doc["segments"][0]["duration"]


def test_constant_and_sample():
    c = liesys.Controls.constant([(0.5, [1.0, -0.3]), (1.5, [0.2, 0.4])])
    assert c.total_time == 2.0 and c.arity == 2 and c.n_segments == 2
    assert c.breakpoints == [0.0, 0.5, 2.0]
    np.testing.assert_array_equal(c.sample(0.25), [1.0, -0.3])
    np.testing.assert_array_equal(c.sample(0.5), [1.0, -0.3])  # left-continuous
    np.testing.assert_array_equal(c.sample(1.0), [0.2, 0.4])
    s = c.sample(np.array([0.0, 0.25, 1.0, 2.0]))
    assert s.shape == (4, 2)
    for i, t in enumerate([0.0, 0.25, 1.0, 2.0]):
        np.testing.assert_array_equal(s[i], c.sample(t))
    assert c.degree == 0 and c.inputs is None


def test_polynomial_and_fourier_sample():
    c = liesys.Controls.polynomial([(1.0, [[0.0, 1.0, -0.5], [2.0]])])
    for t in (0.0, 0.3, 1.0):
        np.testing.assert_allclose(c.sample(t), [t - 0.5 * t * t, 2.0], rtol=1e-15)
    f = liesys.Controls({"inputs": "chained", "segments": [
        {"duration": 2.0, "u": [{"fourier": {"c0": 0.1, "terms": [[3.0, 0.5, 0.25]]}}, 1.0]}]})
    assert f.inputs == "chained" and f.degree is None
    t = 0.7
    np.testing.assert_allclose(f.sample(t), [0.1 + 0.5 * np.sin(3 * t) + 0.25 * np.cos(3 * t), 1.0], rtol=1e-14)


def test_errors():
    with pytest.raises(liesys.SpecError, match="segment 2"):
        liesys.Controls({"segments": [{"duration": 1.0, "u": [1.0]}, {"duration": -1.0, "u": [1.0]}]})
    with pytest.raises(liesys.SpecError):
        liesys.Controls("{not json")
    with pytest.raises(liesys.SpecError):
        liesys.Controls({"segments": []})
    with pytest.raises(liesys.SpecError):
        liesys.Controls.constant([(0.0, [1.0])])
    with pytest.raises(liesys.SpecError):
        liesys.Controls({"segments": [{"duration": 1.0, "u": [object()]}]})
    c = liesys.Controls.constant([(1.0, [1.0])])
    with pytest.raises(liesys.DomainError):
        c.sample(1.5)
    with pytest.raises(liesys.DomainError):
        c.sample(float("nan"))
    with pytest.raises(liesys.DimensionError):
        c.sample(np.zeros((2, 2)))
