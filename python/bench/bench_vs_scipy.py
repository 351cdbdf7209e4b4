"""liesys.simulate_batch against a loop of scipy.integrate.solve_ivp.

Not run by the tests or CI. Setup (in the environment liesys is installed
in):

    pip install ./python scipy          # from the repository root
    python python/bench/bench_vs_scipy.py            # 10,000 x 100, SciPy on a sample
    python python/bench/bench_vs_scipy.py --scipy-count 10000   # SciPy on all (hours)

What it measures, on the same inputs:

1. The planar rigid body with two oscillators (`x1' = b1`, `x2' = b2`,
   `theta' = -b1 x2^2 + b2 x1^2`), COUNT trajectories from random starts,
   each under its own 100 segments of random constant controls.
   Ours: `System.simulate_batch` (the exact closed forms, rayon, GIL
   released). Baseline: `solve_ivp(method="DOP853", rtol=1e-10,
   atol=1e-12)` segment by segment (the controls jump at the breakpoints),
   over the first SCIPY_COUNT trajectories, its time extrapolated linearly
   to COUNT. Reported: both times, the ratio, and each side's error
   against the exact answer of `System.simulate` (sampled, exact method).
2. The per-call time of `Group.compose` on one pair of 4-vectors (the
   rigid-body group), against `numpy.add` on the same arrays.
"""

import argparse
import time
import timeit

import numpy as np

import liesys


def inputs(count, segments, seed):
    rng = np.random.default_rng(seed)
    x0s = rng.uniform(-1.0, 1.0, size=(count, 3))
    durations = rng.uniform(0.005, 0.02, size=(count, segments))
    values = rng.uniform(-1.0, 1.0, size=(count, segments, 2))
    return x0s, durations, values


def rhs(_t, x, b1, b2):
    return [b1, b2, -b1 * x[1] ** 2 + b2 * x[0] ** 2]


def scipy_final(x0, durations, values, solve_ivp):
    x = np.array(x0, float)
    for d, (b1, b2) in zip(durations, values):
        sol = solve_ivp(rhs, (0.0, d), x, method="DOP853", rtol=1e-10, atol=1e-12, args=(b1, b2))
        x = sol.y[:, -1]
    return x


def wrap(d):
    """Differences of the angle theta, modulo 2 pi."""
    d = d.copy()
    d[..., 2] = (d[..., 2] + np.pi) % (2 * np.pi) - np.pi
    return d


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--count", type=int, default=10_000)
    ap.add_argument("--segments", type=int, default=100)
    ap.add_argument("--scipy-count", type=int, default=100)
    ap.add_argument("--seed", type=int, default=0)
    args = ap.parse_args()
    try:
        from scipy.integrate import solve_ivp
    except ImportError:
        raise SystemExit("SciPy is needed for the baseline: pip install scipy")

    rb = liesys.system("rigid-body")
    x0s, durations, values = inputs(args.count, args.segments, args.seed)
    controls = [
        liesys.Controls.constant([(float(d), [float(u[0]), float(u[1])]) for d, u in zip(durations[i], values[i])])
        for i in range(args.count)
    ]

    rb.simulate_batch(x0s[:10], controls[:10])  # warm up: derive the propagator once
    t0 = time.perf_counter()
    ours = rb.simulate_batch(x0s, controls)
    t_ours = time.perf_counter() - t0

    k = min(args.scipy_count, args.count)
    t0 = time.perf_counter()
    base = np.array([scipy_final(x0s[i], durations[i], values[i], solve_ivp) for i in range(k)])
    t_base_k = time.perf_counter() - t0
    t_base = t_base_k * args.count / k

    # The exact reference on the SciPy sample: the sampled exact solution.
    ref = np.array([rb.simulate(x0s[i], controls[i], samples=1)[1][-1] for i in range(k)])
    err_ours = np.abs(wrap(ours[:k] - ref)).max()
    err_base = np.abs(wrap(base - ref)).max()

    print(f"rigid body, {args.count} trajectories x {args.segments} segments")
    print(f"  ours  simulate_batch           {t_ours:10.4f} s   max error {err_ours:.2e}")
    print(f"  scipy solve_ivp DOP853 1e-10   {t_base:10.4f} s   max error {err_base:.2e}"
          f"   ({k} trajectories measured in {t_base_k:.3f} s, extrapolated)")
    print(f"  ratio scipy / ours             {t_base / t_ours:10.1f} x")

    g = liesys.group("rigid-body")
    x = np.array([0.1, -0.2, 0.3, 0.4])
    y = np.array([-0.5, 0.25, 0.125, 1.0])
    n = 200_000
    per_compose = min(timeit.repeat(lambda: g.compose(x, y), number=n, repeat=5)) / n
    per_add = min(timeit.repeat(lambda: np.add(x, y), number=n, repeat=5)) / n
    print(f"Group.compose on one pair: {per_compose * 1e6:.3f} us per call (numpy.add on the same arrays: {per_add * 1e6:.3f} us)")


if __name__ == "__main__":
    main()
