# %% [markdown]
# # 05 · Validation: the flight test, and steady planing against OpenPlaning
#
# Two checks. The full takeoff against the flight test of Wang et al. (2020) §5, with each
# indicator marked fitted (by `optimise/calibrate.py`) or predicted. And amphijax's steady
# planing solver (Savitsky 1964, the same lift, pressure-centre and friction laws as the
# takeoff) against the peer implementation OpenPlaning on a sweep of speeds and deadrises.

# %%
import os
import warnings

import jax

jax.config.update("jax_enable_x64", True)
import jax.numpy as jnp
import matplotlib.pyplot as plt
import numpy as np

import amphijax
from amphijax.constants import G, NU_WATER, RHO_WATER
from amphijax.indicators import INDICATORS, flight_test
from amphijax.steady import PlaningCase, solve_planing

SMOKE = os.environ.get("AMPHIJAX_SMOKE") == "1"
ac = amphijax.load_aircraft("ag600-class")
ind = amphijax.takeoff(ac).indicators
ref = flight_test()
ft, ps = ref["flight_test"], ref["paper_simulation"]
rows = []
for key, label, unit in INDICATORS:
    role = "fitted" if key in ac.fitted_indicators else "predicted"
    rows.append((label, unit, ft[key], ps[key], ind[key], 100 * (ind[key] - ft[key]) / ft[key], role))
    print(f"{label:40s} {ft[key]:9.4g} {ps[key]:9.4g} {ind[key]:9.4g} {rows[-1][5]:7.2f} %  {role}")

# %%
fig, ax = plt.subplots(figsize=(9, 4.5))
labels = [r[0] for r in rows]
amph = [r[5] for r in rows]
paper = [100 * (r[3] - r[2]) / r[2] for r in rows]
y = np.arange(len(rows))
ax.barh(y - 0.2, paper, 0.4, label="paper's simulation")
ax.barh(y + 0.2, amph, 0.4, color=["C2" if r[6] == "fitted" else "C3" for r in rows],
        label="amphijax (green fitted, red predicted)")
ax.axvline(-10, color="k", ls=":")
ax.axvline(10, color="k", ls=":")
ax.set_yticks(y, labels, fontsize=8)
ax.set_xlabel("error against the flight test [%]")
ax.set_title("Takeoff indicators against the flight test (±10 % dotted)")
ax.legend(fontsize=8)
fig.tight_layout()
plt.show()

# %% [markdown]
# ## Steady planing against OpenPlaning (Savitsky 1964, wetted lengths of Savitsky '64)

# %%
from openplaning.openplaning import PlaningBoat  # noqa: E402

speeds = [5.0, 10.0, 15.0] if SMOKE else [5.0, 7.5, 10.0, 12.5, 15.0, 20.0]
deadrises = [15.0] if SMOKE else [10.0, 15.0, 20.0, 25.0]
mass, beam, lcg, vcg = 8000.0, 2.6, 3.2, 0.8
solve = jax.jit(solve_planing)
fig, ax = plt.subplots(1, 2, figsize=(12, 4))
for beta in deadrises:
    ours, peer = [], []
    for v in speeds:
        c = PlaningCase(*(jnp.asarray(x) for x in (v, mass, beam, lcg, vcg, np.radians(beta), 0.0, 0.0)))
        p = solve(c)
        boat = PlaningBoat(v, mass * G, beam, lcg, vcg, 0.5, beta, 0.0, vcg, lcg, ahr=150e-6, rho=RHO_WATER,
                           nu=NU_WATER, g=G, wetted_lengths_type=2, roughness_penalty_type=2)
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            boat.get_steady_trim()
            boat.get_forces()
        ours.append((float(np.degrees(p.trim)), float(p.resistance)))
        peer.append((boat.tau, -boat.thrust_force[0]))
    cv = np.array(speeds) / np.sqrt(G * beam)
    ax[0].plot(cv, [o[0] for o in ours], "o-", label=f"amphijax β={beta:g}°")
    ax[0].plot(cv, [q[0] for q in peer], "kx", ms=8)
    ax[1].plot(cv, [o[1] / 1e3 for o in ours], "o-", label=f"amphijax β={beta:g}°")
    ax[1].plot(cv, [q[1] / 1e3 for q in peer], "kx", ms=8)
ax[0].set_xlabel("beam Froude number C_v [-]")
ax[0].set_ylabel("equilibrium trim [deg]")
ax[0].set_title("Trim: amphijax (lines) vs OpenPlaning (x)")
ax[1].set_xlabel("beam Froude number C_v [-]")
ax[1].set_ylabel("resistance [kN]")
ax[1].set_title("Resistance: amphijax (lines) vs OpenPlaning (x)")
ax[0].legend(fontsize=8)
for a in ax:
    a.grid(alpha=0.3)
fig.tight_layout()
plt.show()
