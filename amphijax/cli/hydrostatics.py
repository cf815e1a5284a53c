"""``amphijax hydrostatics``: draft and trim at rest."""

import sys

from ._common import print_json, setup_jax


#: Outputs of the flotation solve (absent when it fails)
_OF_THE_EQUILIBRIUM = ("cg_altitude_m", "trim_deg", "draft_at_step_m", "immersed_volume_m3", "buoyancy_over_weight",
                       "buoyancy_moment_Nm", "buoyancy_centre_forward_of_cg_m")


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
    afloat = out["converged"]
    if not afloat:  # a failed flotation's numbers are no equilibrium: absent
        for k in _OF_THE_EQUILIBRIUM:
            out[k] = None
    out["status"] = "afloat" if afloat else "no flotation"
    if args.json:
        print_json(out)
    else:
        print(f"Hydrostatics at rest: {ac.name}   status: {out['status']}")
        for k, v in out.items():
            if k != "status" and v is not None:
                print(f"  {k:34s} {v:.6g}" if isinstance(v, float) else f"  {k:34s} {v}")
    if not afloat:
        print(f"error: no floating equilibrium at rest for {ac.name}: the hull cannot carry "
              f"{out['mass_kg']:.0f} kg at an upright trim, or its CG lies beyond the hull; check [mass] mass_kg "
              "and cg_x_m against the hull's size", file=sys.stderr)
    return 0 if afloat else 1
