"""The sea (amphijax.sea): spectra against MHKiT, the realisation's energy and periodogram, the
encounter frequency, calm-water identity, the takeoff's smoothness in Hs, and bad input."""

import importlib.util
import math
import pathlib

import jax

jax.config.update("jax_enable_x64", True)

import jax.numpy as jnp  # noqa: E402
import jax.random as jr  # noqa: E402
import numpy as np  # noqa: E402
import pytest  # noqa: E402

import amphijax  # noqa: E402
from amphijax import sea  # noqa: E402
from amphijax.aircraft import build_aircraft, load_aircraft, read_aircraft_document  # noqa: E402
from amphijax.validation import InputError  # noqa: E402


def _mhkit_resource():
    """MHKiT's wave.resource module alone (its package __init__ needs the [wave] extra's statsmodels)."""
    spec = importlib.util.find_spec("mhkit")
    path = pathlib.Path(spec.origin).parent / "wave" / "resource.py"
    s = importlib.util.spec_from_file_location("mhkit_wave_resource", path)
    module = importlib.util.module_from_spec(s)
    s.loader.exec_module(module)
    return module


@pytest.fixture(scope="module")
def mhkit():
    return _mhkit_resource()


@pytest.mark.parametrize("hs, tp, gamma", [(1.0, 5.0, 3.3), (2.5, 8.0, None), (0.5, 3.0, None), (1.0, 4.3, None),
                                           (2.0, 4.0, None), (3.0, 6.0, 1.0), (2.0, 7.0, 7.0)])
def test_spectra_agree_with_mhkit(mhkit, hs, tp, gamma):
    """JONSWAP (given γ, and the IEC default γ in each of its three ranges: Tp/√Hs of 5.06 (γ = 1),
    4.24 and 4.3 (between), 2.83 (γ = 5)) and Pierson-Moskowitz against MHKiT's IEC TS 62600-2
    implementation to 1e-6 relative."""
    f = np.linspace(0.02, 2.0, 500)
    ours = np.asarray(sea.jonswap(jnp.asarray(f), hs, tp, gamma))
    theirs = mhkit.jonswap_spectrum(f, tp, hs, gamma).values[:, 0]
    live = theirs > 1e-12 * theirs.max()
    np.testing.assert_allclose(ours[live], theirs[live], rtol=1e-6)
    pm = np.asarray(sea.pierson_moskowitz(jnp.asarray(f), hs, tp))
    np.testing.assert_allclose(pm[live], mhkit.pierson_moskowitz_spectrum(f, tp, hs).values[live, 0], rtol=1e-6)


def test_fully_developed_period_from_pierson_moskowitz_constants():
    """Tp/√Hs from α = 8.1e-3, β = 0.74 (module docstring) is 5.0 (5.0005)."""
    assert sea.PM_PERIOD_PER_ROOT_HS == pytest.approx(5.0, abs=0.01)
    hs, tp = sea.sea_state_waves(4, {4: 2.5})
    assert (hs, tp) == (2.5, pytest.approx(5.0 * math.sqrt(2.5), rel=1e-3))
    # that sea is the IEC's Pierson-Moskowitz: γ = 1 at Tp/√Hs = 5
    assert float(sea.default_gamma(hs, tp)) == pytest.approx(1.0, abs=0.01)


@pytest.mark.parametrize("gamma", [1.0, 3.3, 7.0])
def test_realised_significant_height(gamma):
    """4√m₀ of the realisation within 2 % of Hs (the band's truncation and JONSWAP's normalising
    factor; the equal-energy amplitudes do not depend on the key, the frequencies and phases do)."""
    for hs, tp in ((1.5, 6.0), (0.5, 3.0), (3.0, 9.0)):
        w = sea.realise(jr.PRNGKey(0), "jonswap", hs, tp, gamma)
        assert float(w.significant_height) == pytest.approx(hs, rel=0.02)
    a = sea.realise(jr.PRNGKey(0), "jonswap", 1.5, 6.0, gamma)
    b = sea.realise(jr.PRNGKey(1), "jonswap", 1.5, 6.0, gamma)
    assert not np.allclose(a.phase, b.phase) and not np.allclose(a.frequency, b.frequency)
    # every frequency inside the band, increasing bin by bin
    f = np.asarray(a.frequency) / (2 * np.pi) * 6.0
    assert f.min() >= sea.BAND[0] and f.max() <= sea.BAND[1] and np.all(np.diff(f) > 0)


def test_periodogram_matches_the_spectrum():
    """The periodogram of η at a fixed point, summed over ten bands that hold 90 % of the target's
    energy (its 5 %-95 % quantiles), within 10 % of the target in each band; Hs from the record
    within 2 %."""
    hs, tp, gamma = 2.0, 7.0, 3.3
    w = sea.realise(jr.PRNGKey(3), "jonswap", hs, tp, gamma, components=256)
    dt, n = 0.5, 2**17  # an 18-hour record: components 2e-4 Hz apart stay resolved (4e-3 Hz at 4.5 h beat by 10 %)
    t = np.arange(n) * dt
    eta = np.concatenate([np.asarray(jax.jit(lambda tt: w.elevation(0.0, tt))(jnp.asarray(t[i:i + 4096])))
                          for i in range(0, n, 4096)])
    spec = np.abs(np.fft.rfft(eta)) ** 2 * 2.0 * dt / n  # one-sided [m²/Hz]
    freq = np.fft.rfftfreq(n, dt)
    df = freq[1]
    fine = np.linspace(0.01, 2.0, 200001)
    target = np.asarray(sea.jonswap(jnp.asarray(fine), hs, tp, gamma))
    cum = np.cumsum(target) * (fine[1] - fine[0])
    edges = np.interp(np.linspace(0.05, 0.95, 11) * cum[-1], cum, fine)
    for lo, hi in zip(edges[:-1], edges[1:]):
        got = spec[(freq >= lo) & (freq < hi)].sum() * df
        want = np.trapezoid(target[(fine >= lo) & (fine < hi)], fine[(fine >= lo) & (fine < hi)])
        assert got == pytest.approx(want, rel=0.10), (lo, hi, got, want)
    assert 4.0 * np.std(eta) == pytest.approx(hs, rel=0.02)


@pytest.mark.parametrize("heading_deg", [180.0, 0.0, 90.0, 135.0])
def test_encounter_frequency(heading_deg):
    """A regular wave seen from a point running at U: η(x₀ + Ut, t) = a cos(θ₀ − ω_e t), ω_e = ω − kU cos χ."""
    u, x0, tp, h = 20.0, 3.0, 6.0, 1.2
    w = sea.realise(jr.PRNGKey(0), "regular", h, tp, heading=math.radians(heading_deg))
    t = jnp.linspace(0.0, 30.0, 3001)
    seen = w.elevation(x0 + u * t, t)
    # not the same expression: the peak of the record's spectrum, and the closed form
    omega, k, chi = 2 * np.pi / tp, (2 * np.pi / tp) ** 2 / 9.80665, math.radians(heading_deg)
    we = omega - k * u * np.cos(chi)
    expected = 0.5 * h * np.cos(float(w.phase[0]) + k * x0 * np.cos(chi) - we * np.asarray(t))
    np.testing.assert_allclose(np.asarray(seen), expected, atol=1e-9)
    # the zero crossings of the seen record give |ω_e|
    s = np.asarray(seen)
    crossings = np.flatnonzero(np.sign(s[1:]) != np.sign(s[:-1]))
    if abs(we) > 0.5:
        period = 2 * (float(t[crossings[-1]]) - float(t[crossings[0]])) / (len(crossings) - 1)
        assert 2 * np.pi / period == pytest.approx(abs(we), rel=0.01)


def test_surface_kinematics_are_the_derivatives_of_the_elevation():
    """The slope is ∂η/∂x and the vertical velocity ∂η/∂t (JAX derivatives of the elevation); of a
    regular wave the horizontal orbital velocity along its travel is ω η (deep-water Airy: the
    water under a crest moves with the wave), so along the run ω η cos χ."""
    for heading in (0.0, math.pi, 2.0):
        reg = sea.realise(jr.PRNGKey(2), "regular", 1.0, 6.0, heading=heading)
        for x, t in ((0.0, 0.0), (5.0, 1.3), (-20.0, 7.7)):
            q = reg.surface(x, t)
            expect = 2 * np.pi / 6.0 * float(q.elevation) * math.cos(heading)
            assert float(q.horizontal_velocity) == pytest.approx(expect, rel=1e-12, abs=1e-14)
    w = sea.realise(jr.PRNGKey(5), "jonswap", 1.0, 5.0, None, heading=math.radians(150.0), components=32)
    x, t = 7.0, 3.3
    p = w.surface(x, t)
    assert float(p.slope) == pytest.approx(float(jax.grad(w.elevation, 0)(x, t)), rel=1e-12)
    assert float(p.vertical_velocity) == pytest.approx(float(jax.grad(w.elevation, 1)(x, t)), rel=1e-12)
    # u cos χ: Σ a ω cos θ cos χ
    th = w.phases(x, t)
    expect = float(jnp.sum(w.amplitude * w.frequency * jnp.cos(th)) * jnp.cos(w.heading))
    assert float(p.horizontal_velocity) == pytest.approx(expect, rel=1e-12)
    # the hull's window attenuates each component by exp(-(k_x σ)²/2)
    q = w.surface(x, t, smoothing=1.0)
    ka = w.amplitude * jnp.exp(-0.5 * (w.wavenumber * jnp.cos(w.heading)) ** 2)
    assert float(q.elevation) == pytest.approx(float(jnp.cos(th) @ ka), rel=1e-12)


def test_hull_water_stations_and_interpolation():
    """The sea along the hull: its stations' recurrence equals direct evaluation, the stations lie
    at the hull's horizontal offsets, the interpolation is linear between them and held beyond,
    the step's surface is exact (the same window)."""
    w = sea.realise(jr.PRNGKey(4), "jonswap", 1.0, 5.0, None, heading=math.radians(160.0))
    surf = sea.WaterSurface(waves=w, t=jnp.asarray(12.3), distance=jnp.asarray(250.0))
    stern, bow, step_x, zk, xcg, zcg, pitch = -22.9, 14.0, 0.0, 0.3, 0.9, 3.4, math.radians(6.0)
    hw = sea.hull_water(surf, stern, bow, step_x, zk, xcg, zcg, pitch)
    xs = stern + (bow - stern) * np.linspace(0, 1, sea.HULL_STATIONS)
    dx = (xs - xcg) * math.cos(pitch) - (zk - zcg) * math.sin(pitch)
    sigma = sea.STATION_SMOOTHING * (bow - stern) / (sea.HULL_STATIONS - 1)
    direct = surf.at(jnp.asarray(dx), smoothing=sigma)
    np.testing.assert_allclose(hw.elevation, direct.elevation, atol=1e-12)
    np.testing.assert_allclose(hw.slope_values, direct.slope, atol=1e-12)
    mid = 0.3 * dx[2] + 0.7 * dx[3]
    between = 0.3 * float(hw.elevation[2]) + 0.7 * float(hw.elevation[3])
    assert float(hw.height(mid)) == pytest.approx(between, rel=1e-12)
    assert float(hw.height(dx[0] - 10.0)) == pytest.approx(float(hw.elevation[0]), rel=1e-12)
    assert float(hw.height(dx[-1] + 10.0)) == pytest.approx(float(hw.elevation[-1]), rel=1e-12)
    step_dx = (step_x - xcg) * math.cos(pitch) - (zk - zcg) * math.sin(pitch)
    step = surf.at(jnp.asarray(step_dx), smoothing=sigma)
    assert float(hw.step.elevation) == pytest.approx(float(step.elevation), rel=1e-12)


def test_froude_krylov_pushes_aft_on_a_surface_rising_forward(reference):
    """On a plane sea surface rising forward (slope s) the sections' Froude-Krylov force is
    −ρg V s (V the immersed volume): aft, s times the buoyancy."""
    from amphijax.hull import hull_points, hydrostatics
    ac = reference
    p = hull_points(ac.hull)
    s = 0.05
    zero = sea.SurfacePoint(elevation=jnp.asarray(0.0), slope=jnp.asarray(s), vertical_velocity=jnp.asarray(0.0),
                            horizontal_velocity=jnp.asarray(0.0))
    dx = jnp.linspace(-25.0, 15.0, sea.HULL_STATIONS)
    plane = sea.HullWater(first=dx[0], spacing=dx[1] - dx[0], elevation=s * dx, slope_values=jnp.full_like(dx, s),
                          step=zero)
    hs = hydrostatics(ac.hull, ac.mass.cg_x, ac.mass.cg_z, 1.0, 0.02, points=p, water=plane)
    assert float(hs.buoyancy) > 1e5
    assert float(hs.froude_krylov) == pytest.approx(-s * float(hs.buoyancy), rel=1e-12)


def test_a_skip_below_flying_speed_is_not_a_liftoff(reference):
    """In a sea the liftoff event needs the wing to carry the weight: a hull 3 m clear of the
    water at 10 m/s has a positive clearance but a negative event (the calm rule's is positive)."""
    from amphijax.pilot import sample_cue_noise
    from amphijax.solve import _liftoff, initial_state, rest_wave_table
    from amphijax.state import pack
    import equinox as eqx
    ac = sea.with_sea(reference, "jonswap", 0.5, 4.0)
    waves = sea.realise(sea.sea_key(None), "jonswap", 0.5, 4.0)
    state, args = initial_state(ac, rest_wave_table(ac), sample_cue_noise(None, ac.pilot, 90.0), waves)
    up = eqx.tree_at(lambda s: (s.body.altitude, s.body.forward_speed), state,
                     (state.body.altitude + 3.0, jnp.asarray(10.0)))
    calm_args = eqx.tree_at(lambda a: a.waves, args, None, is_leaf=lambda x: x is None)
    assert float(_liftoff(0.0, pack(up), calm_args)) > 1.0
    assert float(_liftoff(0.0, pack(up), args)) < -0.5  # (L + T sin φ)/W − 1 at 10 m/s


@pytest.fixture(scope="module")
def reference():
    return load_aircraft("ag600-class")


def test_calm_sea_is_the_calm_takeoff(reference):
    """``wave_spectrum = "none"`` is the calm code itself; a JONSWAP sea of Hs = 0 loads the hull
    as calm water to round-off (every load within 1e-12 relative at rest, hump and planing states:
    the sea's code computes the same numbers in another order, measured 4e-14) and gives the calm
    takeoff to the solver's tolerance: the adaptive steps of the two compiled programs can decide
    differently in the last bits (on an AVX-512 machine the liftoff distance differed by 2.6e-10
    relative; 1e-12 elsewhere), so the bar is 1e-8, far below the 1e-3 a sea of 0.1 m moves it."""
    import equinox as eqx
    from amphijax.dynamics import forces
    from amphijax.pilot import sample_cue_noise
    from amphijax.solve import initial_state, rest_wave_table
    ac = reference
    flat_ac = sea.with_sea(ac, "jonswap", 0.0, 6.0)
    waves = sea.realise(sea.sea_key(None), "jonswap", 0.0, 6.0)
    state, args = initial_state(flat_ac, rest_wave_table(ac), sample_cue_noise(None, ac.pilot, 90.0), waves)
    calm_args = eqx.tree_at(lambda a: a.waves, args, None, is_leaf=lambda x: x is None)
    load = jax.jit(forces)
    for t, speed, rise, pitch in ((0.0, None, 0.0, None), (10.0, 20.0, 0.5, 0.1), (25.0, 45.0, 1.2, 0.07)):
        s = state if speed is None else eqx.tree_at(
            lambda s: (s.body.forward_speed, s.body.altitude, s.body.pitch), state,
            (jnp.asarray(speed), state.body.altitude + rise, jnp.asarray(pitch)))
        for a, b in zip(jax.tree.leaves(load(t, s, args)), jax.tree.leaves(load(t, s, calm_args))):
            np.testing.assert_allclose(np.asarray(a), np.asarray(b), rtol=1e-12, atol=1e-9)
    calm = amphijax.simulate(ac)
    flat = amphijax.simulate(flat_ac)
    assert int(flat.status) == int(calm.status) == amphijax.Status.LIFTED_OFF
    for name in ("liftoff_distance", "liftoff_time", "screen_distance", "liftoff_pitch"):
        assert float(getattr(flat, name)) == pytest.approx(float(getattr(calm, name)), rel=1e-8)


def test_a_crest_over_a_low_bow_deck_ends_the_run_bow_immersed(reference):
    """The bow's deck edge ([hull] bow_deck_z_m) under the local surface ends the water run as
    'bow immersed': a JONSWAP sea of Hs 2 m, Tp 7 s (the sea of key 0, the calm test's program)
    over a deck 0.05 m above the bow's keel at 4.8 s; the file's deck at 4.0 m stays clear in the
    same sea (the run ends porpoising at 21.7 s; measured 2026-12-22). On calm water the deck is
    at least 3.4 m clear (tested through the calm takeoff's status)."""
    import dataclasses
    low = dataclasses.replace(reference, hull=dataclasses.replace(reference.hull, bow_deck_z=jnp.asarray(2.55)))
    r = amphijax.simulate(sea.with_sea(low, "jonswap", 2.0, 7.0))
    assert int(r.status) == amphijax.Status.BOW_IMMERSED
    assert 3.0 < float(r.water_end_time) < 7.0 and np.isnan(float(r.liftoff_distance))
    file_deck = amphijax.simulate(sea.with_sea(reference, "jonswap", 2.0, 7.0))
    assert int(file_deck.status) != amphijax.Status.BOW_IMMERSED
    assert float(file_deck.water_end_time) > float(r.water_end_time)


@pytest.mark.slow
def test_small_sea_moves_the_takeoff_smoothly(reference):
    """In a 6 s swell of Hs 0.1-0.3 m the reference still lifts off; the liftoff distance moves by
    less than 5 % and the derivative with respect to Hs (forward mode, two fixed keys) matches
    central differences of the mean to 1e-4 relative."""
    ac = reference
    keys = [jr.PRNGKey(1), jr.PRNGKey(2)]
    calm = float(amphijax.simulate(ac).liftoff_distance)
    acc = amphijax.Accuracy(rtol=1e-9, atol=1e-11, max_steps=16384)

    def mean_distance(hs):
        def one(key):
            return amphijax.simulate(sea.with_sea(ac, "jonswap", hs, 6.0), key=key, accuracy=acc).liftoff_distance
        return jnp.mean(jax.vmap(one)(jnp.stack(keys)))

    hs, h = 0.2, 1e-3
    # one compiled program for the derivative and the differences (the primal of the same jvp at
    # hs ± h): a second program for the differences alone cost 50 s of compile
    value_and_tangent = jax.jit(lambda x: jax.jvp(mean_distance, (x,), (jnp.ones_like(x),)))
    value, grad = value_and_tangent(jnp.asarray(hs))
    assert np.isfinite(float(value)) and abs(float(value) / calm - 1.0) < 0.05
    fd = (float(value_and_tangent(jnp.asarray(hs + h))[0]) - float(value_and_tangent(jnp.asarray(hs - h))[0])) / (2 * h)
    assert float(grad) == pytest.approx(fd, rel=1e-4, abs=1e-4 * calm)


def _document(**run):
    source, doc = read_aircraft_document("ag600-class")
    doc["run"].update(run)
    return source, doc


@pytest.mark.parametrize("run, field", [
    ({"wave_spectrum": "jonswap", "wave_height_m": 1.0}, "wave_period_s"),
    ({"wave_height_m": 1.0}, "wave_height_m"),
    ({"wave_spectrum": "regular", "wave_height_m": 1.0, "wave_period_s": 5.0, "wave_gamma": 3.3}, "wave_gamma"),
    ({"wave_spectrum": "jonswapp", "wave_period_s": 5.0}, "wave_spectrum"),
    ({"wave_spectrum": "jonswap", "wave_height_m": -1.0, "wave_period_s": 5.0}, "wave_height_m"),
])
def test_bad_sea_in_the_file_is_one_line_naming_the_field(run, field):
    with pytest.raises(InputError) as e:
        build_aircraft(*_document(**run))
    assert field in str(e.value) and "\n" not in str(e.value)


def test_a_sea_in_the_file_round_trips(tmp_path):
    from amphijax.aircraft import save_aircraft
    ac = build_aircraft(*_document(wave_spectrum="jonswap", wave_height_m=1.25, wave_period_s=5.6,
                                   wave_gamma=2.0, wave_heading_deg=150.0))
    assert ac.run.wave_spectrum == "jonswap" and float(ac.run.wave_heading) == pytest.approx(math.radians(150.0))
    save_aircraft(ac, tmp_path / "a.toml")
    back = load_aircraft(tmp_path / "a.toml")
    assert back.run.wave_spectrum == "jonswap"
    for name in ("wave_height", "wave_period", "wave_gamma", "wave_heading"):
        assert float(getattr(back.run, name)) == pytest.approx(float(getattr(ac.run, name)), rel=1e-12)


def test_with_sea_refuses_bad_arguments(reference):
    for kwargs, word in [(dict(spectrum="jonswap", hs=1.0), "tp"), (dict(spectrum="none", hs=1.0), "hs"),
                         (dict(spectrum="jonswap", hs=1.0, tp=0.0), "tp"),
                         (dict(spectrum="jonswap", hs=1.0, tp=5.0, gamma=0.0), "gamma"),
                         (dict(spectrum="regular", hs=1.0, tp=5.0, gamma=3.0), "gamma"),
                         (dict(spectrum="choppy", hs=1.0, tp=5.0), "spectrum")]:
        with pytest.raises(ValueError, match=word):
            sea.with_sea(reference, **kwargs)
