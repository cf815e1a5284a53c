"""``amphijax hydrostatics``: draft and trim at rest."""

import json

from ._common import setup_jax


def cmd_hydrostatics(args):
    """Run the command; returns the exit code (1 if the flotation did not converge)."""
    jax = setup_jax()
    import numpy as np

    from ..aircraft import load_aircraft
    from ..hull import flotation, hydrostatics

    ac = load_aircraft(args.aircraft)
    m = ac.mass
    fl = jax.jit(flotation)(ac.hull, m.mass, m.cg_x, m.cg_z)
    hs = jax.jit(hydrostatics)(ac.hull, m.cg_x, m.cg_z, fl.altitude, fl.pitch)
    out = {
        "aircraft": ac.name,
        "mass_kg": float(m.mass),
        "cg_altitude_m": float(fl.altitude),
        "trim_deg": float(np.degrees(fl.pitch)),
        "draft_at_step_m": float(fl.draft_at_step),
        "immersed_volume_m3": float(hs.volume),
        "buoyancy_over_weight": float(hs.buoyancy / (m.mass * 9.80665)),
        "buoyancy_moment_Nm": float(hs.buoyancy_moment),
        "buoyancy_centre_forward_of_cg_m": float(hs.waterplane_x),
        "beam_m": float(ac.hull.beam),
        "static_beam_loading": float(m.mass / (1025.9 * float(ac.hull.beam) ** 3)),
        "converged": bool(fl.converged),
    }
    if args.json:
        print(json.dumps(out))
        return 0 if out["converged"] else 1
    print(f"Hydrostatics at rest: {ac.name}")
    for k, v in out.items():
        print(f"  {k:34s} {v:.6g}" if isinstance(v, float) else f"  {k:34s} {v}")
    return 0 if out["converged"] else 1
