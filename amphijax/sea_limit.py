"""The limiting sea state of a design: Monte-Carlo takeoffs against the significant wave height.

At each height Hs of a list, N takeoffs in an irregular sea of that Hs (:func:`amphijax.sea.with_sea`,
peak period Tp = 5.0 √Hs unless given, :data:`amphijax.sea.PM_PERIOD_PER_ROOT_HS`; the pilot's
cue noise 0.02 per metre of Hs, :data:`amphijax.montecarlo.DVARV_PER_METRE`), each sample its own
realisation of the sea (:func:`amphijax.montecarlo.run_montecarlo`). A takeoff is *unsafe* when
it does not reach the screen height for a physical reason: porpoising, divergence (nose-in,
stall, sinking), the bow immersed, a bounce back onto the water, no liftoff or no screen height.
A run stopped by the solver's step limit or by a non-finite state says nothing about the
aircraft: it is counted apart ("unresolved") and left out of the probability's denominator,
which assumes such runs are unsafe as often as the resolved ones (their count is reported at
each height). Calm water without cue noise (Hs 0, dvarv 0) is one deterministic takeoff: it is
run once and its share is exact (0 or 1, no interval).

The limiting sea state is the smallest Hs at which the probability of an unsafe takeoff reaches
a stated value P (default 10 %), found by linear interpolation of the sampled fractions between
the two heights that bracket the first crossing. Its uncertainty is where the two bounds of the
Wilson 95 % score interval of each fraction (Wilson 1927, J. Am. Stat. Assoc. 22, 209-212, the
score interval) cross P, interpolated the same way: the upper bound gives the lowest height the
data allow, the lower bound the highest. Heights where no run was resolved are left out of the
crossing. Linear interpolation between sampled heights is amphijax's choice (no model of the
probability's shape is assumed); the band says how well N samples fix each point, not how well
the heights resolve the curve: sample more heights near the limit to narrow that.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from .montecarlo import DVARV_PER_METRE, run_montecarlo
from .sea import PM_PERIOD_PER_ROOT_HS, with_sea
from .status import UNRESOLVED, Status
#: The default probability of an unsafe takeoff that defines the limiting sea state [-].
DEFAULT_PROBABILITY = 0.1


def wilson_interval(k: int, n: int, z: float = 1.96) -> tuple[float, float]:
    """The Wilson score interval of a binomial proportion k/n (z = 1.96: 95 %); (0, 1) for n = 0."""
    if n == 0:
        return 0.0, 1.0
    p = k / n
    centre = (p + z * z / (2 * n)) / (1 + z * z / n)
    half = z * math.sqrt(p * (1 - p) / n + z * z / (4 * n * n)) / (1 + z * z / n)
    # exact at the ends (round-off put 1 - 1e-16 for k = n, 3e-17 for k = 0) and around k/n
    lo = 0.0 if k == 0 else min(max(centre - half, 0.0), p)
    hi = 1.0 if k == n else max(min(centre + half, 1.0), p)
    return lo, hi


def share_interval(k: int, n: int, exact: bool = False) -> tuple[float, float]:
    """The 95 % interval of the share k/n: Wilson's, or the share itself when ``exact`` (a
    deterministic takeoff); (0, 1) for n = 0."""
    if exact and n:
        return k / n, k / n
    return wilson_interval(k, n)


def unsafe_fraction(status) -> tuple[int, int, int]:
    """(unsafe, resolved, unresolved) counts of an array of status values (see the module docstring)."""
    st = np.asarray(status)
    undecided = np.isin(st, [int(s) for s in UNRESOLVED])
    unresolved = int(undecided.sum())
    return int(((st != Status.LIFTED_OFF) & ~undecided).sum()), st.size - unresolved, unresolved


def first_crossing(heights, values, level) -> float | None:
    """The height [m] where the piecewise-linear ``values`` against ``heights`` first reach
    ``level``: the first height if it is already there, None if it never is."""
    h, v = np.asarray(heights, float), np.asarray(values, float)
    above = np.nonzero(v >= level)[0]
    if above.size == 0:
        return None
    j = int(above[0])
    if j == 0:
        return float(h[0])
    return float(h[j - 1] + (level - v[j - 1]) / (v[j] - v[j - 1]) * (h[j] - h[j - 1]))


@dataclass
class SeaStateSweep:
    """The result of :func:`sea_state_sweep`: ``summary`` (JSON-ready) and the Monte-Carlo
    study of each height (:class:`amphijax.montecarlo.MonteCarloResult`)."""

    summary: dict
    studies: list


def limiting_height(heights, unsafe, resolved, probability=DEFAULT_PROBABILITY, exact=None) -> dict:
    """The limiting Hs and its band from the unsafe counts at each height (module docstring).

    ``exact``: per height, whether its share is exact (a deterministic takeoff: no interval).
    Returns {"limiting_hs_m", "band_m": [low, high], "reached"}. ``limiting_hs_m`` is None when
    the fraction never reaches ``probability``. ``band_m``: low is where the upper Wilson bound
    reaches it, high where the lower bound does; None where a bound never does (the limit may
    lie beyond the largest height). A limit or bound equal to the first height means "at or
    below it" (``reached`` = "at the first height"). Heights with no resolved run are left out.
    """
    exact = [False] * len(heights) if exact is None else list(exact)
    keep = [j for j, r in enumerate(resolved) if r > 0]
    h = [float(heights[j]) for j in keep]
    frac = [unsafe[j] / resolved[j] for j in keep]
    bounds = [share_interval(unsafe[j], resolved[j], exact[j]) for j in keep]
    if not h:
        return {"limiting_hs_m": None, "band_m": [None, None], "reached": "no resolved run"}
    lim = first_crossing(h, frac, probability)
    low = first_crossing(h, [b[1] for b in bounds], probability)
    high = first_crossing(h, [b[0] for b in bounds], probability)
    if lim is None:
        reached = "not within the heights"
    elif lim == h[0]:
        reached = "at the first height"
    else:
        reached = "between sampled heights"
    return {"limiting_hs_m": lim, "band_m": [low, high], "reached": reached}


def sea_state_sweep(aircraft, heights, samples: int, *, probability: float = DEFAULT_PROBABILITY, seed: int = 0,
                    spectrum: str = "jonswap", tp=None, gamma=None, heading_deg: float = 180.0, dvarv=None,
                    accuracy=None, lanes=None, progress=None) -> SeaStateSweep:
    """``samples`` takeoffs at each Hs of ``heights`` [m] (increasing, 0-15 m; 0 is calm water),
    the probability of an unsafe takeoff at each with its Wilson 95 % interval, and the limiting
    sea state (module docstring).

    ``tp``: a fixed peak period [s] for every height (default 5.0 √Hs, a fully developed sea);
    ``gamma``, ``heading_deg``, ``spectrum``: as :func:`amphijax.sea.with_sea`; ``dvarv``: the cue
    noise variance (default 0.02 per metre of Hs). The same ``seed`` at every height: sample i
    has the same key everywhere (common random numbers across heights). Every height's sea is
    checked before the first takeoff (a ValueError naming the height). Calm water without cue
    noise runs once, its share exact (``"exact": true`` in its point).
    """
    hs = [float(h) for h in heights]
    if not hs:
        raise ValueError("heights: give at least one significant wave height")
    if any(not (0.0 <= h <= 15.0) or not math.isfinite(h) for h in hs):
        raise ValueError(f"heights must lie in 0-15 m, got {hs}")
    if any(b <= a for a, b in zip(hs, hs[1:])):
        raise ValueError(f"heights must increase, got {hs}")
    if not 0.0 < probability < 1.0:
        raise ValueError(f"probability must lie in (0, 1), got {probability}")
    seas = []
    for h in hs:  # every height's sea checked before the first takeoff
        if h == 0.0:
            seas.append((with_sea(aircraft, "none"), None))
            continue
        period = tp if tp is not None else PM_PERIOD_PER_ROOT_HS * math.sqrt(h)
        try:
            seas.append((with_sea(aircraft, spectrum, h, period, gamma=gamma, heading_deg=heading_deg), period))
        except ValueError as err:
            raise ValueError(f"Hs {h:g} m: {err}" + ("" if tp is not None else
                             f" (the default Tp = 5.0 √Hs = {period:.3g} s; give tp)")) from None
    studies, points = [], []
    for h, (ac, period) in zip(hs, seas):
        dv = DVARV_PER_METRE * h if dvarv is None else dvarv
        exact = h == 0.0 and dv == 0.0  # calm water, no cue noise: one deterministic takeoff
        n = 1 if exact else samples
        mc = run_montecarlo(ac, n, dv, seed=seed, gradient_samples=0, accuracy=accuracy, lanes=lanes,
                            progress=progress, accelerations=True)
        studies.append(mc)
        u, r, unres = unsafe_fraction(mc.samples.status)
        lo, hi = share_interval(u, r, exact)
        d = mc.summary["indicators"]["liftoff_distance_m"]
        points.append({"hs_m": h, "tp_s": period, "dvarv": dv, "samples": n, "exact": exact, "unsafe": u,
                       "resolved": r, "unresolved": unres, "unsafe_probability": u / r if r else None,
                       "wilson95": [lo, hi], "status_fractions": mc.summary["status_fractions"],
                       "liftoff_distance_m": {k: d[k] for k in ("mean", "std", "p5", "p95", "n")},
                       "peak_normal_load_factor": mc.summary["peak_normal_load_factor"],
                       "seconds": mc.summary["seconds"]})
    limit = limiting_height(hs, [p["unsafe"] for p in points], [p["resolved"] for p in points], probability,
                            exact=[p["exact"] for p in points])
    summary = {"aircraft": aircraft.name, "spectrum": spectrum, "heading_deg": heading_deg, "seed": seed,
               "probability": probability,
               "unsafe_statuses": [s.label for s in Status if s not in (Status.LIFTED_OFF, *UNRESOLVED)],
               "points": points, **limit}
    return SeaStateSweep(summary=summary, studies=studies)


def limit_text(summary: dict) -> str:
    """One line on the limiting Hs and its band, from :func:`sea_state_sweep`'s summary."""
    if summary.get("reached") == "no resolved run":
        return "undetermined: no run was resolved at any height"
    h0, h1 = summary["points"][0]["hs_m"], summary["points"][-1]["hs_m"]
    lo, hi = summary["band_m"]
    lim = summary["limiting_hs_m"]

    def at(x):
        if x is None:
            return f"beyond {h1:g} m"
        return f"at or below {h0:g} m" if x == h0 else f"{x:.2f} m"
    if lo is None and hi is None:
        band = f"the Wilson 95 % band lies beyond {h1:g} m"
    elif lo == h0 and lim != h0:
        band = (f"Wilson 95 % band {at(lo)} (the samples at {h0:g} m cannot rule the probability out there) "
                f"to {at(hi)}")
    elif lo == hi:
        band = f"Wilson 95 % band {at(lo)}"
    else:
        band = f"Wilson 95 % band {at(lo)} to {at(hi)}"
    if lim is None:
        return f"not reached up to Hs {h1:g} m ({band})"
    return f"Hs {at(lim)} ({band})"


def sea_state_figure(result: SeaStateSweep, path, title=""):
    """The probability of an unsafe takeoff against Hs with its Wilson bars and the limit, to ``path``."""
    import matplotlib.pyplot as plt

    s = result.summary
    h = np.array([p["hs_m"] for p in s["points"]])
    p = np.array([np.nan if p["unsafe_probability"] is None else p["unsafe_probability"] for p in s["points"]])
    lo = np.array([q["wilson95"][0] for q in s["points"]])
    hi = np.array([q["wilson95"][1] for q in s["points"]])
    fig, ax = plt.subplots(figsize=(7, 4))
    ax.errorbar(h, 100 * p, yerr=100 * np.clip(np.array([p - lo, hi - p]), 0.0, None), fmt="o-", capsize=3,
                label="unsafe (Wilson 95 %)")
    ax.axhline(100 * s["probability"], color="k", lw=0.8, ls="--", label=f"P = {s['probability']:.0%}")
    if s["limiting_hs_m"] is not None:
        ax.axvline(s["limiting_hs_m"], color="C3", lw=1.2, label=f"limiting Hs {s['limiting_hs_m']:.2f} m")
    band = [b for b in s["band_m"]]
    if band[0] is not None:
        ax.axvspan(band[0], band[1] if band[1] is not None else h[-1], color="C3", alpha=0.15)
    ax.set_xlabel("significant wave height Hs [m]")
    ax.set_ylabel("probability of an unsafe takeoff [%]")
    ax.set_title(title or f"{s['aircraft']}: limiting sea state ({s['points'][0]['samples']} samples per height)")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(path, format="png", dpi=120)
    plt.close(fig)
