"""Elementary vector fields in SymPy: the baseline of `lie bench`'s rows
"car flag to depth 4" and "unicycle closure".

Not run by the tests or CI. `lie bench` (without `--quick`) runs it when
`python3 -c "import sympy"` works; by hand:

    pip install sympy
    python3 python/bench/bench_fields_sympy.py [--runs 3]

It prints one JSON object: the median seconds of each computation over
`--runs` runs, and the answers (so that the two sides can be compared):

1. The paper's car in its original coordinates, `Y1 = d_x + tan(theta)
   d_y + tan(phi) sec(theta) d_theta` (l = 1), `Y2 = d_phi`: the flag
   `D1 = span(Y1, Y2)`, `D(k+1) = D(k) + [D1, D(k)]` to depth 4, each new
   bracket kept when it raises the generic rank (rank of the matrix of
   fields over the field of functions, after `simplify`): the generic
   growth vector, (2, 3, 4).
2. The unicycle, `X1 = cos(th) d_x + sin(th) d_y`, `X2 = d_th`: its Lie
   closure with constant coefficients (brackets `[X_i, X_k]`, `i < k`,
   each tested for a constant-coefficient combination of the basis by
   solving for the coefficients after `simplify`): dimension 3.
"""

import argparse
import json
import statistics
import time

import sympy as sp


def bracket(X, Y, coords):
    """[X, Y]^i = X(Y^i) - Y(X^i), the design's convention."""
    return [
        sp.simplify(
            sum(X[j] * sp.diff(Y[i], coords[j]) for j in range(len(coords)))
            - sum(Y[j] * sp.diff(X[i], coords[j]) for j in range(len(coords)))
        )
        for i in range(len(coords))
    ]


def car_flag(depth=4):
    x, y, th, ph = coords = sp.symbols("x y theta phi")
    y1 = [sp.Integer(1), sp.tan(th), sp.tan(ph) * sp.sec(th), sp.Integer(0)]
    y2 = [sp.Integer(0)] * 3 + [sp.Integer(1)]
    inputs = [y1, y2]
    kept = list(inputs)
    growth = [sp.Matrix(kept).rank(simplify=True)]
    layer = list(inputs)
    for _ in range(1, depth):
        new_layer = []
        for a in inputs:
            for b in layer:
                f = bracket(a, b, coords)
                if all(c == 0 for c in f):
                    continue
                if sp.Matrix(kept + [f]).rank(simplify=True) > len(kept):
                    kept.append(f)
                    new_layer.append(f)
        growth.append(len(kept))
        layer = new_layer
        if not layer:
            break
    return growth


def in_span(basis, f):
    """Constants c with f = sum c_k basis_k, or None."""
    cs = sp.symbols(f"c0:{len(basis)}")
    eqs = [
        sp.simplify(f[i] - sum(c * b[i] for c, b in zip(cs, basis)))
        for i in range(len(f))
    ]
    # Constant coefficients: the residual vanishes identically; collect it
    # at a few generic points and solve, then check symbolically.
    th = sp.Symbol("th")
    pts = [sp.Rational(1, 3), sp.Rational(2, 7), sp.Rational(5, 4), sp.Rational(-3, 5)]
    lin = [e.subs(th, p) for e in eqs for p in pts]
    sol = sp.solve(lin, cs, dict=True)
    if not sol:
        return None
    s = sol[0]
    if all(sp.simplify(e.subs(s)) == 0 for e in eqs):
        return [s.get(c, 0) for c in cs]
    return None


def unicycle_closure(bound=8):
    x, y, th = coords = sp.symbols("x y th")
    basis = [[sp.cos(th), sp.sin(th), sp.Integer(0)], [sp.Integer(0)] * 2 + [sp.Integer(1)]]
    k = 1
    while k < len(basis):
        for i in range(k):
            b = bracket(basis[i], basis[k], coords)
            if in_span(basis, b) is None:
                if len(basis) >= bound:
                    raise RuntimeError("does not close")
                basis.append(b)
        k += 1
    return len(basis)


def timed(f, runs):
    times, answer = [], None
    for _ in range(runs):
        t0 = time.perf_counter()
        answer = f()
        times.append(time.perf_counter() - t0)
    return statistics.median(times), answer


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--runs", type=int, default=3)
    args = p.parse_args()
    car_s, growth = timed(car_flag, args.runs)
    uni_s, dim = timed(unicycle_closure, args.runs)
    print(
        json.dumps(
            {
                "sympy": sp.__version__,
                "car_flag_depth4_s": car_s,
                "car_growth_vector": growth,
                "unicycle_closure_s": uni_s,
                "unicycle_dimension": dim,
            }
        )
    )


if __name__ == "__main__":
    main()
