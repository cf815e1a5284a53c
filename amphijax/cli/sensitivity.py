"""``amphijax sensitivity``: gradients of liftoff distance, time and screen distance."""

import sys
from pathlib import Path

from ._common import fail, phase, print_json, setup_jax, written


def reached(status) -> list[bool]:
    """Whether each of the QUANTITIES (liftoff distance, liftoff time, screen distance) exists for
    a takeoff that ended with ``status``."""
    from ..status import Status

    return [status.lifted_off, status.lifted_off, status is Status.LIFTED_OFF]


def summary(view, v0, values, jac, status, fd=None, changes=None) -> dict:
    """The JSON-able report: status, the stated change of each parameter (with ``changes``), and
    per quantity its value, gradient, elasticity and the effect of each stated change, in file
    units (and the FD check); a quantity the takeoff did not reach is None (no value, no gradient)."""
    from ..sensitivity import QUANTITIES

    out = {"status": status.label, "status_detail": status.describe()}
    if changes is not None:
        out["change"] = {n: float(d) for n, d in zip(view.names, changes)}
    for qi, ((q, _), exists) in enumerate(zip(QUANTITIES, reached(status))):
        if not exists:
            out[q] = None
            continue
        entry = {"value": float(values[qi]), "grad": {n: float(jac[qi, j]) for j, n in enumerate(view.names)}}
        entry["elasticity"] = {n: float(jac[qi, j] * v0[j] / values[qi]) for j, n in enumerate(view.names)}
        if changes is not None:
            entry["effect"] = {n: float(jac[qi, j] * changes[j]) for j, n in enumerate(view.names)}
        if fd is not None:
            entry["fd"] = {n: float(fd[qi, j]) for j, n in enumerate(view.names)}
            entry["rel_err"] = {n: float(abs(jac[qi, j] - fd[qi, j]) / max(abs(fd[qi, j]), 1e-12))
                                for j, n in enumerate(view.names)}
        out[q] = entry
    return out


def cmd_sensitivity(args):
    """Run the command; returns the exit code (1 unless the takeoff lifted off)."""
    setup_jax()

    from ..aircraft import load_aircraft
    from ..design import DesignView
    from ..sensitivity import DEFAULT_DESIGN, QUANTITIES, design_jacobian, finite_difference_jacobian, stated_changes
    from ..status import Status

    ac = load_aircraft(args.aircraft)
    design = DesignView(DEFAULT_DESIGN)
    try:
        changes = stated_changes(ac, design, design.values(ac), dict(args.change or ()))
    except ValueError as err:
        return fail(str(err))
    with phase("design Jacobian (forward-mode AD through the takeoff)"):
        view, v0, values, jac, status = design_jacobian(ac, design.names)
    status = Status(status)
    exists = reached(status)
    fd = None
    if args.check and any(exists):
        with phase("finite-difference check (two takeoffs per parameter)"):
            fd = finite_difference_jacobian(ac, view, v0)
    out = summary(view, v0, values, jac, status, fd, changes)
    if args.out and all(exists):
        from ..plotting import tornado_chart

        Path(args.out).mkdir(parents=True, exist_ok=True)
        with written(Path(args.out) / "tornado.png") as tmp:
            tornado_chart(view, changes, values, jac, QUANTITIES, tmp, ac.name)
    elif args.out:
        print(f"note: no tornado chart in {args.out}: the takeoff ended '{status.label}', its gradients do not "
              "all exist", file=sys.stderr)
    if args.json:
        print_json(out)
        return 0 if status == 0 else 1
    print(f"amphijax sensitivity: {ac.name}   status: {status.label}"
          + (f" ({out['status_detail']})" if out["status_detail"] else ""))
    for qi, (q, unit) in enumerate(QUANTITIES):
        if not exists[qi]:
            print(f"\n{q}: not reached (status {status.label}): no value, no gradient")
            continue
        print(f"\n{q} = {values[qi]:.6g} {unit}")
        print(f"  {'parameter':28s} {'value':>10s} {'gradient':>14s} {'per unit':>12s} {'elasticity':>10s}"
              + (f" {'FD':>14s} {'rel err':>9s}" if fd is not None else ""))
        for j, n in enumerate(view.names):
            line = (f"  {n:28s} {v0[j]:10.4g} {jac[qi, j]:14.6g} {unit + '/' + view.units[j]:>12s} "
                    f"{jac[qi, j] * v0[j] / values[qi]:10.4f}")
            if fd is not None:
                line += f" {fd[qi, j]:14.6g} {out[q]['rel_err'][n]:9.2e}"
            print(line)
    if args.out and all(exists):
        print(f"wrote {Path(args.out) / 'tornado.png'}")
    return 0 if status == 0 else 1


def design_change(text):
    """``--change NAME=D``: (name, change [file units]) (an argparse type)."""
    import argparse
    import math

    name, sep, value = text.partition("=")
    try:
        d = float(value)
    except ValueError:
        d = math.nan
    if not sep or not name or not math.isfinite(d) or d <= 0:
        raise argparse.ArgumentTypeError(f"--change must be NAME=D with D > 0 in the file's unit, got {text!r} "
                                         "(e.g. --change hull.step_x_m=0.2)")
    return name, d
