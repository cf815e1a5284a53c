"""Batched takeoffs (amphijax.sweep) and the Monte-Carlo command (amphijax.montecarlo).

Runs with the two forced CPU devices of conftest.py, in float64. The bit-identity test is the
issue's acceptance case: N = 128 noisy takeoffs as one batch, in 2 chunks and on 2 devices.
"""

import argparse
import json

import jax
import numpy as np
import pytest

import amphijax
from amphijax.design import DesignView
from amphijax.cli.montecarlo import add_parser, cmd_montecarlo
from amphijax.montecarlo import (GRADIENT_ACCURACY, SEA_STATES, distance_gradients, run_montecarlo, sea_state_dvarv,
                                 statistics, with_dvarv)
from amphijax.status import Status
from amphijax.sweep import SWEEP_ACCURACY, Stacked, sample_keys, stack, sweep

pytestmark = pytest.mark.slow  # takeoffs in batches: left out of `make check`

LIFTED_OFF, NO_LIFTOFF, NO_SCREEN, PORPOISING = (Status.LIFTED_OFF, Status.NO_LIFTOFF, Status.NO_SCREEN,
                                                 Status.PORPOISING)

DVARV = 0.05


@pytest.fixture(scope="module")
def aircraft():
    return amphijax.load_aircraft("ag600-class")


@pytest.fixture(scope="module")
def noisy(aircraft):
    return with_dvarv(aircraft, DVARV)


def _same(a, b):
    """Names of the result arrays that differ in any bit (NaN equal to NaN)."""
    return [k for k, v in a.arrays().items() if not np.array_equal(v, b.arrays()[k], equal_nan=True)]


def test_two_devices_are_forced():
    assert len(jax.devices()) == 2, "conftest.py must force two CPU devices"


def test_montecarlo_bit_identical_batch_chunks_devices(noisy):
    """N = 128 noisy takeoffs: one batch on one device, 2 chunks of 64 on one device, and one batch
    over 2 devices give the same bits for every indicator and status (float64). (A plain
    ``jax.vmap`` over the batch does not: its event root find and XLA's fusion see the batch.)"""
    n = 128
    keys = sample_keys(0, n)
    one = jax.devices()[:1]
    whole = sweep(noisy, keys=keys, chunk_size=n, devices=one)
    chunked = sweep(noisy, keys=keys, chunk_size=n // 2, devices=one)
    two = sweep(noisy, keys=keys, chunk_size=n)
    assert whole.info["chunks"] == 1 and chunked.info["chunks"] == 2
    assert whole.info["devices"] == 1 and two.info["devices"] == 2
    assert whole.liftoff_distance.dtype == np.float64
    assert _same(whole, chunked) == []
    assert _same(whole, two) == []
    # and so are the Monte-Carlo statistics built from them
    assert statistics(whole) == statistics(two)
    # the samples are real noisy takeoffs: nearly all lift off, with a spread from the noise
    ok = whole.ok
    assert ok.mean() > 0.9
    d = whole.liftoff_distance[ok]
    assert 500 < d.mean() < 1000 and d.std() > 1.0
    # a sample depends on its key only: the first 64 alone are the same bits
    first = sweep(noisy, keys=keys[:64], devices=one)
    assert _same(first, whole[:64]) == []


def test_sample_keys_independent_of_batching():
    a = jax.random.key_data(sample_keys(7, 10))
    b = jax.random.key_data(sample_keys(7, 4, start=6))
    np.testing.assert_array_equal(np.asarray(a)[6:], np.asarray(b))
    assert not np.array_equal(np.asarray(a[0]), np.asarray(a[1]))


def test_failures_never_spoil_the_batch(aircraft):
    """A batch mixing two no-liftoff designs (too little thrust; the CG 2.6 m ahead of the wing's
    quarter chord, whose lift then holds the nose down: 1.6 m ahead used to reach 'no screen'
    before the wing's moment moved with the CG, and lifts off since the dry-chine law; 2.3 m
    ahead is the first of 1.6, 1.9, 2.1, 2.3, 2.6, 3.1 that does not) and a porpoising one with
    good ones: each gets its own status, and the good ones are what they are without the
    failures (to 1e-9: a block's companions may move the event root find's last bits, see
    amphijax.sweep)."""
    names = ["propulsion.thrust_scale", "pilot.pitch_gain", "mass.cg_x_m"]
    v0 = np.asarray(DesignView(names).values(aircraft))
    good = np.array([v0, v0 * [1.0, 1.1, 1.0], v0 + [0.0, 0.0, 0.1]])
    bad = np.array([[0.3, v0[1], v0[2]], [v0[0], 30.0, v0[2]], [v0[0], v0[1], 3.5]])
    mixed = np.array([good[0], bad[0], good[1], bad[1], bad[2], good[2]])
    one = jax.devices()[:1]  # one device: one compiled program (each device compiles its own)
    r = sweep(aircraft, design=names, values=mixed, lanes=4, devices=one)
    assert [Status(s) for s in r.status] == [LIFTED_OFF, NO_LIFTOFF, LIFTED_OFF, PORPOISING, NO_LIFTOFF, LIFTED_OFF]
    alone = sweep(aircraft, design=names, values=good, lanes=4, devices=one)
    assert (alone.status == LIFTED_OFF).all()
    good_r = r[np.array([0, 2, 5])]
    assert (good_r.status == alone.status).all()
    for k in ("liftoff_distance", "liftoff_time", "screen_distance", "screen_time"):
        np.testing.assert_allclose(getattr(good_r, k), getattr(alone, k), rtol=1e-9)
    f = r.fractions()
    assert f["lifted off"] == pytest.approx(0.5) and sum(f.values()) == pytest.approx(1.0)
    # the batch-of-aircraft mode: the same designs as a stack of aircraft
    view = DesignView(names)
    s = stack([view.apply(aircraft, jax.numpy.asarray(v)) for v in mixed])
    assert isinstance(s, Stacked) and s.size == 6
    by_stack = sweep(s, lanes=4, devices=one)
    assert (by_stack.status == r.status).all()
    np.testing.assert_allclose(by_stack.liftoff_distance, r.liftoff_distance, rtol=1e-9)


def test_mesh_placement_agrees(noisy):
    """The SPMD NamedSharding path (one program over the 2-device Auto mesh) runs and agrees with
    the per-device path to well inside the solver tolerance."""
    keys = sample_keys(3, 16)
    a = sweep(noisy, keys=keys, lanes=4, devices=jax.devices()[:1])
    m = sweep(noisy, keys=keys, lanes=4, placement="mesh")
    assert m.info["placement"] == "mesh" and m.info["devices"] == 2
    assert (a.status == m.status).all()
    np.testing.assert_allclose(m.liftoff_distance, a.liftoff_distance, rtol=1e-6)


def test_sweep_rejects_bad_input(aircraft):
    with pytest.raises(ValueError, match="nothing to sweep"):
        sweep(aircraft)
    with pytest.raises(ValueError, match="batch lengths differ"):
        sweep(aircraft, keys=sample_keys(0, 3), design=["mass.cg_x_m"], values=np.zeros((4, 1)))
    with pytest.raises(ValueError, match="shape"):
        sweep(aircraft, design=["mass.cg_x_m", "mass.cg_z_m"], values=np.zeros((4, 1)))
    with pytest.raises(TypeError, match="PRNG key"):
        sweep(aircraft, keys=np.zeros((3, 2), np.uint32))
    with pytest.raises(ValueError, match="placement"):
        sweep(aircraft, keys=sample_keys(0, 2), placement="pmap")


def test_mean_distance_gradient_matches_finite_differences(noisy):
    """CRN gradient of the mean liftoff distance over 2 noisy samples against a fourth-order
    central difference of the mean with the same keys (step 1e-3 of the value): 1e-4 relative."""
    names = ("mass.cg_x_m", "pilot.pitch_gain")
    m = 2
    keys = sample_keys(0, m)
    d, st, g, view, v0, _ = distance_gradients(noisy, keys, names, lanes=4)
    assert (st == LIFTED_OFF).all()
    grad = g.mean(axis=0)
    k = len(names)
    h = 1e-3 * np.maximum(np.abs(v0), 1.0)
    vals, idx = [], []
    for j in range(k):
        for s in (2, 1, -1, -2):
            vals.append(np.broadcast_to(v0 + s * h[j] * np.eye(k)[j], (m, k)))
            idx.append(np.arange(m))
    # the shifted designs through the same compiled program (its distance output)
    fd_d, fd_st, *_ = distance_gradients(noisy, keys[np.concatenate(idx)], view, values=np.concatenate(vals),
                                         lanes=4, devices=jax.devices()[:1])
    assert (fd_st == LIFTED_OFF).all()
    means = fd_d.reshape(k, 4, m).mean(axis=2)
    fd = (-means[:, 0] + 8 * means[:, 1] - 8 * means[:, 2] + means[:, 3]) / (12 * h)
    rel = np.abs(grad - fd) / np.abs(fd)
    assert np.all(np.isfinite(grad))
    assert np.max(rel) < 1e-4, f"AD {grad} vs FD {fd}: rel err {rel}"
    # the value is the same function: the forward solve at the same accuracy gives it
    centre = [float(amphijax.simulate(noisy, key=key, accuracy=GRADIENT_ACCURACY).liftoff_distance) for key in keys]
    np.testing.assert_allclose(d, centre, rtol=1e-9)


def test_sea_state_table():
    assert sea_state_dvarv(0) == 0.0 and sea_state_dvarv(4) == DVARV
    values = [SEA_STATES[c][3] for c in sorted(SEA_STATES)]
    assert values == sorted(values)
    for code, (_, lo, hi, dvarv) in SEA_STATES.items():
        assert lo <= hi and dvarv == pytest.approx(0.02 * hi)
    with pytest.raises(ValueError, match="0-6"):
        sea_state_dvarv(7)


def _parser():
    p = argparse.ArgumentParser(prog="amphijax")
    sub = p.add_subparsers(dest="command", required=True)
    add_parser(sub)
    return p


@pytest.mark.parametrize("argv", [
    ["montecarlo", "--dvarv", "0.05"],  # no --samples
    ["montecarlo", "--samples", "0", "--dvarv", "0.05"],
    ["montecarlo", "--samples", "ten", "--dvarv", "0.05"],
    ["montecarlo", "--samples", "8", "--dvarv", "-0.1"],
    ["montecarlo", "--samples", "8", "--dvarv", "nan"],
    ["montecarlo", "--samples", "8", "--sea-state", "7"],
    ["montecarlo", "--samples", "8", "--sea-state", "3.5"],
    ["montecarlo", "--samples", "8", "--dvarv", "0.05", "--seed", "-1"],
    ["montecarlo", "--samples", "8", "--dvarv", "0.05", "--rtol", "0.5"],
])
def test_cli_bad_options_exit_2(argv, capsys):
    with pytest.raises(SystemExit) as e:
        _parser().parse_args(argv)
    assert e.value.code == 2
    err = capsys.readouterr().err.strip().splitlines()[-1]
    assert err.startswith("amphijax montecarlo: error:")


def test_cli_bad_values_after_parsing_exit_2(capsys):
    # (an --out that cannot be written is refused by the parser: tests/test_cli_outputs.py)
    for extra, msg in ((["--dvarv", "0.05", "--design", "mass.cg_x_m,wingspan"], "unknown design parameter"),
                       (["--dvarv", "0.05", "--coordinator", "localhost"], "go together"),
                       ([], "--dvarv, --sea-state or --hs"),  # no noise and no sea given
                       (["--dvarv", "0.05", "--sea-state", "3"], "--sea-state sets the cue noise"),
                       (["--sea-state", "3", "--hs", "1"], "give one"),
                       (["--dvarv", "0.05", "--tp", "5"], "need --hs"),
                       (["--hs", "1", "--spectrum", "regular", "--gamma", "3"], "JONSWAP")):
        args = _parser().parse_args(["montecarlo", "--samples", "4"] + extra)
        assert cmd_montecarlo(args) == 2
        lines = capsys.readouterr().err.strip().splitlines()
        assert len(lines) == 1 and lines[0].startswith("error:") and msg in lines[0]


def test_cli_montecarlo_json_and_files(tmp_path, capsys):
    out = tmp_path / "mc"
    args = _parser().parse_args(["montecarlo", "--samples", "12", "--dvarv", str(DVARV), "--seed", "3", "--json",
                                 "--out", str(out), "--gradient-samples", "4",
                                 "--design", "mass.cg_x_m,pilot.pitch_gain", "--unsafe-gradient"])
    assert cmd_montecarlo(args) == 0
    s = json.loads(capsys.readouterr().out.strip().splitlines()[-1])
    assert s["samples"] == 12 and s["dvarv"] == DVARV and s["sea"] is None
    assert sum(s["status_fractions"].values()) == pytest.approx(1.0)
    for name in ("liftoff_distance_m", "liftoff_time_s", "screen_distance_m", "liftoff_pitch_deg"):
        st = s["indicators"][name]
        assert st["p5"] <= st["p50"] <= st["p95"] and st["std"] > 0
    g = s["gradient"]["parameters"]
    assert set(g) == {"mass.cg_x_m", "pilot.pitch_gain"} and all(np.isfinite(v["gradient"]) for v in g.values())
    # the smoothed probability of an unsafe takeoff (amphijax.margins) over the same 4 samples: on
    # calm water with this pilot all lift off, so no margin is positive and σ(g/w) is small
    u = s["unsafe_gradient"]
    assert u["samples"] == u["used"] == 4 and u["width"] == 0.1 and set(u["parameters"]) == set(g)
    assert s["gradient"]["status_fractions"]["lifted off"] == 1.0 and u["positive_margin_share"] == 0.0
    assert 0.0 < u["smoothed_probability"] < 0.5
    assert all(np.isfinite(v["gradient"]) and np.isfinite(v["standard_error"]) for v in u["parameters"].values())
    assert u["margin_solve_status_fractions"]["lifted off"] == 1.0 and u["dropped_non_finite_gradient"] == 0
    per_sample = np.loadtxt(out / "unsafe.csv", delimiter=",", skiprows=1)
    assert per_sample.shape == (4, 9) and (per_sample[:, 2] < 0).all()  # sample, status, g, 3 parts, σ, 2 gradients
    assert per_sample[:, 7].mean() == pytest.approx(u["parameters"]["mass.cg_x_m"]["gradient"], rel=1e-12)
    assert (out / "montecarlo.png").stat().st_size > 10_000
    saved = json.loads((out / "montecarlo.json").read_text())
    assert saved["indicators"] == s["indicators"]
    csv = np.loadtxt(out / "samples.csv", delimiter=",", skiprows=1)
    assert csv.shape == (12, 10)
    # the printed statistics are those of the samples written, and of a direct run
    ok = csv[:, 1] == 0
    assert s["indicators"]["liftoff_distance_m"]["mean"] == pytest.approx(csv[ok, 3].mean(), rel=1e-15)
    direct = run_montecarlo(amphijax.load_aircraft("ag600-class"), 12, DVARV, seed=3, gradient_samples=0)
    assert direct.summary["indicators"] == s["indicators"]
    assert SWEEP_ACCURACY.rtol == s["solver"]["rtol"]


def test_sweep_options_agree_with_the_default_solve(aircraft):
    """SWEEP_ACCURACY (water run in constant steps at the cue-noise knots, climb at rtol 1e-3)
    against simulate's float64 default on the same noisy and noise-free takeoffs: the liftoff
    and screen distances within 2e-3 relative (measured on 128 noisy samples: median 2.6e-4; the
    calm reference after the loads-at-points re-calibration: 1.7e-3)."""
    noisy = with_dvarv(aircraft, DVARV)
    keys = sample_keys(3, 4)
    fast = sweep(noisy, keys=keys, lanes=4)
    tight = [amphijax.simulate(noisy, key=k) for k in keys]  # the library default, one at a time
    assert (fast.status == LIFTED_OFF).all() and all(int(r.status) == LIFTED_OFF for r in tight)
    assert fast.num_steps.min() >= 0.9 * aircraft.pilot.cue_noise_rate * min(float(r.liftoff_time) for r in tight)
    for k in ("liftoff_distance", "screen_distance"):
        np.testing.assert_allclose(getattr(fast, k), [float(getattr(r, k)) for r in tight], rtol=2e-3)
    calm = amphijax.simulate(aircraft, accuracy=SWEEP_ACCURACY)
    ref = amphijax.simulate(aircraft)
    assert int(calm.status) == LIFTED_OFF
    np.testing.assert_allclose(float(calm.liftoff_distance), float(ref.liftoff_distance), rtol=2e-3)


FLOAT32_SCRIPT = """
import json, jax
jax.config.update("jax_enable_x64", False)
import numpy as np
import amphijax
from amphijax.sweep import sample_keys, sweep
ac = amphijax.load_aircraft("ag600-class")
# one compiled program: four takeoffs without cue noise (dvarv 0), four with dvarv 0.05
vals = np.array([[0.0]] * 4 + [[0.05]] * 4, dtype=np.float32)
r = sweep(ac, keys=sample_keys(0, 8), design=["pilot.dvarv"], values=vals, lanes=8)
print(json.dumps({"dtype": str(r.liftoff_distance.dtype), "status": r.status.tolist(),
                  "distance": r.liftoff_distance.tolist()}))
"""


def test_float32_takeoffs_lift_off(aircraft):
    """In float32 the event root find converges (its tolerance follows the dtype), so a takeoff
    is reported lifted off, not 'no liftoff', and lands within 1e-3 of float64 (regression: a
    1e-10 root-find tolerance made every float32 takeoff end on the root finder's step limit)."""
    import subprocess
    import sys

    out = subprocess.run([sys.executable, "-c", FLOAT32_SCRIPT], capture_output=True, text=True, timeout=600,
                         env={**__import__("os").environ, "JAX_ENABLE_X64": "0"})
    assert out.returncode == 0, out.stderr[-2000:]
    res = json.loads(out.stdout.strip().splitlines()[-1])
    assert res["dtype"] == "float32"
    assert res["status"] == [LIFTED_OFF] * 8
    ref = float(amphijax.simulate(aircraft).liftoff_distance)
    for d in res["distance"][:4]:  # no cue noise: the calm takeoff
        assert d == pytest.approx(ref, rel=1e-3)


def test_fewer_sections_are_close(aircraft):
    """The hull's quadrature_points: 32 sections per body move the liftoff distance by < 1e-3."""
    import dataclasses

    import equinox as eqx

    ref = amphijax.simulate(aircraft)
    few = amphijax.simulate(eqx.tree_at(lambda a: a.hull, aircraft,
                                        dataclasses.replace(aircraft.hull, quadrature_points=32)))
    assert int(few.status) == LIFTED_OFF
    rel = abs(float(few.liftoff_distance) / float(ref.liftoff_distance) - 1)
    assert 0 < rel < 1e-3


def test_skimming_exits_are_refined(aircraft):
    """A tight pilot (K_θ × 1.8) under light noise: the step keel skims the surface before
    liftoff and its height touches zero almost tangentially. Samples 10 and 34 of seed 3 made
    Newton's root find fail (reported 'step limit reached'); with Levenberg-Marquardt both lift off
    and the refined liftoff lies on the crossing (raw step height below 1e-8 m)."""
    import equinox as eqx

    from amphijax.hull import raw_step_height

    tight = with_dvarv(eqx.tree_at(lambda a: a.pilot.pitch_gain, aircraft, aircraft.pilot.pitch_gain * 1.8), 0.025)
    keys = sample_keys(3, 48)[np.array([10, 34])]
    for k in keys:
        r = amphijax.simulate(tight, key=k, accuracy=SWEEP_ACCURACY)
        assert int(r.status) == LIFTED_OFF, r.status_text
        b, m = r.liftoff_state.body, tight.mass
        assert abs(float(raw_step_height(tight.hull, m.cg_x, m.cg_z, b.altitude, b.pitch))) < 1e-8


def test_cli_montecarlo_in_a_sea(capsys):
    """`--hs --tp`: each sample in its own realisation of the sea, the cue noise 0.02 per metre of
    Hs, the sea in the JSON; `--sea-state` gives the band's upper height and Tp = 5.0 √Hs."""
    args = _parser().parse_args(["montecarlo", "--samples", "4", "--hs", "0.3", "--tp", "6", "--seed", "1",
                                 "--gradient-samples", "0", "--json"])
    assert cmd_montecarlo(args) in (0, 1)
    s = json.loads(capsys.readouterr().out.strip().splitlines()[-1])
    assert s["dvarv"] == pytest.approx(0.006) and s["sea"]["hs_m"] == pytest.approx(0.3)
    assert s["sea"]["tp_s"] == pytest.approx(6.0) and s["sea"]["spectrum"] == "jonswap"
    assert s["solver"]["rtol"] == pytest.approx(1e-4)  # amphijax.sweep.SEA_SWEEP_ACCURACY
    assert sum(s["status_fractions"].values()) == pytest.approx(1.0)
    # in a sea the peak normal load factors come too, every run counted: the waves load the hull
    # beyond its weight at some point of each run, and the seat 10 m ahead of the CG feels more
    peaks = s["peak_normal_load_factor"]
    assert peaks["cg"]["n"] == 4 and peaks["seat"]["n"] == 4
    assert 1.0 < peaks["cg"]["mean"] <= peaks["cg"]["max"] < 10.0
    assert peaks["seat"]["max"] > peaks["cg"]["max"]
    from amphijax.cli._common import sea_from_args
    ac = amphijax.load_aircraft("ag600-class")
    sea_args = _parser().parse_args(["montecarlo", "--samples", "4", "--sea-state", "3"])
    with_sea, err = sea_from_args(ac, sea_args)
    assert err is None and float(with_sea.run.wave_height) == 1.25
    assert float(with_sea.run.wave_period) == pytest.approx(5.0 * 1.25**0.5, rel=1e-3)
    # the limiting sea state: the same samples at Hs 0.3 (common random numbers across heights:
    # the same statuses as above) and at 0.6, the counts and the limit from them
    args = _parser().parse_args(["montecarlo", "--samples", "4", "--hs-sweep", "0.3,0.6", "--tp", "6", "--seed", "1",
                                 "--unsafe-probability", "0.3", "--json"])
    assert cmd_montecarlo(args) in (0, 1)
    sweep_s = json.loads(capsys.readouterr().out.strip().splitlines()[-1])
    first = sweep_s["points"][0]
    assert first["hs_m"] == 0.3 and first["status_fractions"] == s["status_fractions"]
    assert first["dvarv"] == pytest.approx(0.006) and first["tp_s"] == 6.0
    from amphijax.sea_limit import limiting_height
    counts = ([p["unsafe"] for p in sweep_s["points"]], [p["resolved"] for p in sweep_s["points"]])
    assert all(p["resolved"] + p["unresolved"] == 4 and p["unsafe"] <= p["resolved"] for p in sweep_s["points"])
    lim = limiting_height([0.3, 0.6], *counts, 0.3)
    assert sweep_s["limiting_hs_m"] == lim["limiting_hs_m"] and sweep_s["band_m"] == lim["band_m"]
