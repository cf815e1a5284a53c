# %% [markdown]
# # 03 · Wave-noise Monte-Carlo: how the sea state spreads the takeoff run
#
# On rough water the pilot judges pitch and pitch rate against a moving sea surface. amphijax
# models this as the paper does, with the visual-cue noise of Hess & Siwakosit (2001): the
# pitch and pitch-rate cues are multiplied by 1 + n, n ~ N(0, dvarv), clipped at ±2 dvarv and
# low-pass filtered (`amphijax.pilot.cue_input`). In the first sections the water itself stays
# calm (the cue noise alone); the last one puts an irregular sea under the hull (`amphijax.sea`).
# The WMO sea-state code is mapped to dvarv by a documented table (`amphijax.montecarlo`;
# the mapping is amphijax's choice, not from a source).
#
# For each sea state we run N takeoffs with independent noise (sample *i* uses
# `fold_in(key(seed), i)`, so a sample is the same whatever the batch or device count) through
# `amphijax.sweep` (jit(vmap), fixed-width blocks), and look at the spread of liftoff distance
# and time and at the probability of porpoising, for the reference aircraft and for a tighter
# pilot (pitch-attitude gain K_θ × 1.8), who chases the noisy cues harder. `AMPHIJAX_SMOKE=1`
# uses few samples.

# %%
import os

import jax

jax.config.update("jax_enable_x64", True)
import equinox as eqx
import matplotlib.pyplot as plt
import numpy as np

import amphijax
from amphijax.montecarlo import SEA_STATES, run_montecarlo
from amphijax.sea_limit import wilson_interval
from amphijax.status import LABELS, Status

SMOKE = os.environ.get("AMPHIJAX_SMOKE") == "1"
N = 48 if SMOKE else 1000
STATES = (0, 3, 6) if SMOKE else tuple(SEA_STATES)
ac = amphijax.load_aircraft("ag600-class")
GAIN = 1.8  # the variant's pitch-gain factor [-]
tight = eqx.tree_at(lambda a: a.pilot.pitch_gain, ac, ac.pilot.pitch_gain * GAIN)
VARIANTS = {"reference": ac, f"K_θ × {GAIN:g}": tight}
print(f"{N} takeoffs per sea state; sea states {STATES}")
for code in STATES:
    desc, lo, hi, dv = SEA_STATES[code]
    print(f"  sea state {code}: {desc:18s} waves {lo:g}-{hi:g} m  ->  dvarv {dv:g}")

# %%
runs = {}
for label, aircraft in VARIANTS.items():
    for code in STATES:
        mc = run_montecarlo(aircraft, N, SEA_STATES[code][3], seed=code, gradient_samples=0, progress=False)
        runs[label, code] = mc
        s = mc.summary["indicators"]["liftoff_distance_m"]
        fr = mc.summary["status_fractions"]
        print(f"{label:14s} sea state {code}: liftoff distance {s['mean']:7.1f} ± {s['std']:5.1f} m "
              f"(P5 {s['p5']:6.1f}, P95 {s['p95']:6.1f}); lifted off {fr['lifted off']:.1%}, "
              f"porpoising {fr['porpoising']:.1%}  [{mc.summary['seconds']:.1f} s]")

# %% [markdown]
# ## Distributions of liftoff distance and time against sea state
#
# Box: quartiles; whiskers: P5 and P95; the dot is the mean. Only takeoffs that lifted off and
# reached the screen height are in the distributions; the others are counted below.

# %%
fig, axes = plt.subplots(1, 2, figsize=(13, 4.5))
panels = (("liftoff_distance", "liftoff distance [m]"), ("liftoff_time", "liftoff time [s]"))
for ax, (attr, label) in zip(axes, panels):
    for k, name in enumerate(VARIANTS):
        data = [np.asarray(getattr(runs[name, c].samples, attr))[runs[name, c].samples.ok] for c in STATES]
        pos = np.arange(len(STATES)) + (k - 0.5) * 0.35
        bp = ax.boxplot(data, positions=pos, widths=0.3, whis=(5, 95), showfliers=False, patch_artist=True)
        for b in bp["boxes"]:
            b.set_facecolor(f"C{k}")
            b.set_alpha(0.5)
        ax.plot(pos, [d.mean() if d.size else np.nan for d in data], "o", color=f"C{k}", label=name)
    ax.set_xticks(np.arange(len(STATES)), [f"{c}\n(dvarv {SEA_STATES[c][3]:g})" for c in STATES])
    ax.set_xlabel("WMO sea state [-]")
    ax.set_ylabel(label)
    ax.set_title(f"{label.split(' [')[0].capitalize()} against sea state, N = {N} each")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
fig.tight_layout()
plt.show()

# %% [markdown]
# ## Spread against dvarv
#
# The standard deviation of the liftoff distance, with its 95 % interval (normal approximation,
# σ·(1 ± 1.96/√(2(n−1)))), against dvarv.

# %%
fig, ax = plt.subplots(figsize=(7, 4))
for k, name in enumerate(VARIANTS):
    dv = np.array([SEA_STATES[c][3] for c in STATES])
    s = [runs[name, c].summary["indicators"]["liftoff_distance_m"] for c in STATES]
    std = np.array([x["std"] for x in s])
    n = np.array([max(x["n"], 2) for x in s])
    half = 1.96 * std / np.sqrt(2 * (n - 1))
    ax.errorbar(dv, std, yerr=half, fmt="o-", capsize=3, color=f"C{k}", label=name)
ax.set_xlabel("cue-noise variance dvarv [-]")
ax.set_ylabel("std of liftoff distance [m]")
ax.set_title("Spread of the liftoff distance against the cue noise")
ax.grid(alpha=0.3)
ax.legend(fontsize=8)
fig.tight_layout()
plt.show()

# %% [markdown]
# ## Probability of porpoising
#
# The porpoising status comes from the traced detector (pitch oscillation θ − 2·lag₁θ + lag₂θ
# beyond 1° on the water, an event of the solve). The fraction of N takeoffs is shown with its
# Wilson 95 % interval; where no sample porpoised, the upper bound is what N samples can
# exclude (about 3/N).


# %%
fig, ax = plt.subplots(figsize=(7, 4))
for k, name in enumerate(VARIANTS):
    dv, p, lo, hi = [], [], [], []
    for c in STATES:
        st = np.asarray(runs[name, c].samples.status)
        n_p = int(np.sum(st == Status.PORPOISING))
        a, b = wilson_interval(n_p, st.size)
        dv.append(SEA_STATES[c][3])
        p.append(n_p / st.size)
        lo.append(a)
        hi.append(b)
    p, lo, hi = map(np.array, (p, lo, hi))
    ax.errorbar(np.array(dv) + 0.002 * k, 100 * p, yerr=100 * np.array([p - lo, hi - p]), fmt="o-", capsize=3,
                color=f"C{k}", label=name)
ax.set_xlabel("cue-noise variance dvarv [-]")
ax.set_ylabel("porpoising probability [%]")
ax.set_title(f"Probability of porpoising against the cue noise (Wilson 95 %, N = {N})")
ax.grid(alpha=0.3)
ax.legend(fontsize=8)
fig.tight_layout()
plt.show()

# %% [markdown]
# ## Every status, by sea state
#
# A takeoff that does not lift off, porpoises, bounces back onto the water ("bounced")
# or ends on a solver limit is reported as such, never averaged in.

# %%
fig, axes = plt.subplots(1, len(VARIANTS), figsize=(13, 4), sharey=True)
for ax, name in zip(axes, VARIANTS):
    print(name)
    bottom = np.zeros(len(STATES))
    for i, text in enumerate(LABELS):
        frac = np.array([runs[name, c].summary["status_fractions"][text] for c in STATES])
        if frac.any():
            ax.bar(np.arange(len(STATES)), 100 * frac, bottom=100 * bottom, label=text, color=f"C{i}")
            bottom += frac
    ax.set_xticks(np.arange(len(STATES)), [f"{c}\n(dvarv {SEA_STATES[c][3]:g})" for c in STATES])
    ax.set_xlabel("WMO sea state [-]")
    ax.set_ylabel("share of takeoffs [%]")
    ax.set_title(f"Outcome of {N} takeoffs per sea state: {name}")
    ax.legend(fontsize=8, loc="lower left")
    for c in STATES:
        fr = {k: v for k, v in runs[name, c].summary["status_fractions"].items() if v > 0}
        print(f"  sea state {c} (dvarv {SEA_STATES[c][3]:g}): " + ", ".join(f"{k} {v:.1%}" for k, v in fr.items()))
fig.tight_layout()
plt.show()

# %% [markdown]
# ## The gradient of the mean liftoff distance at fixed noise
#
# With common random numbers (the same keys for every design) the mean over the samples is a
# smooth function of the design, and its gradient is the mean of the per-sample gradients
# (reverse mode through each takeoff, rtol 1e-8). Sea state 4, the reference aircraft.

# %%
m = 4 if SMOKE else 32
design = ("mass.cg_x_m", "pilot.pitch_gain") if SMOKE else None  # None: the sensitivity set
mc = run_montecarlo(ac, m, SEA_STATES[4][3], seed=4, gradient_samples=m, design=design, progress=False)
g = mc.summary["gradient"]
print(f"mean liftoff distance over {g['used']} of {g['samples']} samples: {g['mean_liftoff_distance_m']:.2f} m")
names = list(g["parameters"])
vals = np.array([g["parameters"][n]["gradient"] for n in names])
errs = np.array([g["parameters"][n]["standard_error"] for n in names])
for n in names:
    q = g["parameters"][n]
    print(f"  d(mean distance)/d({n}) = {q['gradient']:10.4g} ± {q['standard_error']:.2g} m per {q['unit']}")
fig, ax = plt.subplots(figsize=(7, 3.5))
ax.barh(names, vals, xerr=np.nan_to_num(errs), capsize=3)
ax.axvline(0, color="k", lw=0.8)
ax.set_xlabel("gradient of the mean liftoff distance [m per unit of each parameter]")
ax.set_title(f"CRN gradient at sea state 4 (N = {m}; bars: ±1 standard error over samples)")
fig.tight_layout()
plt.show()

# %% [markdown]
# ## Waves on the hull: the takeoff against the significant wave height
#
# Now the sea moves the water too (`amphijax.sea`): each sample runs in its own realisation of a
# JONSWAP head sea (Tp = 5.0 √Hs, the fully developed sea; IEC peak enhancement), drawn from the
# same key as its cue noise (dvarv = 0.02 per metre of Hs): one sample, one physical situation.
# The hull's sections are immersed below the local surface, the planing forebody meets it at its
# local slope and orbital velocity, and a hull thrown clear by a crest below flying speed falls
# back and runs on. 'bounced': lifted off, then touched a crest before the screen height.
#
# `amphijax.sea_limit.sea_state_sweep` runs the heights with the same sample keys (common random
# numbers across Hs; calm water without cue noise is one deterministic run) and gives the limiting
# sea state: the Hs where the probability of an unsafe takeoff (porpoising, divergence, the bow
# immersed, a bounce, no liftoff or no screen height) reaches 10 %,
# interpolated between the sampled heights, with the band where the Wilson 95 % bounds cross
# 10 %. The command line does the same: `amphijax montecarlo --samples N --hs-sweep 0,0.25,0.5`.

# %%
from amphijax.sea_limit import limit_text, sea_state_sweep, share_interval

# full mode: 1,000 samples at each height (about an hour on 2 cores)
HS = (0.0, 0.5) if SMOKE else (0.0, 0.25, 0.5, 0.75)
NW = 4 if SMOKE else 1000
sweep_hs = sea_state_sweep(ac, HS, NW, seed=20, progress=False)
in_waves = dict(zip(HS, sweep_hs.studies))
for hs, point in zip(HS, sweep_hs.summary["points"]):
    s = point["liftoff_distance_m"]
    fr = {k: v for k, v in point["status_fractions"].items() if v > 0}
    print(f"Hs {hs:4.2f} m: liftoff distance {s['mean']:7.1f} ± {s['std']:5.1f} m (n {s['n']}); "
          + ", ".join(f"{k} {v:.1%}" for k, v in fr.items()) + f"  [{point['seconds']:.1f} s]")
print(f"limiting sea state (P(unsafe) = {sweep_hs.summary['probability']:.0%}): {limit_text(sweep_hs.summary)}")

# %%
fig, (ax1, ax2) = plt.subplots(1, 2, figsize=(13, 4))
hs_arr = np.array(HS)
mean = np.array([in_waves[h].summary["indicators"]["liftoff_distance_m"]["mean"] for h in HS])
p5 = np.array([in_waves[h].summary["indicators"]["liftoff_distance_m"]["p5"] for h in HS])
p95 = np.array([in_waves[h].summary["indicators"]["liftoff_distance_m"]["p95"] for h in HS])
ax1.fill_between(hs_arr, p5, p95, alpha=0.3, label="P5-P95")
ax1.plot(hs_arr, mean, "o-", label="mean")
ax1.set_xlabel("significant wave height Hs [m]")
ax1.set_ylabel("liftoff distance [m]")
ax1.set_title(f"Liftoff distance in a head sea (N = {NW} per Hs; runs that lifted off)")
ax1.grid(alpha=0.3)
ax1.legend(fontsize=8)
for text in ("lifted off", "bounced", "porpoising"):
    p = np.array([in_waves[h].summary["status_fractions"][text] for h in HS])
    lo, hi = np.array([share_interval(int(round(q * pt["samples"])), pt["samples"], pt["exact"])
                       for q, pt in zip(p, sweep_hs.summary["points"])]).T
    yerr = np.clip(np.array([p - lo, hi - p]), 0.0, None)
    ax2.errorbar(hs_arr, 100 * p, yerr=100 * yerr, fmt="o-", capsize=3, label=text)
ax2.set_xlabel("significant wave height Hs [m]")
ax2.set_ylabel("share of takeoffs [%]")
ax2.set_title("Outcome against Hs (Wilson 95 %)")
ax2.grid(alpha=0.3)
ax2.legend(fontsize=8)
fig.tight_layout()
plt.show()

# %% [markdown]
# ## Which way is safer? The gradient of the smoothed probability of an unsafe takeoff
#
# A status is a step function of the design, so the unsafe share of N samples has no useful
# derivative. `amphijax.margins` gives each run a margin g, how far it came from the thresholds
# that make it unsafe (the porpoising monitor's 1°, the bow's deck edge under the surface, the hull
# back 5 cm under it in the climb), positive once one is crossed, from the same takeoff solved with those
# events not ending it. The mean of σ(g/w) (logistic, width w = 0.1) over fixed keys is a smoothed
# probability of an unsafe takeoff; its gradient comes sample by sample (forward mode). Hs 0.5 m,
# with respect to the CG. The command line: `amphijax montecarlo --samples N --hs 0.5
# --unsafe-gradient --design mass.cg_x_m`.

# %%
from amphijax import Accuracy
from amphijax.design import DesignView
from amphijax.margins import MARGIN_ACCURACY, unsafe_gradient_summary, unsafe_gradients
from amphijax.montecarlo import with_dvarv
from amphijax.sea import with_sea
from amphijax.sweep import sample_keys

hs = 0.5
sea_ac = with_dvarv(with_sea(ac, "jonswap", hs, 5.0 * np.sqrt(hs)), 0.02 * hs)
# smoke mode: the two samples and tolerances of tests/test_margins.py (one compiled program for both)
keys = sample_keys(20, 6)[np.array([0, 4])] if SMOKE else sample_keys(20, 64)
u = unsafe_gradients(sea_ac, keys, DesignView(["mass.cg_x_m"]), lanes=2 if SMOKE else 4,
                     accuracy=Accuracy(rtol=1e-9, atol=1e-11, max_steps=16384) if SMOKE else MARGIN_ACCURACY)
us = unsafe_gradient_summary(u, 0.1)
q = us["parameters"]["mass.cg_x_m"]
print(f"smoothed P(unsafe) {us['smoothed_probability']:.3f} over {us['used']} samples (positive margins "
      f"{us['positive_margin_share']:.1%}); d/d(CG x) = {q['gradient']:.3g} ± {q['standard_error']:.2g} per m")
fig, ax = plt.subplots(figsize=(7, 3))
ax.hist(u["margin"][np.isfinite(u["margin"])], bins=20 if not SMOKE else 4)
ax.axvline(0, color="k", lw=0.8)
ax.set_xlabel("margin g (> 0: unsafe)")
ax.set_ylabel("samples")
ax.set_title(f"Safety margins at Hs {hs} m (N = {us['used']})")
fig.tight_layout()
plt.show()
