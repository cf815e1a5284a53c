"""Steady planing (amphijax.steady) against OpenPlaning 0.4.9, and the ``amphijax planing`` CLI.

OpenPlaning (Castro-Feliciano, github.com/elcf/python-openplaning) implements Savitsky's (1964)
prismatic-hull equilibrium. It is run with the same laws amphijax uses: Savitsky '64 wetted
lengths (``wetted_lengths_type=2``), the ITTC-1957 line with Townsin's (1984) roughness
allowance (``roughness_penalty_type=2``, ``ahr`` = 150 µm), and amphijax's ρ, ν and g.

Known, deliberate model differences (so the tolerances against stock OpenPlaning are 1 % and
2 %): OpenPlaning puts the friction line at an area-weighted (B/4, B/6)·tan β above the keel
where amphijax uses Savitsky's B/4·tan β. With that one line of OpenPlaning set to B/4·tan β
(patched into a private copy of its source, see ``op_b4``) the two agree to ~1e-6, which pins
every other law. Cases are chosen with wetted chines: with dry chines OpenPlaning's friction
area is the triangle L_K²·tan α while amphijax keeps λB²/cos β, and the resistances then differ
by 10-20 %.
"""

import inspect
import json
import types
import warnings

import jax

jax.config.update("jax_enable_x64", True)

import jax.numpy as jnp  # noqa: E402
import numpy as np  # noqa: E402
import pytest  # noqa: E402

from amphijax.constants import G, NU_WATER, RHO_WATER  # noqa: E402
from amphijax.steady import PlaningCase, planing_modes, solve_planing  # noqa: E402

openplaning = pytest.importorskip("openplaning.openplaning")

# C_v, mass [kg], beam [m], lcg [m], vcg [m], deadrise [deg], thrust angle ε [deg], offset f [m]
CASES = [
    (1.0, 3000.0, 2.5, 3.0, 0.7, 15.0, 0.0, 0.2),
    (2.0, 6000.0, 2.8, 4.0, 1.0, 22.0, 0.0, 0.0),
    (3.0, 2500.0, 2.0, 2.6, 0.5, 12.0, 1.0, 0.2),
    (3.7, 5000.0, 3.0, 3.5, 0.9, 25.0, 4.0, 0.5),
    (4.5, 8000.0, 2.4, 3.0, 0.6, 12.0, 2.0, 0.3),
    (6.0, 8000.0, 2.2, 2.5, 0.6, 20.0, 2.0, 0.3),
    (8.0, 8000.0, 2.0, 2.5, 0.6, 15.0, 2.0, 0.3),
]
IDS = [f"Cv{c[0]:g}-beta{c[5]:g}" for c in CASES]


def speed_of(cv, beam):
    return cv * np.sqrt(G * beam)


def openplaning_point(cv, mass, beam, lcg, vcg, beta, eps, f, module=openplaning):
    """OpenPlaning steady trim; thrust through (lT, vT) = (lcg, vcg − f/cos ε): a line at angle ε
    to the keel through that point passes a distance f below the CG, amphijax's offset."""
    boat = module.PlaningBoat(
        speed_of(cv, beam), mass * G, beam, lcg, vcg, 0.4 * beam, beta, eps,
        vcg - f / np.cos(np.radians(eps)), lcg, ahr=150e-6, rho=RHO_WATER, nu=NU_WATER, g=G,
        wetted_lengths_type=2, roughness_penalty_type=2,
    )
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # range-of-applicability warnings
        boat.get_steady_trim()
        boat.get_forces()
        boat.get_eom_matrices()
        warnings.simplefilter("ignore")  # OpenPlaning resets the filters to "default" above
        boat.check_porpoising()
    return boat


_solve = jax.jit(solve_planing)


def amphijax_point(cv, mass, beam, lcg, vcg, beta, eps, f):
    a = jnp.asarray
    case = PlaningCase(
        speed=a(speed_of(cv, beam)), mass=a(mass), beam=a(beam), lcg=a(lcg), vcg=a(vcg),
        deadrise=a(np.radians(beta)), thrust_angle=a(np.radians(eps)), thrust_offset=a(f),
        hull_roughness=a(150e-6),
    )
    return _solve(case)


@pytest.fixture(scope="module")
def points():
    return [(openplaning_point(*c), amphijax_point(*c)) for c in CASES]


_OP_FRICTION_LINE = (
    "l_f = (b / 4 * np.tan(pi/180*beta) * S2 + b / 6 * np.tan(pi/180*beta) * S1) / (S1 + S2)"
)


@pytest.fixture(scope="module")
def op_b4():
    """OpenPlaning with its friction line at Savitsky's B/4·tan β (amphijax's choice): its
    source with that one expression replaced, executed as a private module."""
    src = inspect.getsource(openplaning)
    if src.count(_OP_FRICTION_LINE) != 1:
        pytest.skip("OpenPlaning's friction-line expression changed; patch not applicable")
    mod = types.ModuleType("openplaning_b4")
    mod.__file__ = openplaning.__file__
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # its Windows-path string literals ("tables\\Raw…")
        code = compile(src.replace(_OP_FRICTION_LINE, "l_f = b / 4 * np.tan(pi/180*beta)"),
                       "openplaning_b4", "exec")
    exec(code, mod.__dict__)
    return mod


def test_cases_span_the_brief(points):
    """The comparison covers C_v 1-8 and deadrise 10-25°, in Savitsky's 2-15° trim range, with
    wetted chines, and both solvers converge (OpenPlaning's residual forces vanish)."""
    cvs = [c[0] for c in CASES]
    betas = [c[5] for c in CASES]
    assert min(cvs) <= 1.0 and max(cvs) >= 8.0 and min(betas) <= 12.0 and max(betas) >= 25.0
    for (boat, p), c in zip(points, CASES):
        assert bool(p.converged), c
        assert 2.0 <= boat.tau <= 15.0, (c, boat.tau)
        assert boat.L_C > 0.0, c
        w = c[1] * G
        assert abs(boat.net_force[1]) < 1e-6 * w and abs(boat.net_force[2]) < 1e-6 * w * c[2]


@pytest.mark.parametrize("i", range(len(CASES)), ids=IDS)
def test_trim_and_resistance_match_openplaning(points, i):
    """Equilibrium trim within 1 % and horizontal water resistance (OpenPlaning's F_sum[0],
    i.e. −thrust_force[0]) within 2 % of OpenPlaning. Measured: trim ≤ 0.37 %, resistance
    ≤ 0.31 % (largest at β = 25° where the chine is barely wet and the friction-line
    difference matters most); 0.004-0.09 % elsewhere."""
    boat, p = points[i]
    trim = np.degrees(float(p.trim))
    assert abs(trim / boat.tau - 1.0) < 0.01, (trim, boat.tau)
    r_op = -boat.thrust_force[0]
    assert r_op > 0.0
    assert abs(float(p.resistance) / r_op - 1.0) < 0.02, (float(p.resistance), r_op)


@pytest.mark.parametrize("i", range(len(CASES)), ids=IDS)
def test_wetted_lengths_match_openplaning(points, i):
    """Mean wetted length-beam ratio λ and keel wetted length L_K within 1 % of OpenPlaning
    (measured ≤ 0.60 % and ≤ 0.49 %), and the chine wetted length within 5 % (measured ≤ 2.6 %,
    it is the small difference L_K − (B/π)tan β/tan τ)."""
    boat, p = points[i]
    assert abs(float(p.mean_ratio) / boat.lambda_W - 1.0) < 0.01
    assert abs(float(p.keel_wetted_length) / boat.L_K - 1.0) < 0.01
    assert abs(float(p.chine_wetted_length) / boat.L_C - 1.0) < 0.05


@pytest.mark.parametrize("i", range(len(CASES)), ids=IDS)
def test_matches_openplaning_with_the_same_friction_line(points, op_b4, i):
    """With OpenPlaning's friction line set to amphijax's B/4·tan β, trim, resistance, λ, L_K and
    L_C agree to 1e-5 relative (measured ≤ 8.4e-7 for trim, ≤ 6.5e-7 for resistance, ≤ 1.1e-6
    for L_C): the lift, centre of pressure, mean bottom velocity, friction, roughness, thrust
    and equilibrium are the same. This resolves biases far below the 1 % test above (the old
    √(λ² + ε²) − ε lift surrogate gave 3-7e-4 in trim here)."""
    boat = openplaning_point(*CASES[i], module=op_b4)
    p = points[i][1]
    pairs = [
        (np.degrees(float(p.trim)), boat.tau), (float(p.resistance), -boat.thrust_force[0]),
        (float(p.mean_ratio), boat.lambda_W), (float(p.keel_wetted_length), boat.L_K),
        (float(p.chine_wetted_length), boat.L_C),
    ]
    for got, ref in pairs:
        assert abs(got / ref - 1.0) < 1e-5, pairs


def day_haag_critical_trim_deg(cl, beta_deg):
    """Day & Haag (1952) porpoising limit via Savitsky (1964) Fig. 17: OpenPlaning's cubic fits in
    x = √(C_L/2) at β = 0°, 10°, 20°, interpolated by the quadratic through the three (numpy)."""
    x = np.sqrt(cl / 2.0)
    t = [np.polyval(c, x) for c in (
        [-376.37, 329.74, -38.485, 1.3415],
        [-356.05, 314.36, -41.674, 3.5786],
        [-254.51, 239.65, -23.936, 3.0195],
    )]
    return np.polyval(np.polyfit([0.0, 10.0, 20.0], t, 2), beta_deg)


@pytest.mark.parametrize("i", range(len(CASES)), ids=IDS)
def test_porpoising_critical_trim(points, i):
    """Critical trim equals OpenPlaning's check_porpoising chart value and an independent numpy
    evaluation of the Day-Haag polynomials to 1e-9 relative (measured ≤ 4e-11, the 1e-12 guard
    under amphijax's square root)."""
    boat, p = points[i]
    c = CASES[i]
    tcrit = np.degrees(float(p.porpoising_critical_trim))
    assert abs(tcrit - boat.porpoising[1][1]) < 1e-9 * abs(boat.porpoising[1][1])
    cl = c[1] * G / (0.5 * RHO_WATER * speed_of(c[0], c[2]) ** 2 * c[2] ** 2)
    assert abs(tcrit - day_haag_critical_trim_deg(cl, c[5])) < 1e-9 * abs(tcrit)


def test_heavier_boat_trims_higher():
    """At fixed speed and CG, more weight means more lift needed: trim and resistance grow."""
    light = amphijax_point(3.0, 2500.0, 2.0, 2.6, 0.5, 12.0, 1.0, 0.2)
    heavy = amphijax_point(3.0, 3500.0, 2.0, 2.6, 0.5, 12.0, 1.0, 0.2)
    assert float(heavy.trim) > float(light.trim)
    assert float(heavy.resistance) > float(light.resistance)


# ---------------------------------------------------------------- CLI
CLI_ARGS = ["planing", "--speed", "14", "--mass", "4000", "--beam", "2.5", "--lcg", "3.5",
            "--vcg", "0.8", "--deadrise-deg", "20", "--thrust-angle-deg", "2", "--thrust-offset", "0.3"]
KEYS = {"status", "trim_deg", "lambda", "keel_wetted_length_m", "chine_wetted_length_m", "resistance_N",
        "porpoising_critical_trim_deg"}


def test_cli_planing_json(capsys):
    """``amphijax planing ... --json`` exits 0 and prints exactly one JSON object with the six
    documented keys, equal to solve_planing for the same inputs (to 1e-9 relative)."""
    from amphijax.cli import main

    rc = main(CLI_ARGS + ["--json"])
    out = capsys.readouterr().out
    assert rc == 0
    lines = [ln for ln in out.splitlines() if ln.strip()]
    assert len(lines) == 1, out
    obj = json.loads(lines[0])
    assert isinstance(obj, dict) and set(obj) == KEYS
    p = amphijax_point(14.0 / np.sqrt(G * 2.5), 4000.0, 2.5, 3.5, 0.8, 20.0, 2.0, 0.3)
    expect = {
        "trim_deg": np.degrees(float(p.trim)), "lambda": float(p.mean_ratio),
        "keel_wetted_length_m": float(p.keel_wetted_length),
        "chine_wetted_length_m": float(p.chine_wetted_length), "resistance_N": float(p.resistance),
        "porpoising_critical_trim_deg": np.degrees(float(p.porpoising_critical_trim)),
    }
    for k, v in expect.items():
        assert abs(obj[k] - v) <= 1e-9 * abs(v), (k, obj[k], v)
    assert 2.0 < obj["trim_deg"] < 15.0 and obj["resistance_N"] > 0.0
    # with a radius of gyration: the heave-pitch growth rate of amphijax.steady.planing_modes
    rc = main(CLI_ARGS + ["--pitch-radius", "1.0", "--json"])
    obj2 = json.loads(capsys.readouterr().out.strip().splitlines()[-1])
    assert rc == 0 and set(obj2) == KEYS | {"pitch_heave_growth_rate_per_s"}
    a = jnp.asarray
    case = PlaningCase(speed=a(14.0), mass=a(4000.0), beam=a(2.5), lcg=a(3.5), vcg=a(0.8),
                       deadrise=a(np.radians(20.0)), thrust_angle=a(np.radians(2.0)), thrust_offset=a(0.3),
                       hull_roughness=a(150e-6))
    growth = float(planing_modes(case, p, a(1.0)).growth_rate)
    assert abs(obj2["pitch_heave_growth_rate_per_s"] - growth) <= 1e-9 * abs(growth)


@pytest.mark.parametrize(
    "option, value",
    [("--mass", "-5"), ("--deadrise-deg", "60"), ("--speed", "nan"), ("--beam", "wide")],
)
def test_cli_planing_bad_input_exits_2(capsys, option, value):
    """Bad input exits with status 2 (argparse's SystemExit) and a message naming the option."""
    from amphijax.cli import main

    args = list(CLI_ARGS)
    if option in args:
        args[args.index(option) + 1] = value
    else:
        args += [option, value]
    with pytest.raises(SystemExit) as exc:
        main(args + ["--json"])
    assert exc.value.code == 2
    captured = capsys.readouterr()
    assert option in captured.err, captured.err
    assert captured.out == ""


# C_v, mass [kg], beam [m], lcg [m], vcg [m], deadrise [deg]: pairs of CG positions either side
# of Day & Haag's critical trim
MODE_CASES = [(3.0, 2500.0, 2.0, 2.6, 0.5, 12.0), (3.0, 2500.0, 2.0, 1.6, 0.5, 12.0),
              (4.5, 8000.0, 2.4, 3.0, 0.6, 12.0), (4.5, 8000.0, 2.4, 2.0, 0.6, 12.0),
              (6.0, 8000.0, 2.2, 2.5, 0.6, 20.0), (6.0, 8000.0, 2.2, 1.6, 0.6, 20.0),
              (8.0, 8000.0, 2.0, 1.5, 0.6, 15.0), (8.0, 8000.0, 2.0, 2.5, 0.6, 15.0),
              (2.0, 6000.0, 2.8, 4.0, 1.0, 22.0), (2.0, 6000.0, 2.8, 2.5, 1.0, 22.0)]


@pytest.mark.parametrize("case", MODE_CASES, ids=[f"Cv{c[0]:g}-lcg{c[3]:g}" for c in MODE_CASES])
def test_pitch_heave_stability_matches_openplaning(case):
    """amphijax.steady.planing_modes (the model's own Savitsky loads, its heave damping and the
    forebody's added mass) against OpenPlaning's eigenvalue check (Faltinsen 2005 §9.4.1) at the
    same equilibrium. Restoring within 1 % of its largest entry (both differentiate Savitsky's
    forces); added mass within 0.3 % (the same formulas on the two solvers' wetted lengths); the
    added mass's damping B₃₅, B₅₅ within 0.5 %; the largest growth rate within 0.2 /s, and of
    the same sign where either exceeds 0.05 /s. B₃₃ (lift against the sink rate) is the model's
    own: it differentiates the whole Savitsky lift, OpenPlaning only the dynamic term, so the
    model's is larger, by 1-25 % and by 82 % at C_V 2 (measured on the first run; the test keeps
    it between 1 and 2 times OpenPlaning's). Without added mass the same hull porpoises at every
    case (growth > 0.5 /s): the term the takeoff model lacked. Where the trim lies 0.5° or more
    from Day & Haag's critical trim, the model porpoises above it and is stable below it, as the
    chart says."""
    cv, mass, beam, lcg, vcg, beta = case
    boat = openplaning_point(cv, mass, beam, lcg, vcg, beta, 0.0, 0.0)
    a = jnp.asarray
    pcase = PlaningCase(speed=a(speed_of(cv, beam)), mass=a(mass), beam=a(beam), lcg=a(lcg), vcg=a(vcg),
                        deadrise=a(np.radians(beta)), thrust_angle=a(0.0), thrust_offset=a(0.0),
                        hull_roughness=a(150e-6))
    point = _solve(pcase)
    modes = planing_modes(pcase, point, a(0.4 * beam))
    k_op, b_op, m_op = boat.restoring_matrix, boat.damping_matrix, boat.mass_matrix
    k, b, m = (np.asarray(x) for x in (modes.restoring_matrix, modes.damping_matrix, modes.mass_matrix))
    assert np.max(np.abs(k - k_op)) <= 0.01 * np.max(np.abs(k_op))
    np.testing.assert_allclose(m, m_op, rtol=3e-3)
    np.testing.assert_allclose([b[0, 1], b[1, 1]], [b_op[0, 1], b_op[1, 1]], rtol=5e-3)
    assert 1.0 <= b[0, 0] / b_op[0, 0] <= 2.0
    sys_op = np.block([[np.zeros((2, 2)), np.eye(2)], [-np.linalg.solve(m_op, k_op), -np.linalg.solve(m_op, b_op)]])
    growth_op = np.linalg.eigvals(sys_op).real.max()
    growth = float(modes.growth_rate)
    assert abs(growth - growth_op) <= 0.2, (growth, growth_op)
    if max(abs(growth), abs(growth_op)) > 0.05:
        assert np.sign(growth) == np.sign(growth_op), (growth, growth_op)
    assert float(planing_modes(pcase, point, a(0.4 * beam), added_mass=False).growth_rate) > 0.5
    margin = np.degrees(float(point.trim - point.porpoising_critical_trim))
    if abs(margin) >= 0.5:
        assert (growth > 0) == (margin > 0), (margin, growth)


def test_critical_trim_only_where_the_chart_applies():
    """critical_trim_on_chart: Day & Haag's trim where x = √(C_L/2) lies in 0.13-0.30 and
    C_V ≥ 3; NaN elsewhere (a hump speed, a light load, a heavy one)."""
    from amphijax.hydro.planing import critical_trim_on_chart, porpoising_critical_trim

    beam, beta = 3.8, np.radians(20.0)
    v_hump, v = 2.5 * np.sqrt(G * beam), 5.0 * np.sqrt(G * beam)  # C_V 2.5 and 5
    q = 0.5 * RHO_WATER * v * v * beam * beam
    loads = np.array([2 * 0.2**2 * q, 2 * 0.1**2 * q, 2 * 0.35**2 * q])  # x = 0.2, 0.1, 0.35
    got = critical_trim_on_chart(loads, np.full(3, v), beam, beta)
    want = np.degrees(float(porpoising_critical_trim(2 * 0.2**2, beta)))
    assert got[0] == pytest.approx(want, rel=1e-9) and np.isnan(got[1]) and np.isnan(got[2])
    assert np.isnan(critical_trim_on_chart(loads[:1] * (v_hump / v) ** 2, np.array([v_hump]), beam, beta)[0])
