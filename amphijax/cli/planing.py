"""``amphijax planing``: a steady planing point of a prismatic hull (Savitsky 1964)."""

import math
import sys

from ._common import print_json, setup_jax


def cmd_planing(args):
    """Run the command; returns the exit code (1 if the equilibrium did not converge)."""
    setup_jax()
    import jax
    import jax.numpy as jnp
    import numpy as np

    from ..steady import PlaningCase, planing_modes, solve_planing

    case = PlaningCase(
        speed=jnp.asarray(args.speed), mass=jnp.asarray(args.mass), beam=jnp.asarray(args.beam),
        lcg=jnp.asarray(args.lcg), vcg=jnp.asarray(args.vcg), deadrise=jnp.asarray(np.radians(args.deadrise_deg)),
        thrust_angle=jnp.asarray(np.radians(args.thrust_angle_deg)), thrust_offset=jnp.asarray(args.thrust_offset),
        hull_roughness=jnp.asarray(args.hull_roughness_um * 1e-6),
    )
    p = jax.jit(solve_planing)(case)
    out = {
        "trim_deg": float(np.degrees(p.trim)),
        "lambda": float(p.mean_ratio),
        "keel_wetted_length_m": float(p.keel_wetted_length),
        "chine_wetted_length_m": float(p.chine_wetted_length),
        "resistance_N": float(p.resistance),
        "porpoising_critical_trim_deg": float(np.degrees(p.porpoising_critical_trim)),
    }
    if args.pitch_radius is not None:
        modes = jax.jit(planing_modes)(case, p, jnp.asarray(args.pitch_radius))
        out["pitch_heave_growth_rate_per_s"] = float(modes.growth_rate)
    converged = bool(p.converged)
    if not converged:  # the numbers of a failed equilibrium are not a planing point
        out = {k: None for k in out}
    out["status"] = "converged" if converged else "did not converge"
    if args.json:
        print_json(out)
    elif converged:
        print("Steady planing (Savitsky 1964)")
        for k, v in out.items():
            if k != "status":
                print(f"  {k:30s} {v:.6g}")
        cv = args.speed / math.sqrt(9.80665 * args.beam)
        warn = []
        if not 0.6 <= cv <= 13:
            warn.append(f"C_v = {cv:.2f} outside 0.60-13 (Savitsky's lift law)")
        if not 2 <= out["trim_deg"] <= 15:
            warn.append(f"trim {out['trim_deg']:.2f}° outside 2-15°")
        if out["lambda"] > 4:
            warn.append(f"λ = {out['lambda']:.2f} > 4")
        for w in warn:
            print(f"  warning: {w}: results are extrapolations")
        if out["trim_deg"] > out["porpoising_critical_trim_deg"]:
            print("  warning: trim above the Day-Haag porpoising limit")
        if out.get("pitch_heave_growth_rate_per_s", -1.0) > 0:
            print("  warning: the heave-pitch motion is unstable (porpoising; eigenvalues with added mass)")
    if not converged:
        print("error: the planing equilibrium did not converge (no trim and draft balance this weight and "
              "CG at this speed): check --mass against --speed and --beam, and --lcg", file=sys.stderr)
        return 1
    return 0
