"""Liftoff distance over fine one-dimensional scans of each design parameter (±10 %).

For each parameter of amphijax.sensitivity.DEFAULT_DESIGN, 41 takeoffs (one jit(vmap) call)
from 0.9× to 1.1× the reference value (±10 % of the value, or ±0.1 m / ±1 unit where the
reference is 0; 0 to 0.04 for the speed gain K_V, whose reference 0 flies the throttle
schedule, whose useful values are a few hundredths and which must not be negative), with the
AD gradient at every point. Reports the liftoff distance's range, the roughness of its second
difference (std of the third difference over the mean |second difference|: ≈ 0 for a smooth
curve, ≈ 2 for pure noise), the largest mismatch between the finite-difference slope and the
AD gradient, and the change over each interval that the gradients do not explain (a step
detector, :func:`unexplained_change`). Writes out/smoothness/scan.png and
benchmarks/results/smoothness.json.

    python optimise/smoothness_scan.py [--points N]
    python optimise/smoothness_scan.py --zoom hull.step_x_m -0.095 -0.065 [--points 31]

``--zoom NAME LO HI`` scans NAME from reference+LO to reference+HI (file units) instead, to
resolve a bend: the AD gradient against central differences at that spacing, the slope range,
and how the step keel leaves the water (its raw height's maximum over the 4 s before liftoff,
and its rate at liftoff) at each point. Writes benchmarks/results/smoothness_zoom.json.
"""

import argparse
import json
import os
import sys
from pathlib import Path

os.environ.setdefault("EQX_ON_ERROR", "nan")

import jax  # noqa: E402

jax.config.update("jax_enable_x64", True)

import equinox as eqx  # noqa: E402
import jax.numpy as jnp  # noqa: E402
import numpy as np  # noqa: E402

from amphijax import Accuracy, load_aircraft, simulate  # noqa: E402
from amphijax.design import DesignView  # noqa: E402
from amphijax.sensitivity import DEFAULT_DESIGN  # noqa: E402

ACCURACY = Accuracy(rtol=1e-9, atol=1e-11)
ZERO_RANGE = {"pilot.speed_gain_per_mps": (0.0, 0.04)}  # scan ranges of parameters whose reference is 0


def scan(ac, name, points):
    view = DesignView([name])
    v0 = float(view.values(ac)[0])
    if v0 == 0 and name in ZERO_RANGE:
        lo, hi = ZERO_RANGE[name]
    else:
        half = 0.1 * abs(v0) if v0 != 0 else (0.1 if name.endswith("_m") else 1.0)
        lo, hi = v0 - half, v0 + half
    grid = np.linspace(lo, hi, points)

    def one(v):
        f = lambda u: simulate(view.apply(ac, u[None]), accuracy=ACCURACY).liftoff_distance  # noqa: E731
        value, grad = jax.value_and_grad(f)(v)
        return value, grad

    values, grads = eqx.filter_jit(jax.vmap(one))(jnp.asarray(grid))
    values, grads = np.asarray(values), np.asarray(grads)
    d2 = np.diff(values, 2)
    d3 = np.diff(values, 3)
    roughness = float(np.std(d3) / max(np.mean(np.abs(d2)), 1e-300))
    h = grid[1] - grid[0]
    fd = (values[2:] - values[:-2]) / (2 * h)
    slope_err = float(np.max(np.abs(fd - grads[1:-1])) / max(np.max(np.abs(grads)), 1e-300))
    return {"grid": grid.tolist(), "liftoff_distance_m": values.tolist(), "gradient": grads.tolist(),
            "range_m": [float(values.min()), float(values.max())], "second_difference_roughness": roughness,
            "fd_vs_ad_slope_max_rel": slope_err, **unexplained_change(grid, values, grads)}


def unexplained_change(grid, values, grads):
    """Step detector: the change of the value over each interval that its AD gradients do not
    account for, |Δv − h·(g_i + g_{i+1})/2| [m]. For a smooth curve it is the trapezoid rule's
    error h³·|v‴|/12 (small unless a bend is sharper than the spacing); a step adds its full
    height, which no gradient sees. Reports the largest, where it is, and the median."""
    h = grid[1] - grid[0]
    miss = np.abs(np.diff(values) - h * 0.5 * (grads[1:] + grads[:-1]))
    i = int(np.argmax(miss))
    return {"unexplained_change_max_m": float(miss[i]), "unexplained_change_at": [float(grid[i]), float(grid[i + 1])],
            "unexplained_change_median_m": float(np.median(miss))}


def zoom(ac, name, lo, hi, points):
    """Fine scan of one parameter around a bend, with the step keel's exit at each point."""
    from amphijax.hull import raw_step_height
    from amphijax.solve import simulate_with_history

    view = DesignView([name])
    v0 = float(view.values(ac)[0])
    grid = v0 + np.linspace(lo, hi, points)

    def one(v):
        def f(u):
            a = view.apply(ac, u[None])
            r, history = simulate_with_history(a, accuracy=ACCURACY, history_dt=0.05, history_forces=False)
            m = a.mass
            height = jax.vmap(lambda h, th: raw_step_height(a.hull, m.cg_x, m.cg_z, h, th))(
                history.records["altitude"], history.records["pitch"])
            before = (history.time < r.water_end_time) & (history.time > r.water_end_time - 4.0)
            skim = jnp.max(jnp.where(before, height, -jnp.inf))
            return r.liftoff_distance, skim

        (value, skim), grad = jax.value_and_grad(f, has_aux=True)(v)
        return value, grad, skim

    values, grads, skims = (np.asarray(x) for x in eqx.filter_jit(jax.vmap(one))(jnp.asarray(grid)))
    h = grid[1] - grid[0]
    fd = (values[2:] - values[:-2]) / (2 * h)
    err = np.abs(fd - grads[1:-1]) / np.max(np.abs(grads))
    return {"parameter": name, "grid": grid.tolist(), "liftoff_distance_m": values.tolist(),
            "gradient": grads.tolist(), "step_skim_max_m": skims.tolist(), "spacing": float(h),
            "fd_vs_ad_median_rel": float(np.median(err)), "fd_vs_ad_max_rel": float(err.max()),
            "largest_jump_over_slope_h": float(np.max(np.abs(np.diff(values)) / (np.abs(grads[:-1]) * h + 1e-9))),
            "slope_range": [float(grads.min()), float(grads.max())], **unexplained_change(grid, values, grads)}


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("aircraft", nargs="?", default="ag600-class")
    ap.add_argument("--points", type=int, default=None, help="grid points (default 41, 31 with --zoom)")
    ap.add_argument("--zoom", nargs=3, metavar=("NAME", "LO", "HI"), default=None)
    ap.add_argument("--out", default="out/smoothness")
    args = ap.parse_args(argv)
    ac = load_aircraft(args.aircraft)
    res = Path(__file__).resolve().parents[1] / "benchmarks" / "results"
    res.mkdir(parents=True, exist_ok=True)
    if args.zoom:
        z = zoom(ac, args.zoom[0], float(args.zoom[1]), float(args.zoom[2]), args.points or 31)
        lo, hi = z["slope_range"]
        print(f"{z['parameter']}: spacing {z['spacing']:.3g}; slope {lo:.4g}..{hi:.4g} "
              f"m per unit; AD vs central FD: median {z['fd_vs_ad_median_rel']:.2e}, max {z['fd_vs_ad_max_rel']:.2e} "
              f"(of the largest |slope|); change not explained by the gradients: "
              f"max {z['unexplained_change_max_m']:.2e} m "
              f"at {z['unexplained_change_at'][0]:.6g}..{z['unexplained_change_at'][1]:.6g}")
        for g, v, d, k in zip(z["grid"], z["liftoff_distance_m"], z["gradient"], z["step_skim_max_m"]):
            print(f"  {g:12.6g}  liftoff {v:10.4f} m  slope {d:10.4g}  step keel's highest point in the 4 s before "
                  f"liftoff {1e3 * k:+7.3f} mm")
        (res / "smoothness_zoom.json").write_text(json.dumps(z, indent=1))
        print(f"wrote {res / 'smoothness_zoom.json'}")
        return 0
    args.points = args.points or 41
    results = {}
    for name in DEFAULT_DESIGN:
        r = scan(ac, name, args.points)
        results[name] = r
        print(f"{name:31s} distance {r['range_m'][0]:8.2f}..{r['range_m'][1]:8.2f} m   "
              f"roughness {r['second_difference_roughness']:.2e}   FD-vs-AD slope {r['fd_vs_ad_slope_max_rel']:.2e}   "
              f"unexplained change {r['unexplained_change_max_m']:.2e} m at {r['unexplained_change_at'][0]:.5g}.."
              f"{r['unexplained_change_at'][1]:.5g} (median {r['unexplained_change_median_m']:.1e})")
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(2, (len(results) + 1) // 2, figsize=(4 * ((len(results) + 1) // 2), 7))
    for ax, (name, r) in zip(axes.flat, results.items()):
        ax.plot(r["grid"], r["liftoff_distance_m"], ".-")
        ax.set_xlabel(name)
        ax.set_ylabel("liftoff distance [m]")
        ax.set_title(f"roughness {r['second_difference_roughness']:.1e}", fontsize=9)
        ax.grid(alpha=0.3)
    fig.suptitle("Liftoff distance over ±10 % scans of each design parameter")
    fig.tight_layout()
    fig.savefig(out / "scan.png", dpi=100)
    (res / "smoothness.json").write_text(json.dumps(results, indent=1))
    print(f"wrote {out / 'scan.png'} and {res / 'smoothness.json'}")


if __name__ == "__main__":
    sys.exit(main())
