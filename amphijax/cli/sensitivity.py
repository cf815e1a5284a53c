"""``amphijax sensitivity``: gradients of liftoff distance, time and screen distance."""

import json
from pathlib import Path

from ._common import setup_jax


def cmd_sensitivity(args):
    """Run the command; returns the exit code (1 unless the takeoff lifted off)."""
    setup_jax()

    from ..aircraft import load_aircraft
    from ..sensitivity import QUANTITIES, design_jacobian, finite_difference_jacobian
    from ..status import Status

    ac = load_aircraft(args.aircraft)
    view, v0, values, jac, status = design_jacobian(ac)
    fd = finite_difference_jacobian(ac, view, v0) if args.check else None
    out = {}
    for qi, (q, unit) in enumerate(QUANTITIES):
        entry = {"value": float(values[qi]), "grad": {n: float(jac[qi, j]) for j, n in enumerate(view.names)}}
        entry["elasticity"] = {n: float(jac[qi, j] * v0[j] / values[qi]) for j, n in enumerate(view.names)}
        if fd is not None:
            entry["fd"] = {n: float(fd[qi, j]) for j, n in enumerate(view.names)}
            entry["rel_err"] = {n: float(abs(jac[qi, j] - fd[qi, j]) / max(abs(fd[qi, j]), 1e-12))
                                for j, n in enumerate(view.names)}
        out[q] = entry
    if args.out:
        from ..plotting import tornado_chart

        Path(args.out).mkdir(parents=True, exist_ok=True)
        tornado_chart(view, v0, values, jac, QUANTITIES, Path(args.out) / "tornado.png", ac.name)
    if args.json:
        print(json.dumps(out))
        return 0 if status == 0 else 1
    print(f"amphijax sensitivity: {ac.name}   status: {Status(status).label}")
    for qi, (q, unit) in enumerate(QUANTITIES):
        print(f"\n{q} = {values[qi]:.6g} {unit}")
        print(f"  {'parameter':28s} {'value':>10s} {'gradient':>14s} {'per unit':>12s} {'elasticity':>10s}"
              + (f" {'FD':>14s} {'rel err':>9s}" if fd is not None else ""))
        for j, n in enumerate(view.names):
            line = (f"  {n:28s} {v0[j]:10.4g} {jac[qi, j]:14.6g} {unit + '/' + view.units[j]:>12s} "
                    f"{jac[qi, j] * v0[j] / values[qi]:10.4f}")
            if fd is not None:
                line += f" {fd[qi, j]:14.6g} {out[q]['rel_err'][n]:9.2e}"
            print(line)
    return 0 if status == 0 else 1
