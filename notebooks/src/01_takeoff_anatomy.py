# %% [markdown]
# # 01 · Anatomy of a water takeoff
#
# The reference aircraft (`ag600-class`) runs the paper's takeoff: 8.1 m/s and 3.7° at the
# start, flaps 20°, glassy water. We look at the panels of Wang et al. (2020) Fig. 7, then at the
# force breakdown over the run, which explains the hump: the speed where water resistance peaks
# as the hull climbs from displacement onto the step.
#
# Set `AMPHIJAX_SMOKE=1` for a fast run (the takeoff itself is the same; only plots are fewer).

# %%
import os

import jax

jax.config.update("jax_enable_x64", True)
import matplotlib.pyplot as plt
import numpy as np

import amphijax
from amphijax.indicators import flight_test
from amphijax.plotting import takeoff_figure

SMOKE = os.environ.get("AMPHIJAX_SMOKE") == "1"
ac = amphijax.load_aircraft("ag600-class")
run = amphijax.takeoff(ac)
hist, ind = run.history, run.indicators
print(run.status.label)
print({k: round(v, 3) for k, v in ind.items()})

# %% [markdown]
# ## The paper's Fig. 7 panels
# Red dots are the flight-test values the paper states; the dashed line is liftoff.

# %%
import tempfile  # noqa: E402
from pathlib import Path  # noqa: E402

from IPython.display import Image, display  # noqa: E402

png = Path(tempfile.mkdtemp()) / "takeoff_fig7.png"
takeoff_figure(hist, ind, flight_test(), png)
display(Image(str(png)))

# %% [markdown]
# ## Force breakdown
# Vertical: buoyancy, planing lift and aerodynamic lift share the weight. Horizontal: friction,
# wave, spray and pressure drag, and aerodynamic drag, against the thrust.

# %%
t = hist["time"]
w = hist["on_water"]
fig, (a1, a2) = plt.subplots(1, 2, figsize=(13, 4.5))
weight = float(ac.mass.mass) * 9.80665
for key, label in (("buoyancy", "buoyancy"), ("planing_lift", "planing lift"), ("aero_lift", "aerodynamic lift")):
    a1.plot(t, hist[key] / weight, label=label)
a1.set_xlabel("time [s]")
a1.set_ylabel("vertical force / weight [-]")
a1.set_title("Who carries the weight")
a1.legend()
a1.grid(alpha=0.3)
for key, label in (("friction", "friction (1+k)R_f"), ("wave", "wave (Michell)"), ("spray", "whisker spray"),
                   ("pressure_drag", "pressure drag L tan τ"), ("aero_drag", "aerodynamic drag"),
                   ("thrust", "thrust")):
    a2.plot(t, hist[key] / 1e3, label=label)
water = hist["friction"] + hist["afterbody_friction"] + hist["wave"] + hist["spray"] + hist["pressure_drag"]
a2.plot(t, water / 1e3, "k--", label="water resistance, total")
ihump = int(np.argmax(np.where(w, water, 0)))  # the water resistance's maximum
ipeak = int(np.argmax(np.where(w, hist["pitch"], -1.0)))  # the pitch peak, the paper's hump
a2.axvline(t[ihump], color="0.5", ls=":")
a2.set_xlabel("time [s]")
a2.set_ylabel("force [kN]")
a2.set_title(f"Resistance against thrust: water resistance peaks at {t[ihump]:.1f} s")
a2.legend(fontsize=8)
a2.grid(alpha=0.3)
fig.tight_layout()
plt.show()

# %% [markdown]
# The hump: at low speed buoyancy carries the aircraft and the wave resistance dominates; as
# speed rises the planing lift takes over, the hull rises, the wetted length falls and the
# pressure drag L·tan τ peaks with the trim near the pitch peak. Past the hump the friction of
# the shrinking wetted area and the spray remain, and the aerodynamic lift unloads the hull.
# The paper puts the water resistance's maximum at the hump; in this run it comes later, when
# the pitch dips after the hump and the wetted length grows (the README's n_x discussion).

# %%
print(f"water resistance maximum {water[ihump] / 1e3:.0f} kN = {water[ihump] / weight:.3f} W at {t[ihump]:.1f} s, "
      f"{hist['speed'][ihump]:.1f} m/s; thrust there {hist['thrust'][ihump] / 1e3:.0f} kN")
print(f"pitch peak (the hump) at {t[ipeak]:.1f} s: water resistance {water[ipeak] / weight:.3f} W")
