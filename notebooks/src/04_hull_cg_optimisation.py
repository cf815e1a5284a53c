# %% [markdown]
# # 04 · Hull step, deadrise and CG optimisation
#
# `optimise/hull_cg.py` minimises the liftoff distance with optax Adam on exact gradients,
# penalising porpoising-band, pitch and static-stability violations. Here a short run of the
# same problem, its history, and the takeoff before and after. `AMPHIJAX_SMOKE=1` runs 2
# iterations; the full script runs 50.

# %%
import os
import sys
from pathlib import Path

import jax

jax.config.update("jax_enable_x64", True)
import jax.numpy as jnp
import matplotlib.pyplot as plt
import numpy as np

sys.path.insert(0, str(Path.cwd().parent / "optimise"))
import hull_cg  # noqa: E402

import amphijax  # noqa: E402

SMOKE = os.environ.get("AMPHIJAX_SMOKE") == "1"
ac = amphijax.load_aircraft("ag600-class")
problem = hull_cg.Problem(ac)
(best, z), history, sims = hull_cg.optimise_gradient(problem, 2 if SMOKE else 50)
design = problem.v0 + hull_cg.SCALE * np.asarray(z)
for name, a, b in zip(hull_cg.NAMES, problem.v0, design):
    print(f"{name:18s} {a:9.4f} -> {b:9.4f}")

# %%
fig, ax = plt.subplots(figsize=(7, 4))
ax.plot(np.arange(1, len(history) + 1), history, "o-")
ax.set_xlabel("iteration (one forward and one reverse takeoff each) [-]")
ax.set_ylabel("objective: liftoff distance + penalties [m]")
ax.set_title("Optimisation history")
ax.grid(alpha=0.3)
fig.tight_layout()
plt.show()

# %%
final = problem.view.apply(ac, jnp.asarray(design))
before, after = amphijax.takeoff(ac), amphijax.takeoff(final)
h0, i0 = before.history, before.indicators
h1, i1 = after.history, after.indicators
fig, axes = plt.subplots(1, 3, figsize=(15, 4))
for h, label in ((h0, "reference"), (h1, "optimised")):
    axes[0].plot(h["time"], h["speed"], label=label)
    axes[1].plot(h["time"], np.degrees(h["pitch"]), label=label)
    axes[2].plot(h["distance"], h["altitude"], label=label)
axes[0].set(xlabel="time [s]", ylabel="speed [m/s]", title="Speed")
axes[1].set(xlabel="time [s]", ylabel="pitch [deg]", title="Pitch")
axes[2].set(xlabel="distance [m]", ylabel="CG altitude [m]", title="Flight path")
for a in axes:
    a.grid(alpha=0.3)
    a.legend()
fig.suptitle(f"Takeoff before and after: liftoff {i0['liftoff_distance_m']:.0f} m -> {i1['liftoff_distance_m']:.0f} m")
fig.tight_layout()
plt.show()
