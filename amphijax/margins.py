"""Safety margins of a takeoff, and the smoothed probability of an unsafe one with its CRN gradient.

A takeoff is unsafe (:mod:`amphijax.sea_limit`) when one of its thresholds is crossed: the
porpoising monitor's 1° (:data:`amphijax.solve.PORPOISING_AMPLITUDE`), the bow's deck edge under
the local surface, the hull back more than :data:`amphijax.solve.TOUCHDOWN_DEPTH` under it in the
climb (a bounce), the pitch limit (divergence, no screen height). The status says which; but it is
a step function of the design, so the unsafe share of N samples has no useful derivative.

The *margin* g of a run says how far it came from its thresholds, positive once one is crossed:
the largest over the run of

* porpoising: max |θ − 2 lag₁θ + lag₂θ| on the water / PORPOISING_AMPLITUDE − 1;
* the bow: −(lowest clearance of the deck edge on the water) / :data:`MARGIN_LENGTH`;
* a bounce: −(lowest clearance of the hull in the climb) / MARGIN_LENGTH − 1;

read every :data:`amphijax.sweep.PEAK_DT` and at the water run's end (each extremum refined
between the rows, :func:`peak`) from the same takeoff solved with those three events not ending
it (:func:`amphijax.solve.simulate_with_history` with ``margins=True``). Up to the first crossing
the two solves are the same trajectory, so at equal tolerances g > 0 where the status run is
unsafe for one of these reasons, up to crossings shorter than the rows' 0.02 s or than the
status run's steps (its events are judged at its step ends; the rows may catch a crossing
between them; tests/test_margins.py compares them sample by sample). A run that ends unsafe
without a margin (no liftoff by the end time, diverged, no screen height) gets g at least
:data:`NO_MARGIN` and no derivative of that part; a run the solver did not resolve
(:data:`amphijax.status.UNRESOLVED`) g = NaN, left out as :mod:`amphijax.sea_limit` leaves it out.

The smoothed indicator σ(g/w) (the logistic function, width w, :data:`DEFAULT_WIDTH`) is a
continuous function of the design wherever the run's course is; its mean over fixed sample keys
(common random numbers) is a smoothed probability of an unsafe takeoff, differentiated sample
by sample in forward mode (:func:`unsafe_gradients`). As w → 0 it tends to the unsafe share (of
these reasons); since the logistic is symmetric about its midpoint the bias is of second order,
about −(π²/6) w² p′(0) for a density p of the margins, while the gradient's variance grows as
1/w: w is the user's choice of that trade. Why a logistic: the plain indicator's pathwise
derivative is zero almost everywhere, so common random numbers need a smooth stand-in, and the
logistic is smooth, bounded and 1/2 at the threshold. What no smoothing of g mends: a run whose
course jumps with the design (it switches between lifting off and not, or in or out of the
unresolved set; a grazing liftoff crossing moves to another crest) jumps in σ too, and a
pathwise gradient does not see jumps; the summary gives the margins' solve's statuses so that a
user sees when they are near.

Each part is scaled by its own threshold: the monitor's 1°, and for both clearances the
touchdown depth, 0.05 m (:data:`MARGIN_LENGTH`; the bow's threshold, the surface itself, has no
scale of its own): with w = 0.1 a margin is smoothed over 0.1° of oscillation or 5 mm of
clearance. Measured on the reference at Hs 0.5 m (6 samples): the three bounces went 5-24 mm
past the touchdown depth and the three runs that stayed clear ended 12-66 mm short of it
(margins 0.09 to 0.48 and −0.25 to −1.3), so that a width of 1 would smooth across every sample
and bias the probability towards 1/2.

How well the per-sample derivatives hold (tests/test_margins.py, float64, rtol 1e-9): a margin
set by the porpoising monitor on the water run agrees with central differences to 1e-4; a
bounce's derivative with respect to the CG scatters by about ±10 % on a scale of 0.1 mm of the
design (-0.49 to -0.62 per metre at 13 points within ±8 mm, against central differences of
-0.538 to -0.544) while the margin itself is smooth to 1e-7: the hull's brief contact with a
crest in the climb is resolved by steps whose size the solver chooses for the state, not for its
derivatives. Worse, a bounce margin moves with the liftoff time (the climb's pilot reference
starts at liftoff), which a grazing liftoff crossing makes very sensitive to the design: at Hs
0.5 m two of 16 samples gave -542 and +233 per metre of CG against -12 to +0.3 for the other 14
(README, waves). So the per-sample derivatives of bounce margins are heavy-tailed, and a
bounce-dominated gradient needs many samples before its sign can be trusted; the standard error
is reported with it.
"""

from __future__ import annotations

import math

import equinox as eqx
import jax
import jax.numpy as jnp
import numpy as np

from .design import DesignView
from .options import Accuracy
from .solve import PORPOISING_AMPLITUDE, TOUCHDOWN_DEPTH, rest_wave_table, simulate_with_history
from .status import UNRESOLVED, Status, status_fractions
from .sweep import PEAK_DT, per_sample_design
from .error_mode import scoped

#: Clearance [m] per unit of margin (bow and bounce): the touchdown depth (module docstring).
MARGIN_LENGTH = TOUCHDOWN_DEPTH
#: Default width of the logistic smoothing of the margin [-] (module docstring).
DEFAULT_WIDTH = 0.1
#: Accuracy of the margins' solves: simulate's default tolerances (the liftoff-distance gradient's
#: 1e-8 costs about twice the steps in a sea, and the heavy tails of bounce derivatives, module
#: docstring, dominate its error), a longer step limit for a sea.
MARGIN_ACCURACY = Accuracy(rtol=1e-7, atol=1e-9, max_steps=16384)
#: Margin given to a run that ended unsafe without one (no liftoff, diverged, no screen height).
NO_MARGIN = 1.0
#: The parts of a margin, in :func:`margins_of`'s output.
PARTS = ("porpoising", "bow", "bounce")


def peak(x, valid):
    """The largest of the rows ``x`` where ``valid``, refined by the parabola through it and its
    two neighbours (when they are valid rows too): the extremum of the continuous history, not
    of its samples (−inf without a valid row).

    Why: the climb's rows start at the liftoff time, so they slide along the history when the
    design moves it; the largest sample then carries the grid's motion into its derivative (the
    history's slope there times the liftoff time's derivative: measured on a bounce at Hs 0.5 m, a
    derivative 2.6 times the central differences'). The parabola's vertex moves with the history,
    not with the grid, to the third order in the 0.02 s spacing (so when the largest row passes to
    its neighbour, the two parabolas' vertices differ by that order only)."""
    n = x.shape[0]
    i = jnp.argmax(jnp.where(valid, x, -jnp.inf))
    im, ip = jnp.maximum(i - 1, 0), jnp.minimum(i + 1, n - 1)
    a, b, c = x[im], x[i], x[ip]
    curved = valid[im] & valid[ip] & (im < i) & (i < ip) & (a - 2.0 * b + c < 0.0)
    a, c = jnp.where(curved, a, b), jnp.where(curved, c, b)
    den = jnp.where(curved, a - 2.0 * b + c, -1.0)
    top = jnp.where(curved, b - (a - c) ** 2 / (8.0 * den), b)
    return jnp.where(jnp.any(valid), top, -jnp.inf)


def margins_of(result, history) -> dict:
    """The margins of a run solved with ``margins=True`` (``history`` of
    :func:`amphijax.solve.record_margins` rows): each part of :data:`PARTS` and ``unsafe``, the
    largest, with :data:`NO_MARGIN` for a run that ended unsafe without one and NaN for one the
    solver did not resolve (module docstring). Dimensionless; positive once a threshold is
    crossed. The history's rows: the water run's every :data:`amphijax.sweep.PEAK_DT` and its
    last state (the last row), then the climb's."""
    t, rec = history.time, history.records
    on_water = jnp.isfinite(t) & (t <= result.water_end_time)
    in_climb = jnp.isfinite(t) & (t > result.water_end_time)
    porpoising = peak(rec["oscillation"], on_water) / PORPOISING_AMPLITUDE - 1.0
    bow = peak(-rec["bow_clearance"], on_water & jnp.isfinite(rec["bow_clearance"])) / MARGIN_LENGTH
    bounce = peak(-rec["clearance"], in_climb) / MARGIN_LENGTH - 1.0
    g = jnp.maximum(jnp.maximum(porpoising, bow), bounce)
    status = result.status
    unresolved = jnp.isin(status, jnp.asarray([int(u) for u in UNRESOLVED]))
    ended = ~unresolved & (status != Status.LIFTED_OFF)  # any other end is unsafe whatever its margin
    g = jnp.where(ended, jnp.maximum(g, NO_MARGIN), g)
    g = jnp.where(unresolved, jnp.nan, g)
    return {"porpoising": porpoising, "bow": bow, "bounce": bounce, "unsafe": g}


def takeoff_margins(aircraft, *, key=None, table=None, accuracy: Accuracy = MARGIN_ACCURACY):
    """(result, margins) of one takeoff with the margins' events (:func:`margins_of`); pure and
    jittable, differentiable with respect to every float leaf of ``aircraft``. The result's
    status never reads porpoising, bow immersed or bounced: the margins say those."""
    r, h = simulate_with_history(aircraft, key=key, table=table, accuracy=accuracy, history_dt=PEAK_DT,
                                 history_forces="margins", margins=True)
    return r, margins_of(r, h)


def smoothed_unsafe(margin, width: float = DEFAULT_WIDTH):
    """σ(g/w): the smoothed indicator of an unsafe run of margin g (NaN stays NaN)."""
    if not (math.isfinite(width) and width > 0):
        raise ValueError(f"the smoothing width must be finite and > 0, got {width}")
    return jax.nn.sigmoid(margin / width)


class UnsafeElement(eqx.Module):
    """One sample's margin, status, smoothed indicator and its gradient with respect to the
    design vector at its fixed key: (aircraft, table, key data, design vector) -> dict (for
    :func:`amphijax.sweep.map_blocks`)."""

    view: DesignView
    accuracy: Accuracy
    width: float = eqx.field(static=True)
    impl: str = eqx.field(static=True)
    table_per_element: bool = eqx.field(static=True)

    def __call__(self, ac, table, key_data, v):
        """{margin, parts, status, smoothed [-], gradient [per file unit]} of one sample."""
        key = jax.random.wrap_key_data(key_data, impl=self.impl)

        def smoothed(u):
            a = self.view.apply(ac, u)
            r, m = takeoff_margins(a, key=key, table=rest_wave_table(a) if self.table_per_element else table,
                                   accuracy=self.accuracy)
            s = smoothed_unsafe(m["unsafe"], self.width)
            return s, (s, m, r.status)

        # forward mode (one tangent per parameter): about as fast as reverse mode for the few
        # parameters of a design study (amphijax.options.Differentiation) and compiled sooner
        # (measured on the reference in a sea, the first call for 3 samples and 1 parameter: 208 s
        # against reverse mode's 297 s, with other work beside it); the two agree to 1e-3
        g, (s, m, status) = jax.jacfwd(smoothed, has_aux=True)(v)
        return {"smoothed": s, "gradient": g, "status": status, "margin": m["unsafe"]} | {
            f"margin_{p}": m[p] for p in PARTS}


@scoped
def unsafe_gradients(aircraft, keys, design, *, width: float = DEFAULT_WIDTH, accuracy: Accuracy = MARGIN_ACCURACY,
                     lanes: int = 4, chunk_size: int = 256, devices=None, placement: str = "devices",
                     progress=None) -> dict:
    """Per-sample margins and the CRN gradient of the smoothed probability of an unsafe takeoff.

    ``design``: parameter names or a :class:`amphijax.design.DesignView`; each sample at its key
    (the aircraft's ``[run]`` sea, its own realisation, and the pilot's cue noise). Returns a dict:
    ``smoothed`` [M] (σ(g/w)), ``margin`` [M] and ``margin_<part>`` [M] (:func:`margins_of`),
    ``status`` [M] (of the margins' solve), ``gradient`` [M, k] (per file unit), ``view``, ``values``
    (the design's values [k]), ``info`` (timing, lanes, tolerances). Forward mode through the solve (one
    tangent per parameter, carried by every lane), hence the narrow default ``lanes``.
    """
    smoothed_unsafe(0.0, width)  # checks the width before any tracing

    def make(view, impl, per_table):
        return UnsafeElement(view=view, accuracy=accuracy, width=float(width), impl=impl, table_per_element=per_table)

    arrays, view, v0, info = per_sample_design(make, aircraft, keys, design, lanes=lanes, chunk_size=chunk_size,
                                               devices=devices, placement=placement, progress=progress,
                                               desc="unsafe gradient")
    out = {k: np.asarray(v) for k, v in arrays.items()}
    out["status"] = out["status"].astype(np.int64)
    info.update(rtol=accuracy.rtol, atol=accuracy.atol)
    out.update(view=view, values=v0, info=info)
    return out


def unsafe_gradient_summary(g: dict, width: float) -> dict:
    """The JSON-able summary of :func:`unsafe_gradients`' output: the smoothed probability, the
    share of positive margins, and per parameter the mean gradient with its standard error over
    the resolved samples (NaN where fewer than two)."""
    resolved = np.isfinite(g["margin"])
    ok = resolved & np.all(np.isfinite(g["gradient"]), axis=1)
    n = int(ok.sum())
    grad = g["gradient"][ok]
    mean = grad.mean(axis=0) if n else np.full(len(g["view"].names), np.nan)
    se = grad.std(axis=0, ddof=1) / math.sqrt(n) if n > 1 else np.full(len(g["view"].names), np.nan)
    st = g["status"]
    return {
        "quantity": "smoothed probability of an unsafe takeoff: mean of the logistic of the run's margin over "
                    "the samples the solver resolved (amphijax.margins)",
        "width": float(width), "samples": int(g["margin"].size), "used": n,
        "dropped_non_finite_gradient": int((resolved & ~ok).sum()),
        "rtol": g["info"].get("rtol"), "atol": g["info"].get("atol"),
        "smoothed_probability": float(np.mean(g["smoothed"][ok])) if n else float("nan"),
        "positive_margin_share": float(np.mean(g["margin"][ok] > 0)) if n else float("nan"),
        "margin_solve_status_fractions": status_fractions(st),
        "seconds": g["info"]["seconds"],
        "parameters": {name: {"value": float(g["values"][j]), "unit": g["view"].units[j], "gradient": float(mean[j]),
                              "standard_error": float(se[j])} for j, name in enumerate(g["view"].names)},
    }
