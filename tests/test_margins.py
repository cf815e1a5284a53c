"""Safety margins (amphijax.margins): they say what the statuses say, and the CRN gradient of the
smoothed probability of an unsafe takeoff matches central differences of it."""

import math

import jax.numpy as jnp
import numpy as np
import pytest

from amphijax import Accuracy, Status, sea
from amphijax.design import DesignView
from types import SimpleNamespace

from amphijax.margins import (MARGIN_LENGTH, NO_MARGIN, PARTS, margins_of, peak, smoothed_unsafe,
                              unsafe_gradient_summary, unsafe_gradients)
from amphijax.solve import History, simulate_with_history
from amphijax.montecarlo import with_dvarv
from amphijax.sea_limit import unsafe_fraction
from amphijax.sweep import sample_keys, sweep

#: Samples 0 and 4 of seed 20 at Hs 0.5 m: one bounces (its hull goes 15 mm past the touchdown
#: depth), the other stays clear (its largest part the porpoising monitor's, 0.67° against 1°;
#: measured 2026-12-25 at rtol 1e-7), so both sides of the threshold are tried.
SAMPLES = (0, 4)
#: Tight tolerances: central differences of an adaptive solve see its steps move (at rtol 1e-7 the
#: differences of the bounce's margin changed by 20 % between steps of 1 and 0.1 mm of the CG).
ACCURACY = Accuracy(rtol=1e-9, atol=1e-11, max_steps=16384)
STEP = 2e-3  # [m] of the CG for the differences


@pytest.fixture(scope="module")
def runs(reference_aircraft):
    """The two samples' margins and gradients with respect to the CG at the file's CG and ± STEP
    (one compiled program: the aircraft is an argument), and their status runs."""
    hs = 0.5
    ac = with_dvarv(sea.with_sea(reference_aircraft, "jonswap", hs, 5.0 * math.sqrt(hs)), 0.02 * hs)
    keys = sample_keys(20, 6)[jnp.array(SAMPLES)]
    view = DesignView(["mass.cg_x_m"])
    v0 = np.asarray(view.values(ac))
    out = {d: unsafe_gradients(view.apply(ac, jnp.asarray(v0 + d)), keys, view, accuracy=ACCURACY, lanes=len(SAMPLES))
           for d in (0.0, STEP, -STEP)}
    status = sweep(ac, keys=keys, accuracy=ACCURACY, lanes=len(SAMPLES)).status
    return out, status


@pytest.mark.slow
def test_margins_say_what_the_statuses_say(runs):
    """A positive margin exactly where the status run (the same keys and tolerances, its events
    ending it) is unsafe; the margins' own solve does not stop at a bounce and reaches the screen."""
    out, status = runs
    m = out[0.0]
    unsafe = status != Status.LIFTED_OFF
    assert unsafe.any() and not unsafe.all(), f"the samples should straddle the threshold: {status}"
    assert np.array_equal(m["margin"] > 0, unsafe), (m["margin"], status)
    assert set(m["status"]) == {Status.LIFTED_OFF}
    assert np.all(m["margin"] == np.max([m[f"margin_{p}"] for p in PARTS], axis=0))
    k, resolved, _ = unsafe_fraction(status)
    assert unsafe_gradient_summary(m, 0.1)["positive_margin_share"] == pytest.approx(k / resolved)


@pytest.mark.slow
def test_unsafe_gradient_matches_central_differences(runs):
    """d σ(g/w)/d(CG x), forward mode through the solve, against central differences of σ(g/w)
    over ± 2 mm at fixed keys, sample by sample. The clear sample's margin (the porpoising
    monitor's, on the water run) within 1e-3 relative (measured 6e-5). The bounce's within 20 %:
    its derivative scatters with the design on a scale of 0.1 mm (13 points within ± 8 mm of
    the CG gave -0.49 to -0.62 per metre, the file's CG -0.614, against central differences of
    -0.538 to -0.544 for steps of 0.5-8 mm; measured 2026-12-25 at rtol 1e-9), while the
    margin itself is smooth to 1e-7; a wrong sign or scale, or the sampling grid's motion
    (before :func:`amphijax.margins.peak` refined the extremum the derivative was 2.6 times the
    differences'), fails it. And the summary's mean and standard error."""
    out, status = runs
    g = out[0.0]["gradient"][:, 0]
    fd = (out[STEP]["smoothed"] - out[-STEP]["smoothed"]) / (2 * STEP)
    assert np.all(np.abs(fd) > 1e-2), fd  # both samples near enough the threshold to have a gradient
    bounce = status == Status.BOUNCED
    assert bounce.sum() == 1 and (status[~bounce] == Status.LIFTED_OFF).all(), status
    np.testing.assert_allclose(g[~bounce], fd[~bounce], rtol=1e-3)
    np.testing.assert_allclose(g[bounce], fd[bounce], rtol=0.2)
    summary = unsafe_gradient_summary(out[0.0], 0.1)
    p = summary["parameters"]["mass.cg_x_m"]
    assert p["gradient"] == pytest.approx(np.mean(g))
    assert p["standard_error"] == pytest.approx(np.std(g, ddof=1) / math.sqrt(len(g)))
    assert summary["smoothed_probability"] == pytest.approx(np.mean(out[0.0]["smoothed"]))


def test_peak_finds_the_extremum_between_the_rows():
    """The parabola's vertex: exact for a parabola sampled off its top (and its value does not move
    when the samples slide along it), the largest row itself at an edge, beside an invalid row or
    on a flat top; invalid rows (+inf, NaN) are never chosen; −inf without a valid row."""
    dt = 0.02
    for shift in (0.0, 0.003, 0.0071):
        t = np.arange(12) * dt + shift
        x = 2.0 - 40.0 * (t - 0.1234) ** 2
        assert float(peak(jnp.asarray(x), jnp.ones(12, bool))) == pytest.approx(2.0, rel=1e-13)
    x = jnp.asarray([1.0, 2.0, 3.0, jnp.inf, 0.5])
    valid = jnp.asarray([True, True, True, False, True])
    assert float(peak(x, valid)) == 3.0  # its right neighbour is not a valid row
    assert float(peak(jnp.asarray([3.0, 2.0, 1.0]), jnp.ones(3, bool))) == 3.0  # first row
    assert float(peak(jnp.asarray([1.0, 1.0, 1.0]), jnp.ones(3, bool))) == 1.0  # flat
    assert float(peak(jnp.asarray([jnp.nan, 1.0, 0.0]), jnp.asarray([False, True, True]))) == 1.0
    assert float(peak(jnp.asarray([1.0, 2.0]), jnp.zeros(2, bool))) == -np.inf


def _history(oscillation, clearance, bow, end):
    """A made-up margins history: rows every 0.02 s, the water run ending at ``end`` [s]."""
    t = np.arange(len(oscillation)) * 0.02
    records = {"oscillation": jnp.asarray(oscillation), "clearance": jnp.asarray(clearance),
               "bow_clearance": jnp.asarray(bow)}
    return History(time=jnp.asarray(t), records=records), end


@pytest.mark.parametrize("status, expect", [
    (Status.LIFTED_OFF, "parts"), (Status.NO_LIFTOFF, "ended"), (Status.DIVERGED, "ended"),
    (Status.NO_SCREEN, "ended"), (Status.STEP_LIMIT, "nan"), (Status.NON_FINITE, "nan")])
def test_margins_of_reads_each_part_from_its_phase(status, expect):
    """Porpoising and the bow from the water rows only, the bounce from the climb's only; the
    largest part is the margin; a run that ended unsafe without a margin gets at least NO_MARGIN,
    an unresolved one NaN."""
    deg = float(np.radians(1.0))
    osc = [0.2 * deg, 0.5 * deg, 0.4 * deg, 3.0 * deg, 3.0 * deg]  # the climb's rows never count
    clearance = [-1.0, -1.0, -1.0, 0.2, -0.06]  # on the water the hull is in it: never a bounce
    bow = [1.0, 0.5, 0.8, -5.0, -5.0]
    h, end = _history(osc, clearance, bow, end=0.05)
    result = SimpleNamespace(water_end_time=jnp.asarray(end), status=jnp.asarray(int(status)))
    m = margins_of(result, h)
    def vertex(a, b, c):  # of the parabola through three equally spaced rows
        return b - (a - c) ** 2 / (8 * (a - 2 * b + c))

    assert float(m["porpoising"]) == pytest.approx(vertex(0.2, 0.5, 0.4) - 1.0, rel=1e-12)
    assert float(m["bow"]) == pytest.approx(vertex(-1.0, -0.5, -0.8) / MARGIN_LENGTH, rel=1e-12)
    assert float(m["bounce"]) == pytest.approx(0.06 / MARGIN_LENGTH - 1.0, rel=1e-12)
    largest = max(float(m[p]) for p in PARTS)
    if expect == "parts":
        assert float(m["unsafe"]) == largest
    elif expect == "ended":
        assert float(m["unsafe"]) == max(largest, NO_MARGIN)
    else:
        assert np.isnan(float(m["unsafe"]))


def test_margins_need_their_histories(reference_aircraft):
    """The margins' solve refuses to run without the histories its thresholds are judged on."""
    with pytest.raises(ValueError, match="history_dt"):
        simulate_with_history(reference_aircraft, margins=True)
    with pytest.raises(ValueError, match="history_forces"):
        simulate_with_history(reference_aircraft, margins=True, history_dt=0.02, history_forces=True)


def test_smoothed_unsafe_is_the_logistic_and_refuses_a_bad_width():
    """σ(0) = 1/2 at the threshold, → 1 beyond and → 0 short of it; NaN (unresolved) stays NaN."""
    assert float(smoothed_unsafe(0.0)) == 0.5
    assert float(smoothed_unsafe(1.0, 0.1)) == pytest.approx(1.0 / (1.0 + math.exp(-10.0)))
    assert float(smoothed_unsafe(-1.0, 0.1)) == pytest.approx(1.0 - 1.0 / (1.0 + math.exp(-10.0)))
    assert np.isnan(float(smoothed_unsafe(jnp.nan)))
    for bad in (0.0, -1.0, float("nan"), float("inf")):
        with pytest.raises(ValueError, match="width"):
            smoothed_unsafe(0.0, bad)
