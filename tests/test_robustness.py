"""Robustness: any aircraft, valid or not, gives a clear error or an honest status.

Hypothesis samples the reference aircraft's parameters inside and beyond their valid ranges
(300 examples in CI, 40 elsewhere: the profiles of conftest.py; derandomised so CI is
reproducible). Each must either fail validation with an
InputError before tracing, or simulate to a Status with finite indicators; never
another exception and never NaN under 'lifted off'.
"""

import copy

import jax.random as jr
import numpy as np
import pytest
from hypothesis import HealthCheck, event, given, settings
from hypothesis import strategies as st

from amphijax import simulate
from amphijax.aircraft import build_aircraft, read_aircraft_document
from amphijax.status import LABELS, Status
from amphijax.validation import InputError

_, REFERENCE = read_aircraft_document("ag600-class")
def RUN(ac, key):  # noqa: N802 - the jitted library call, shared with the other tests' programs
    return simulate(ac, key=key)

# (section, key, valid range, beyond range): most draws are valid designs, some are not
FIELDS = [
    ("mass", "mass_kg", (35e3, 70e3), (-1e4, 1.2e5)),
    ("mass", "cg_x_m", (0.0, 2.0), (-3.0, 3.0)),
    ("mass", "cg_z_m", (2.5, 4.5), (-0.5, 6.0)),
    ("mass", "pitch_inertia_kg_m2", (3e6, 1e7), (-1e6, 2e7)),
    ("hull", "step_x_m", (-1.0, 1.0), (-2.0, 2.0)),
    ("hull", "step_depth_m", (0.05, 0.4), (-0.1, 0.6)),
    ("hull", "afterbody_keel_angle_deg", (4.0, 10.0), (-2.0, 25.0)),
    ("hydrodynamics", "pitch_damping_cmqw", (-5.0, -0.2), (-10.0, 1.0)),
    ("hydrodynamics", "wave_resistance_factor", (0.5, 2.0), (-0.5, 4.0)),
    ("propulsion", "thrust_scale", (0.5, 1.5), (0.0, 2.5)),
    ("pilot", "pitch_gain", (0.5, 6.0), (-1.0, 20.0)),
    ("pilot", "rate_gain", (0.5, 6.0), (-1.0, 10.0)),
    ("pilot", "dvarv", (0.0, 0.05), (-0.05, 0.2)),
    ("run", "initial_speed_mps", (4.0, 12.0), (-2.0, 25.0)),
    ("run", "initial_pitch_deg", (1.0, 7.0), (-12.0, 22.0)),
]


@st.composite
def documents(draw):
    doc = copy.deepcopy(REFERENCE)
    for section, key, valid, beyond in FIELDS:
        choice = draw(st.integers(0, 19))
        if choice < 6:  # keep the reference value
            continue
        lo, hi = beyond if choice == 19 else valid
        doc[section][key] = draw(st.floats(lo, hi))
    if draw(st.integers(0, 9)) == 0:  # sometimes a deadrise distribution out of range
        shift = draw(st.floats(-25.0, 25.0))
        doc["hull"]["deadrise_deg"] = [d + shift for d in doc["hull"]["deadrise_deg"]]
    return doc


@pytest.mark.slow
@pytest.mark.filterwarnings("ignore::amphijax.validation.UnitsWarning")  # draws near 0 look like radians
@settings(deadline=None, derandomize=True, suppress_health_check=[HealthCheck.too_slow, HealthCheck.data_too_large])
@given(documents(), st.integers(0, 2**31 - 1))
def test_error_or_honest_status(doc, seed):
    try:
        ac = build_aircraft("sampled", doc)
    except InputError as err:
        assert "sampled:" in str(err) and ";" in str(err)  # names the field and the fix
        event("validation error")
        return
    r = RUN(ac, jr.key(seed))
    code = int(r.status)
    assert 0 <= code < len(LABELS)
    event(LABELS[code])
    if code == Status.LIFTED_OFF:
        for name in ("liftoff_time", "liftoff_distance", "liftoff_speed", "liftoff_pitch", "screen_time",
                     "screen_distance", "screen_speed"):
            value = float(getattr(r, name))
            assert np.isfinite(value), (name, value)
        assert 0.0 < float(r.liftoff_time) < ac.run.end_time
        assert float(r.liftoff_distance) > 0.0


@pytest.mark.slow
def test_same_seed_is_bit_identical():
    """Determinism: the same inputs and seed give bit-identical results, run after run."""
    doc = copy.deepcopy(REFERENCE)
    doc["pilot"]["dvarv"] = 0.02
    ac = build_aircraft("noisy", doc)
    a = RUN(ac, jr.key(7))
    b = RUN(ac, jr.key(7))
    c = RUN(ac, jr.key(8))
    assert float(a.liftoff_distance) == float(b.liftoff_distance)
    assert float(a.liftoff_distance) != float(c.liftoff_distance)


@pytest.mark.slow
@pytest.mark.parametrize("thrust_scale, expected", [(0.4, "no liftoff by the end time")])
def test_bad_design_status(thrust_scale, expected):
    doc = copy.deepcopy(REFERENCE)
    doc["propulsion"]["thrust_scale"] = thrust_scale
    r = RUN(build_aircraft("weak", doc), jr.key(0))
    assert Status(int(r.status)).label == expected
