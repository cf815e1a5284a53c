"""The lowest body-axis n_x peak that the flight test's liftoff time, speed and distance allow.

On the water (flight path level) the body-axis reading is n_x = (a/g) cos θ + sin θ (a the
acceleration along the path, θ the pitch). The liftoff triplet fixes two integrals of a:
∫a dt = V_lof − V_0 and ∫(T − t) a dt = x_lof − V_0 T. Over all acceleration histories with
those integrals (and a bounded rate of change, never slowing down), the smallest possible
max_t n_x is a linear program; its value says whether the test's n_x peak (0.28) is consistent
with its own liftoff numbers for a given pitch history, here the reference run's (the pitch the
calibration fits: 7.5° peak, 4.2° at liftoff). If it is, a model that matches the triplet but
not the n_x peak has the wrong acceleration history, not impossible data.

    python optimise/load_factor_bound.py [AIRCRAFT] [--jerk G_PER_S] [--a-min G]
"""

import argparse
import os

os.environ.setdefault("EQX_ON_ERROR", "nan")

import jax  # noqa: E402

jax.config.update("jax_enable_x64", True)

import numpy as np  # noqa: E402
from scipy.optimize import linprog  # noqa: E402

from amphijax.constants import G  # noqa: E402


def lowest_nx_peak(time, pitch, *, v0, v_lof, t_lof, x_lof, jerk=0.1, a_min=0.0, nx_start=None, dt=0.1):
    """Lowest max of (a/g) cos θ + sin θ over [0, t_lof] for accelerations meeting the liftoff
    triplet.

    ``time``, ``pitch`` [s, rad]: the pitch history (interpolated on a ``dt`` grid; held at its
    last value beyond its end); ``jerk``: bound on |da/dt| [g/s]; ``a_min``: lower bound on a [g];
    ``nx_start``: optional lower bound on n_x at t = 0. Returns (peak, grid times, a [g]), or
    (nan, ...) when no history meets the constraints.
    """
    n = int(round(t_lof / dt)) + 1
    t = np.linspace(0.0, t_lof, n)
    th = np.interp(t, time, pitch)
    s = np.sin(th)
    w = np.full(n, dt)
    w[0] = w[-1] = dt / 2  # trapezoid weights
    # variables: a_0 .. a_{n-1} [g], z; minimise z subject to a_i cos θ_i + sin θ_i ≤ z and
    # |a_{i+1} − a_i| ≤ J dt
    eye = np.eye(n)
    diff = eye[1:] - eye[:-1]
    a_ub = np.block([[np.diag(np.cos(th)), -np.ones((n, 1))], [diff, np.zeros((n - 1, 1))],
                     [-diff, np.zeros((n - 1, 1))]])
    b_ub = np.concatenate([-s, np.full(2 * (n - 1), jerk * dt)])
    a_eq = np.stack([np.append(w * G, 0.0), np.append(w * G * (t_lof - t), 0.0)])
    b_eq = [v_lof - v0, x_lof - v0 * t_lof]
    bounds = [(a_min, None)] * n + [(None, None)]
    if nx_start is not None:
        bounds[0] = (max(a_min, (nx_start - s[0]) / np.cos(th[0])), None)
    res = linprog(np.append(np.zeros(n), 1.0), A_ub=a_ub, b_ub=b_ub, A_eq=a_eq, b_eq=b_eq, bounds=bounds,
                  method="highs")
    if res.status != 0:
        return float("nan"), t, np.full(n, np.nan)
    return float(res.x[-1]), t, res.x[:n]


def main():
    import amphijax
    from amphijax.aircraft import load_aircraft
    from amphijax.indicators import flight_test

    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("aircraft", nargs="?", default="ag600-class")
    ap.add_argument("--jerk", type=float, default=0.1, help="bound on |da/dt| [g/s] (default 0.1)")
    ap.add_argument("--a-min", type=float, default=0.0, help="lower bound on a [g] (default 0: never slowing)")
    args = ap.parse_args()
    ref = flight_test()
    ft = ref["flight_test"]
    nx0 = dict(ref.get("history_points", {}).get("nx", [])).get(0.0)
    ac = load_aircraft(args.aircraft)
    run = amphijax.takeoff(ac)
    hist, ind = run.history, run.indicators
    water = hist["on_water"]
    a_model = np.gradient(hist["speed"], hist["time"]) / G
    print(f"{args.aircraft}: the run's own n_x peak {ind['nx_max']:.3f} at {ind['nx_max_time_s']:.1f} s "
          f"(a = {np.interp(ind['pitch_peak_time_s'], hist['time'], a_model):.3f} g at the pitch peak); "
          f"its largest |da/dt| on the water {np.max(np.abs(np.gradient(a_model, hist['time']))[water]):.3f} g/s")
    triplet = dict(v0=float(ac.run.initial_speed), v_lof=ft["liftoff_velocity_mps"], t_lof=ft["liftoff_time_s"],
                   x_lof=ft["liftoff_distance_m"])
    for label, start in (("", None), (f", n_x(0) >= {nx0:g}", nx0)):
        if label and nx0 is None:
            continue
        peak, t, a = lowest_nx_peak(hist["time"][water], hist["pitch"][water], jerk=args.jerk, a_min=args.a_min,
                                    nx_start=start, **triplet)
        print(f"lowest body-axis n_x peak meeting the test's liftoff triplet (the run's pitch, |da/dt| <= "
              f"{args.jerk:g} g/s, a >= {args.a_min:g} g{label}): {peak:.4f}; then a = "
              f"{np.interp(ft['pitch_peak_time_s'], t, a):.3f} g at {ft['pitch_peak_time_s']:g} s "
              f"(flight test n_x peak {ft['nx_max']:g})")


if __name__ == "__main__":
    main()
