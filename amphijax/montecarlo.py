"""Monte-Carlo takeoffs: N runs with independent visual-cue noise, their statistics, and the
gradients with respect to the design at fixed noise of the mean liftoff distance and (on request)
of the smoothed probability of an unsafe takeoff (:mod:`amphijax.margins`).

Sample *i* uses the key ``fold_in(key(seed), i)`` (:func:`amphijax.sweep.sample_keys`), so a
sample's noise, and with :func:`amphijax.sweep.sweep`'s fixed-width blocks its result to the
last bit, depend only on (seed, i), never on the batch size, the chunking or the devices.

Sea state
---------
The sea enters twice, from the same sample key (:func:`amphijax.sea.sea_key`: one key, one
physical situation). The hull runs on the aircraft's ``[run]`` sea (:mod:`amphijax.sea`; each
sample its own realisation of it; ``wave_spectrum = "none"``, the default, is calm water). And
the pilot's visual cues are noisy (:func:`amphijax.pilot.cue_input`: the pitch and pitch-rate
cues are multiplied by 1 + n, n ~ N(0, dvarv) clipped smoothly at ±2 dvarv), standing for a
pilot judging attitude against a moving sea surface. The wave-height bands are the WMO sea-state
code (WMO No. 306, Manual on Codes, code table 3700, "State of the sea"); the mapping to dvarv is
amphijax's own choice, not from a source: dvarv = 0.02 per metre of wave height (the band's
upper height for a sea state, Hs for a given sea), so that sea state 4 (waves to 2.5 m, near the
2 m often quoted for large amphibians) gives dvarv = 0.05, a cue error clipped at ±10 %. Codes
7-9 (waves above 6 m) are beyond any flying boat's takeoff limits and are refused.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import equinox as eqx
import jax
import jax.numpy as jnp
import numpy as np

from .design import DesignView
from .margins import DEFAULT_WIDTH, unsafe_gradient_summary, unsafe_gradients
from .options import Accuracy
from .sensitivity import DEFAULT_DESIGN
from .solve import rest_wave_table, simulate
from .status import Status, status_fractions
from .sweep import INDICATORS as SWEEP_INDICATORS
from .sweep import (DEFAULT_CHUNK, PEAKS, SEA_SWEEP_ACCURACY, SWEEP_ACCURACY, per_sample_design, sample_keys,
                    sweep)
from .error_mode import scoped

#: WMO code 3700: (description, lowest and highest wave height [m], dvarv [-]).
SEA_STATES = {
    0: ("calm (glassy)", 0.0, 0.0, 0.0),
    1: ("calm (rippled)", 0.0, 0.1, 0.002),
    2: ("smooth (wavelets)", 0.1, 0.5, 0.01),
    3: ("slight", 0.5, 1.25, 0.025),
    4: ("moderate", 1.25, 2.5, 0.05),
    5: ("rough", 2.5, 4.0, 0.08),
    6: ("very rough", 4.0, 6.0, 0.12),
}
DVARV_PER_METRE = 0.02

#: The indicators summarised: (name in the output, SweepResult field, unit, scale from SI).
INDICATORS = (
    ("liftoff_time_s", "liftoff_time", "s", 1.0),
    ("liftoff_distance_m", "liftoff_distance", "m", 1.0),
    ("liftoff_speed_mps", "liftoff_speed", "m/s", 1.0),
    ("liftoff_pitch_deg", "liftoff_pitch", "deg", 180.0 / math.pi),
    ("screen_time_s", "screen_time", "s", 1.0),
    ("screen_distance_m", "screen_distance", "m", 1.0),
    ("screen_speed_mps", "screen_speed", "m/s", 1.0),
)


def sea_state_dvarv(code: int) -> float:
    """dvarv for a WMO sea-state code 0-6 (see the module docstring)."""
    if code not in SEA_STATES:
        raise ValueError(f"sea state must be a WMO code 0-6, got {code} (7-9: waves over 6 m, beyond any flying "
                         "boat's takeoff limits)")
    return SEA_STATES[code][3]


#: Accuracy of the Monte-Carlo gradient: tighter than simulate's default (1e-7): reverse mode
#: differentiates the solver's steps, finite differences of the mean also see the adaptive steps
#: move; at rtol 1e-8 the two agree to about 1e-6 relative (tests/test_sweep.py), at 1e-7 only
#: to about 1e-4.
GRADIENT_ACCURACY = Accuracy(rtol=1e-8, atol=1e-10, max_steps=16384)


GRADIENT_SAMPLES = 32  # default number of samples for the gradient (about 1 s each on one core)


def with_dvarv(aircraft, dvarv):
    """``aircraft`` with the pilot's cue-noise variance set to ``dvarv`` [-]."""
    value = jnp.asarray(dvarv, dtype=jnp.result_type(aircraft.pilot.dvarv))
    return eqx.tree_at(lambda a: a.pilot.dvarv, aircraft, value)


def study_status(ok) -> str:
    """The study's status from its samples' (``ok``: reached the screen): every sample, some of
    them (the statistics are over those) or none (no statistics: null)."""
    n, k = int(np.size(ok)), int(np.sum(ok))
    if k == n:
        return "every sample lifted off"
    return f"{k} of {n} samples lifted off" if k else "no sample lifted off"


def describe(x, unit: str) -> dict:
    """Mean, std (ddof 1), P5, P50, P95 and max of the finite values of ``x``, with ``unit`` and
    their count n; NaN for each (n = 0) when there are none."""
    x = np.asarray(x, dtype=float)
    x = x[np.isfinite(x)]
    if x.size == 0:
        return {k: float("nan") for k in ("mean", "std", "p5", "p50", "p95", "max")} | {"unit": unit, "n": 0}
    p5, p50, p95 = np.percentile(x, [5, 50, 95])
    return {"mean": float(np.mean(x)), "std": float(np.std(x, ddof=1)) if x.size > 1 else 0.0,
            "p5": float(p5), "p50": float(p50), "p95": float(p95), "max": float(np.max(x)), "unit": unit,
            "n": int(x.size)}


def statistics(result, indicators=INDICATORS) -> dict:
    """:func:`describe` of each indicator over the samples that lifted off and reached the
    screen (status 0); NaN where there are none."""
    ok = result.ok
    return {name: describe(np.asarray(getattr(result, attr), dtype=float)[ok] * scale, unit)
            for name, attr, unit, scale in indicators}


class GradientElement(eqx.Module):
    """One sample's liftoff distance, status and gradient with respect to the design vector at
    its fixed noise: (aircraft, table, key data, design vector) -> dict (for :func:`map_blocks`)."""

    view: DesignView
    accuracy: Accuracy
    impl: str = eqx.field(static=True)
    table_per_element: bool = eqx.field(static=True)

    def __call__(self, ac, table, key_data, v):
        """{distance [m], status, gradient [m per file unit]} of one sample."""
        key = jax.random.wrap_key_data(key_data, impl=self.impl)

        def distance(u):
            a = self.view.apply(ac, u)
            r = simulate(a, key=key, table=rest_wave_table(a) if self.table_per_element else table,
                         accuracy=self.accuracy)
            return r.liftoff_distance, r.status

        (d, status), g = jax.value_and_grad(distance, has_aux=True)(v)
        return {"distance": d, "status": status, "gradient": g}


@scoped
def distance_gradients(aircraft, keys, design, *, values=None, accuracy=GRADIENT_ACCURACY, lanes=4,
                       chunk_size=256, devices=None, placement="devices", progress=None):
    """Per-sample liftoff distance and its gradient with respect to ``design`` (names or a
    DesignView) at each sample's fixed noise.

    ``values``: an [M, k] array of design values per sample (file units); None evaluates every
    sample at the aircraft's own. Returns (distance [M], status [M], gradient [M, k], view, the
    aircraft's design values [k], info). Reverse mode through the solve
    (RecursiveCheckpointAdjoint): the memory per lane is large, hence the narrow default ``lanes``.
    """
    def make(view, impl, per_table):
        return GradientElement(view=view, accuracy=accuracy, impl=impl, table_per_element=per_table)

    arrays, view, v0, info = per_sample_design(make, aircraft, keys, design, values=values, lanes=lanes,
                                               chunk_size=chunk_size, devices=devices, placement=placement,
                                               progress=progress, desc="gradient")
    return arrays["distance"], arrays["status"].astype(np.int64), arrays["gradient"], view, v0, info


@dataclass
class MonteCarloResult:
    """A Monte-Carlo study: its JSON-able summary, the sweep and the per-sample gradients."""

    summary: dict  # the JSON-able report
    samples: object  # SweepResult of the forward sweep
    gradients: np.ndarray | None = None  # per-sample d(liftoff distance)/d(design) [M, k]
    gradient_status: np.ndarray | None = None
    extra: dict = field(default_factory=dict)


def peak_statistics(result) -> dict:
    """:func:`describe` of the peak normal load factors (:data:`amphijax.sweep.PEAKS`) [g] over
    every sample where they are finite, whatever its status (a porpoising run's impacts count
    too): {"cg": {...}, "seat": {...}}; n = 0 (NaN values) when not computed."""
    return {name.removeprefix("peak_nz_"): describe(getattr(result, name), "g") for name in PEAKS}


def run_montecarlo(aircraft, samples: int, dvarv: float, *, seed: int = 0, design=None, gradient_samples=None,
                   accuracy=None, lanes=None, chunk_size=None, devices=None, progress=None,
                   accelerations=None, unsafe_gradient: bool = False,
                   unsafe_width: float = DEFAULT_WIDTH) -> MonteCarloResult:
    """N noisy takeoffs (the forward sweep, :data:`amphijax.sweep.SWEEP_ACCURACY` by default, and
    :data:`amphijax.sweep.SEA_SWEEP_ACCURACY` in a sea: each sample its own realisation of it),
    their statistics and status fractions, and the CRN gradient of the mean liftoff distance
    over the first ``gradient_samples`` samples (default min(N, 32); 0 skips it) at rtol 1e-8,
    with its standard error over those samples. ``accelerations``: also the peak normal load
    factors at the CG and the pilot's seat (:data:`amphijax.sweep.PEAKS`; their statistics in
    ``summary["peak_normal_load_factor"]``); None: in a sea only (they cost a force evaluation
    every 0.02 s). ``unsafe_gradient``: also the CRN gradient of the smoothed probability of an
    unsafe takeoff (:func:`amphijax.margins.unsafe_gradients`, logistic width ``unsafe_width``)
    over the same gradient samples, in ``summary["unsafe_gradient"]`` (its per-sample margins and
    gradients in ``extra["unsafe"]``)."""
    if samples < 1:
        raise ValueError(f"samples must be >= 1, got {samples}")
    m = min(samples, GRADIENT_SAMPLES) if gradient_samples is None else min(int(gradient_samples), samples)
    if unsafe_gradient:  # checked before any takeoff runs
        if m < 1:
            raise ValueError("unsafe_gradient needs gradient samples (gradient_samples > 0)")
        if not (math.isfinite(unsafe_width) and unsafe_width > 0):
            raise ValueError(f"unsafe_width must be finite and > 0, got {unsafe_width}")
    ac = with_dvarv(aircraft, dvarv)
    keys = sample_keys(seed, samples)
    opts = accuracy or (SWEEP_ACCURACY if aircraft.run.wave_spectrum == "none" else SEA_SWEEP_ACCURACY)
    if accelerations is None:
        accelerations = aircraft.run.wave_spectrum != "none"
    outputs = SWEEP_INDICATORS + ("status", "num_steps") + (PEAKS if accelerations else ())
    res = sweep(ac, keys=keys, accuracy=opts, lanes=lanes, chunk_size=chunk_size or DEFAULT_CHUNK,
                devices=devices, progress=progress, outputs=outputs)
    summary = {
        "aircraft": ac.name, "samples": samples, "seed": seed, "dvarv": float(dvarv),
        "solver": {"rtol": opts.rtol, "atol": opts.atol, "lanes": res.info["lanes"], "dtype": res.info["dtype"]},
        "devices": res.info["devices"], "processes": res.info["processes"], "seconds": res.info["seconds"],
        "status": study_status(res.ok),
        "status_fractions": res.fractions(),
        "indicators": statistics(res),
    }
    if accelerations:
        summary["peak_normal_load_factor"] = peak_statistics(res)
    out = MonteCarloResult(summary=summary, samples=res)
    if m > 0:
        names = tuple(design) if design else DEFAULT_DESIGN
        d, st, g, view, v0, info = distance_gradients(ac, keys[:m], names, devices=devices, progress=progress)
        ok = st == 0
        n_ok = int(ok.sum())
        mean_g = g[ok].mean(axis=0) if n_ok else np.full(len(names), np.nan)
        se = g[ok].std(axis=0, ddof=1) / math.sqrt(n_ok) if n_ok > 1 else np.full(len(names), np.nan)
        gopt = GRADIENT_ACCURACY
        summary["gradient"] = {
            "quantity": "mean liftoff distance [m] over the gradient samples that lifted off",
            "samples": m, "used": n_ok, "rtol": gopt.rtol, "atol": gopt.atol,
            "mean_liftoff_distance_m": float(d[ok].mean()) if n_ok else float("nan"),
            "seconds": info["seconds"],
            "parameters": {n: {"value": float(v0[j]), "unit": view.units[j], "gradient": float(mean_g[j]),
                               "standard_error": float(se[j])} for j, n in enumerate(view.names)},
            "status_fractions": status_fractions(st),
        }
        out.gradients, out.gradient_status = g, st
        if unsafe_gradient:
            u = unsafe_gradients(ac, keys[:m], view, width=unsafe_width, devices=devices, progress=progress)
            summary["unsafe_gradient"] = unsafe_gradient_summary(u, unsafe_width)
            out.extra["unsafe"] = u
    return out


def histogram_figure(result: MonteCarloResult, path, title=""):
    """Histograms of liftoff distance, liftoff time, screen distance and liftoff speed."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    res = result.samples
    ok = res.ok
    panels = [("liftoff_distance_m", "liftoff_distance", "liftoff distance [m]", 1.0),
              ("liftoff_time_s", "liftoff_time", "liftoff time [s]", 1.0),
              ("screen_distance_m", "screen_distance", "distance to the screen [m]", 1.0),
              ("liftoff_speed_mps", "liftoff_speed", "liftoff speed [m/s]", 1.0)]
    fig, axes = plt.subplots(2, 2, figsize=(10, 7))
    for ax, (name, attr, label, scale) in zip(axes.flat, panels):
        x = np.asarray(getattr(res, attr), dtype=float)[ok] * scale
        s = result.summary["indicators"][name]
        if x.size:
            ax.hist(x, bins=max(10, min(60, int(np.sqrt(x.size)) * 2)), color="tab:blue", alpha=0.8)
            for q, style in (("p5", ":"), ("p50", "-"), ("p95", ":")):
                ax.axvline(s[q], color="k", ls=style, lw=1)
        ax.set_xlabel(label)
        ax.set_ylabel("samples")
        ax.set_title(f"mean {s['mean']:.4g}, std {s['std']:.3g} (P5/P50/P95 lines)", fontsize=9)
    fr = result.summary["status_fractions"]
    failed = ", ".join(f"{k} {v:.1%}" for k, v in fr.items() if v > 0 and k != Status.LIFTED_OFF.label) or "none"
    fig.suptitle(f"{title}\nN = {len(res)}, dvarv = {result.summary['dvarv']:g}; lifted off "
                 f"{fr[Status.LIFTED_OFF.label]:.1%}; other statuses: {failed}", fontsize=10)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


