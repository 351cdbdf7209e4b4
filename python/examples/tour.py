"""A tour of liesys: the paper's two examples, a steering and a parking plan.

Run it as a script (``python examples/tour.py``) or open ``tour.ipynb``
beside it: the notebook has the same cells (the ``# %%`` blocks below).
The plot of the parking plan needs matplotlib (``pip install matplotlib``)
and is skipped without it.
"""

# %% [markdown]
# # A tour of liesys
#
# *Motion on Lie groups and its applications in Control Theory* (Cariñena,
# Clemente-Gallardo, Ramos) treats two examples: the planar rigid body with
# two oscillators and the front-wheel driven kinematic car. Everything below
# is derived by the library from structure constants and input fields.

# %%
import pathlib

import numpy as np

import liesys

HERE = pathlib.Path(__file__).resolve().parent if "__file__" in globals() else pathlib.Path.cwd()
EXAMPLES = HERE.parents[1] / "examples" if (HERE.parents[1] / "examples").exists() else HERE

# %% [markdown]
# ## 1. The planar rigid body with two oscillators
#
# Its input fields close on the nilpotent algebra `g_4`:
# `[a1,a2] = a3`, `[a1,a3] = a4`, `[a2,a3] = a4`.

# %%
g4 = liesys.algebra("rigid-body")
print(g4, "step", g4.step, "centre", g4.center())
print("[a1, a2] =", g4.bracket("a1", "a2"), " [a1, a3] =", g4.bracket("a1", "a3"))
print("lower central series dims:", g4.lower_central_series)

# %% [markdown]
# The Wei–Norman system with controls on `a1, a2` only
# (`eq_grup_gr_rb_two_osc_b3b4_nulo`), integrable by quadratures, and the
# reduction by the centre `Z = exp<a4>` (Theorem 1): a Brockett-type system
# on `G_4 / Z`.

# %%
wn = liesys.wei_norman("rigid-body", inputs=["a1", "a2"])
for k, e in enumerate(wn["equations"], 1):
    print(f"v{k}' = {e}")
red = liesys.reduce("rigid-body", ["a4"], inputs=["a1", "a2"])
print("on G/H:", red["quotient_system"])
print("on H:  ", red["subgroup_system"])

# %% [markdown]
# Simulate it exactly and by direct integration, and a batch of a thousand
# trajectories at once (in parallel, the GIL released).

# %%
rb = liesys.system("rigid-body")
u = liesys.Controls.constant([(0.5, [1.0, -0.3]), (1.0, [0.2, 0.8])])
t, x_exact = rb.simulate([0.1, 0.2, 0.3], u, method="exact", samples=50)
_, x_direct = rb.simulate([0.1, 0.2, 0.3], u, method="direct", samples=50)
print("exact final", x_exact[-1], " |exact - direct| =", np.abs(x_exact - x_direct).max())
rng = np.random.default_rng(0)
x0s = rng.uniform(-1, 1, size=(1000, 3))
finals = rb.simulate_batch(x0s, u)
print("batch of", finals.shape[0], "final states; first", finals[0])

# %% [markdown]
# ## 2. The kinematic car
#
# After the feedback to the chained form, its algebra `\bar g_4`; the group
# law in coordinates of the second kind (`group_law_kin_car_feed_2nd_can_cord`).

# %%
car_algebra = liesys.algebra("kinematic-car")
print(car_algebra.brackets)
G = liesys.group("kinematic-car", coords="second")
for k, p in enumerate(G.law()["product"], 1):
    print(f"(x*y)_{k} = {p}")
x = np.array([0.3, -0.2, 0.5, 1.0])
print("x * x^-1 =", G.compose(x, G.inverse(x)))

# %% [markdown]
# ## 3. Exact steering
#
# Steer the car (wheelbase 2.7 m) from rest at the origin to
# `(x, y, theta, phi) = (1, 0.5, 0.2, 0.1)`; the controls are chained inputs
# and reach the goal to rounding error.

# %%
car = liesys.system("kinematic-car", wheelbase=2.7)
goal = [1.0, 0.5, 0.2, 0.1]
steering = car.steer([0, 0, 0, 0], goal)
t, states = car.simulate([0, 0, 0, 0], steering, samples=200)
print(steering.n_segments, "segments over", steering.total_time, "s; error", np.abs(states[-1] - goal).max())

# %% [markdown]
# ## 4. A parallel-parking plan
#
# RRT-Connect over exact steering, collisions by parry: the scene of
# `examples/parallel-parking.json`. Plotted with matplotlib if it is there.

# %%
scene = EXAMPLES / "parallel-parking.json"
result = liesys.plan(scene, seed=1)
print("found:", result["found"], " final error:", result["final_error"],
      " min clearance:", result["min_clearance"], " iterations:", result["stats"]["iterations"])
try:
    import matplotlib

    if "__file__" in globals():
        matplotlib.use("Agg")
    import matplotlib.pyplot as plt
except ImportError:
    plt = None
if plt is not None and result["found"]:
    import json

    fig, ax = plt.subplots(figsize=(9, 4))
    for ob in json.loads(scene.read_text())["obstacles"]:
        if "cuboid" in ob:
            c, h = ob["cuboid"]["center"], ob["cuboid"]["half_extents"]
            ax.add_patch(plt.Rectangle((c[0] - h[0], c[1] - h[1]), 2 * h[0], 2 * h[1], color="grey"))
    path = result["path"]
    ax.plot(path[:, 0], path[:, 1], label="rear axle")
    ax.set_aspect("equal")
    ax.legend()
    out = pathlib.Path("tour-parking.png")
    fig.savefig(out)
    print("plot written to", out)
