"""Gradient-based optimisation of step position, deadrise and CG for the shortest water run.

Minimises the liftoff distance of the reference aircraft subject to
- trim inside the porpoising stability band along the planing run: below the Day & Haag (1952)
  critical trim of Savitsky (1964) Fig. 17 (:func:`amphijax.hydro.planing.porpoising_critical_trim`;
  a prismatic hull porpoises above it), checked where the hull planes (C_v ≥ 3, 0.05 < λ < 3)
  inside the chart's validity (0.13 ≤ √(C_Δ/2) ≤ 0.30, C_Δ the water's load over ½ρV²B²), and
  above a lower limit of 2° (ASSUMED: the bottom of Savitsky's lift-law range, where flying
  boats meet lower-limit porpoising and nose-in). The reference itself, like the flight test
  (7.5° at the hump), runs above the prismatic-hull limit near the hump; so the upper edge is
  relaxed to the reference's own excess: a design may not porpoise-margin worse than it;
- peak pitch on the water at most 9°;
- a flying liftoff: aerodynamic lift at liftoff at least 95 % of the weight (the wetted-length
  criterion alone would accept a hull that skips off the water below flying speed);
- static pitch stability at rest (dM/dθ < 0 at flotation, positive restoring stiffness);
- bounds (±1 m on step and CG x, ±0.5 m on CG height, deadrise 15-30°);
with optax Adam on the liftoff distance plus quadratic penalties (exact gradients through the
takeoff). ``--baseline`` runs scipy's Nelder-Mead on the same objective and reports how many
takeoff simulations each method needed to reach the baseline's best objective.

    python optimise/hull_cg.py [--iterations N] [--baseline] [--out DIR]
"""

import argparse
import json
import os
import sys
import time
from pathlib import Path

os.environ.setdefault("EQX_ON_ERROR", "nan")

import jax  # noqa: E402

jax.config.update("jax_enable_x64", True)

import equinox as eqx  # noqa: E402
import jax.numpy as jnp  # noqa: E402
import numpy as np  # noqa: E402
import optax  # noqa: E402

import amphijax  # noqa: E402
from amphijax import Accuracy  # noqa: E402
from amphijax.aircraft import load_aircraft  # noqa: E402
from amphijax.constants import G, RHO_WATER  # noqa: E402
from amphijax.design import DesignView  # noqa: E402
from amphijax.dynamics import TakeoffArgs, forces  # noqa: E402
from amphijax.hull import flotation, hull_points, hydrostatics  # noqa: E402
from amphijax.pilot import sample_cue_noise  # noqa: E402
from amphijax.hydro.forces import water_forces  # noqa: E402
from amphijax.hydro.planing import porpoising_critical_trim  # noqa: E402
from amphijax.solve import simulate_with_history  # noqa: E402
from amphijax.status import LABELS, Status  # noqa: E402

NAMES = ("hull.step_x_m", "hull.step_deadrise_deg", "mass.cg_x_m", "mass.cg_z_m")
SCALE = np.array([0.25, 2.0, 0.25, 0.25])  # one unit of the optimiser's variable, per parameter
LOWER_TRIM = np.radians(2.0)
MAX_PITCH = np.radians(9.0)
ACCURACY = Accuracy(rtol=1e-7, atol=1e-9)
HISTORY_DT = 0.1  # [s] spacing of the (differentiable) history the constraints are checked on


def takeoff_with_history(ac):
    """(TakeoffResult, History) of one calm takeoff, the history differentiable."""
    return simulate_with_history(ac, accuracy=ACCURACY, history_dt=HISTORY_DT, history_forces=False)


def bounds(v0):
    return (v0 + np.array([-1.0, -7.0, -1.0, -0.5]), v0 + np.array([1.0, 8.0, 1.0, 0.5]))


def constraints(ac, r, history):
    """Constraint violations (≤ 0 is satisfied), in radians or normalised units, of the takeoff
    ``r`` with its ``history`` (:func:`takeoff_with_history`)."""
    m = ac.mass
    water = jnp.isfinite(history.time) & (history.time < r.water_end_time)
    body = ("altitude", "pitch", "forward_speed", "climb_rate", "pitch_rate")
    ys = {k: jnp.where(water, history.records[k], history.records[k][0]) for k in body}

    def band(y):
        w = water_forces(ac.hull, ac.hydro, None, m.cg_x, m.cg_z, y["altitude"], y["pitch"], y["forward_speed"],
                         y["climb_rate"], y["pitch_rate"])
        load = jnp.maximum(w.up, 1.0)  # the load the water carries
        cl = load / (0.5 * RHO_WATER * y["forward_speed"] ** 2 * ac.hull.beam**2 + 1e-6)
        critical = porpoising_critical_trim(cl, ac.hull.step_deadrise)
        x = jnp.sqrt(cl / 2.0)
        in_chart = (x >= 0.13) & (x <= 0.30)  # the chart's validity (Savitsky 1964 Fig. 17)
        planing = ((y["forward_speed"] / jnp.sqrt(G * ac.hull.beam) >= 3.0) & (w.mean_ratio < 3.0)
                   & (w.mean_ratio > 0.05) & in_chart)
        return jnp.where(planing, LOWER_TRIM - y["pitch"], -1.0), jnp.where(planing, y["pitch"] - critical, -1.0)

    low, high = jax.vmap(band)(ys)
    low = jnp.where(water, low, -1.0)
    high = jnp.where(water, high, -1.0)
    peak = jnp.max(jnp.where(water, history.records["pitch"], -1.0)) - MAX_PITCH
    fl = flotation(ac.hull, m.mass, m.cg_x, m.cg_z)
    stiffness = jax.grad(lambda th: hydrostatics(ac.hull, m.cg_x, m.cg_z, fl.altitude, th).buoyancy_moment)(fl.pitch)
    f = forces(r.water_end_time, r.liftoff_state,
               TakeoffArgs(aircraft=ac, points=hull_points(ac.hull), table=None,
                           noise=sample_cue_noise(None, ac.pilot, 1.0), liftoff_time=r.water_end_time))
    flying = 0.95 - f.lift / (m.mass * G)
    return {"porpoising_lower": jnp.max(low), "porpoising_upper": jnp.max(high), "pitch_peak": peak,
            "flying_liftoff": flying,
            "static_stability": stiffness / (m.mass * G * ac.hull.length) + 1e-3}


class Problem:
    """The penalised objective of the module docstring, compiled once (value and gradient).

    The constraints are measured against allowances (zero, or the reference's own violation
    where it has one); the reference's constraints come from the same compiled program at the
    reference design with zero allowances, so that the problem compiles one program.
    """

    def __init__(self, ac):
        self.ac = ac
        self.view = DesignView(NAMES)
        self.v0 = np.asarray(self.view.values(ac))
        self.lo, self.hi = bounds(self.v0)

        def objective(z, allowance):
            v = self.v0 + SCALE * z
            a = self.view.apply(ac, v)
            r, h = takeoff_with_history(a)
            c = {k: v - allowance[k] for k, v in constraints(a, r, h).items()}  # ≤ 0: satisfied
            viol = sum(jax.nn.relu(c[k]) ** 2 for k in ("porpoising_lower", "porpoising_upper", "pitch_peak",
                                                          "flying_liftoff"))
            pen = 1e6 * viol + 1e4 * jax.nn.relu(c["static_stability"]) ** 2
            bnd = jnp.sum(jax.nn.relu(v - self.hi) ** 2 + jax.nn.relu(self.lo - v) ** 2)
            lifted = r.status == Status.LIFTED_OFF
            value = jnp.where(lifted, r.liftoff_distance, 2000.0 + r.max_speed * 0) + pen + 1e4 * bnd
            return value, (r.liftoff_distance, r.status, c)

        self._value_and_grad = eqx.filter_jit(jax.value_and_grad(objective, has_aux=True))
        self._value = eqx.filter_jit(objective)
        zero = jnp.zeros(len(NAMES))
        names = ("porpoising_lower", "porpoising_upper", "pitch_peak", "flying_liftoff", "static_stability")
        (_, (_, _, ref)), _ = self._value_and_grad(zero, {k: jnp.asarray(0.0) for k in names})
        # allowances: zero, or the reference's own violation where it has one
        self.allowance = {k: max(float(v), 0.0) for k, v in ref.items()}
        self._allowance = {k: jnp.asarray(v) for k, v in self.allowance.items()}

    def value_and_grad(self, z):
        """((objective [m], (liftoff distance [m], status, constraints)), gradient) at ``z``."""
        return self._value_and_grad(z, self._allowance)

    def value(self, z):
        """(objective [m], (liftoff distance [m], status, constraints)) at ``z``."""
        return self._value(z, self._allowance)


def optimise_gradient(problem, iterations, lr=0.2, log=print):
    """Adam with a cosine-decayed step (0.2 → 0.01 in the scaled variables) on the penalised
    objective. Returns the best feasible iterate (every constraint ≤ 0), the objective history
    and the number of takeoff simulations (one forward and one reverse pass each)."""
    opt = optax.adam(optax.cosine_decay_schedule(lr, iterations, alpha=0.05))
    z = jnp.zeros(len(NAMES))
    state = opt.init(z)
    history, sims = [], 0
    best = (np.inf, z)
    for it in range(iterations):
        (f, (dist, status, c)), g = problem.value_and_grad(z)
        sims += 1
        history.append(float(f))
        feasible = int(status) == Status.LIFTED_OFF and all(float(v) <= 0.0 for v in c.values())
        if feasible and float(f) < best[0]:
            best = (float(f), z)
        log(f"iter {it:3d}  objective {float(f):9.3f} m  liftoff {float(dist):8.2f} m  status {LABELS[int(status)]}  "
            + "  ".join(f"{k} {float(v):+.2e}" for k, v in c.items()))
        updates, state = opt.update(g, state)
        z = optax.apply_updates(z, updates)
    return best, history, sims


def optimise_nelder_mead(problem, max_evaluations, log=print):
    from scipy.optimize import minimize

    history = []

    def f(z):
        value = float(problem.value(jnp.asarray(z))[0])
        history.append(value)
        return value

    res = minimize(f, np.zeros(len(NAMES)), method="Nelder-Mead",
                   options={"maxfev": max_evaluations, "xatol": 1e-4, "fatol": 1e-3, "initial_simplex": None})
    log(f"Nelder-Mead: {res.nfev} simulations, best {res.fun:.3f} m ({res.message})")
    return res, history


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("aircraft", nargs="?", default="ag600-class")
    ap.add_argument("--iterations", type=int, default=75)
    ap.add_argument("--baseline", action="store_true", help="also run scipy Nelder-Mead on the same problem")
    ap.add_argument("--baseline-evaluations", type=int, default=400)
    ap.add_argument("--out", default="out/hull_cg")
    args = ap.parse_args(argv)
    t0 = time.time()
    ac = load_aircraft(args.aircraft)
    prob = Problem(ac)
    (best_f, best_z), hist, sims = optimise_gradient(prob, args.iterations)
    v_best = prob.v0 + SCALE * np.asarray(best_z)
    final = prob.view.apply(ac, jnp.asarray(v_best))
    r0, _ = eqx.filter_jit(takeoff_with_history)(ac)
    r1, h1 = eqx.filter_jit(takeoff_with_history)(final)
    c1 = {k: float(v) - prob.allowance[k] for k, v in eqx.filter_jit(constraints)(final, r1, h1).items()}
    print(f"constraint allowances (the reference's own violations): {prob.allowance}")
    ok = all(v <= 1e-9 for v in c1.values()) and int(r1.status) == Status.LIFTED_OFF
    print("\nfinal design (re-simulated):")
    for n, a, b in zip(NAMES, prob.v0, v_best):
        print(f"  {n:22s} {a:10.4f} -> {b:10.4f}")
    d0, d1 = float(r0.liftoff_distance), float(r1.liftoff_distance)
    print(f"liftoff distance {d0:.2f} m -> {d1:.2f} m ({d1 - d0:+.2f} m, {100 * (d1 - d0) / d0:+.2f} %), "
          f"status {LABELS[int(r1.status)]}, constraints {'met' if ok else 'VIOLATED'}: {c1}")
    ind = amphijax.takeoff(final).indicators
    print("indicators of the final design: "
          + ", ".join(f"{k} {float('nan') if v is None else v:.4g}" for k, v in ind.items()))  # None: not reached
    report = {"reference_liftoff_distance_m": d0, "optimised_liftoff_distance_m": d1,
              "design": dict(zip(NAMES, map(float, v_best))), "constraints": c1, "constraints_met": ok,
              "gradient_simulations": sims}
    nm_hist = None
    if args.baseline:
        res, nm_hist = optimise_nelder_mead(prob, args.baseline_evaluations)
        target = float(np.min(nm_hist))
        reach_nm = int(np.argmax(np.minimum.accumulate(nm_hist) <= target + 1e-9)) + 1
        g_best = np.minimum.accumulate(hist)
        reach_g = int(np.argmax(g_best <= target)) + 1 if np.any(g_best <= target) else None
        report.update({"baseline_best_objective": target, "baseline_simulations_to_best": reach_nm,
                       "gradient_simulations_to_baseline_best": reach_g})
        print(f"Nelder-Mead reached {target:.3f} after {reach_nm} simulations; the gradient method "
              + (f"after {reach_g} (each a forward and a reverse pass): {reach_nm / reach_g:.1f}× fewer"
                 if reach_g else "did not reach it"))
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(7, 4))
    ax.plot(np.arange(1, len(hist) + 1), hist, "o-", label="Adam, exact gradients")
    if nm_hist is not None:
        ax.plot(np.arange(1, len(nm_hist) + 1), np.minimum.accumulate(nm_hist), "-", label="Nelder-Mead (best so far)")
    ax.set_xscale("log")
    ax.set_xlabel("takeoff simulations [-]")
    ax.set_ylabel("objective: liftoff distance + penalties [m]")
    ax.set_title("Hull step, deadrise and CG optimisation: convergence")
    ax.grid(alpha=0.3)
    ax.legend()
    fig.tight_layout()
    fig.savefig(out / "convergence.png", dpi=110)
    (out / "report.json").write_text(json.dumps(report, indent=2))
    print(f"wrote {out / 'convergence.png'} and {out / 'report.json'} ({time.time() - t0:.0f} s)")
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
