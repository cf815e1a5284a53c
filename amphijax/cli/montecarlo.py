"""``amphijax montecarlo``: N noisy takeoffs, their statistics, histogram and CRN gradient."""

import argparse
import math
import sys
from pathlib import Path

import numpy as np

from ..montecarlo import SEA_STATES
from ..status import Status
from ._common import (add_sea_arguments, checked, dumps, fail, int_at_least, out_directory, print_json,
                      sea_from_args, sea_summary, setup_jax, written)




def _positive_int(name):
    return int_at_least(name, 1)


def _nonnegative_int(name):
    return int_at_least(name, 0)


#: Most samples of one study: each sample's results (a few hundred bytes) are held in memory
MAX_SAMPLES = 10_000_000
_samples = checked("--samples", int, lambda x: 1 <= x <= MAX_SAMPLES, f"lie in [1, {MAX_SAMPLES:,}]",
                   what="a whole number", note=" (every sample's results are held in memory; run a larger study "
                   "as several runs with different --seed)")
_dvarv = checked("--dvarv", float, lambda x: math.isfinite(x) and 0.0 <= x <= 1.0,
                 "lie in [0, 1] (a variance; the aircraft file's range)")
_rtol = checked("--rtol", float, lambda x: math.isfinite(x) and 1e-12 <= x <= 1e-2, "lie in [1e-12, 1e-2]")
_seed = checked("--seed", int, lambda x: 0 <= x < 2**32, "lie in [0, 2**32)", what="a whole number")
_probability = checked("--unsafe-probability", float, lambda x: 0.0 < x < 1.0, "lie in (0, 1)")
_width = checked("--unsafe-width", float, lambda x: math.isfinite(x) and 0.0 < x <= 1.0,
                 "lie in (0, 1] (at 1 the logistic already smooths across every sample: amphijax.margins)")


def _heights(text):
    """--hs-sweep: comma-separated increasing heights in [0, 15] m."""
    try:
        hs = [float(x) for x in text.split(",")]
    except ValueError:
        raise argparse.ArgumentTypeError(f"--hs-sweep must be comma-separated heights in metres, e.g. "
                                         f"'0,0.25,0.5,1', got {text!r}") from None
    if not hs or any(not (math.isfinite(h) and 0.0 <= h <= 15.0) for h in hs):
        raise argparse.ArgumentTypeError(f"--hs-sweep heights must lie in [0, 15] m, got {text!r}")
    if any(b <= a for a, b in zip(hs, hs[1:])):
        raise argparse.ArgumentTypeError(f"--hs-sweep heights must increase, got {text!r}")
    return hs


def add_parser(subparsers):
    """Register ``amphijax montecarlo`` on an argparse subparsers object."""
    sea = "; ".join(f"{k}: {v[0]}, {v[1]:g}-{v[2]:g} m, dvarv {v[3]:g}" for k, v in SEA_STATES.items())
    m = subparsers.add_parser(
        "montecarlo", help="N takeoffs with visual-cue noise: statistics, status fractions, histogram, gradient",
        description="N takeoffs with independent visual-cue noise and, with a sea (--hs or --sea-state), "
                    "independent realisations of it (sample i uses fold_in(seed, i) for both). The cue-noise "
                    "variance follows the sea: dvarv = 0.02 per metre of Hs unless --dvarv is given. "
                    f"Sea states (WMO code 3700; Hs the band's upper height, Tp = 5.0 √Hs): {sea}.")
    m.add_argument("aircraft", nargs="?", default="ag600-class", help="built-in name or .toml path")
    m.add_argument("--samples", type=_samples, required=True, help="number of takeoffs N")
    m.add_argument("--dvarv", type=_dvarv, help="cue-noise variance [-] (default with a sea: 0.02 per metre of Hs)")
    add_sea_arguments(m)
    m.add_argument("--seed", type=_seed, default=0)
    m.add_argument("--gradient-samples", type=_nonnegative_int("--gradient-samples"), default=None,
                   help="samples for the gradient of the mean liftoff distance (default min(N, 32); 0: none)")
    m.add_argument("--design", default=None,
                   help="comma-separated design parameters for the gradient (default: the sensitivity set)")
    m.add_argument("--unsafe-gradient", action="store_true",
                   help="also the CRN gradient of the smoothed probability of an unsafe takeoff (porpoising, the "
                        "bow under, a bounce; amphijax.margins) over the gradient samples, at its own tolerances "
                        "(amphijax.margins.MARGIN_ACCURACY; --rtol and --lanes do not apply to it); with --out, "
                        "unsafe.csv holds each sample's margins and gradients")
    m.add_argument("--unsafe-width", type=_width, default=None,
                   help="width of the logistic smoothing of the safety margin (default 0.1: 0.1° of the porpoising "
                        "monitor or 5 mm of clearance)")
    m.add_argument("--rtol", type=_rtol, default=None,
                   help="adaptive solve at this relative tolerance (default: amphijax.sweep.SWEEP_ACCURACY, "
                        "constant steps at the noise knots on the water, 1e-3 in the climb)")
    m.add_argument("--lanes", type=_positive_int("--lanes"), default=None,
                   help="takeoffs per compiled call (default min(64, N)); results depend on it in the last bits only")
    s = m.add_argument_group("the limiting sea state (amphijax.sea_limit)")
    s.add_argument("--hs-sweep", type=_heights, default=None, metavar="H1,H2,...",
                   help="run --samples takeoffs at each of these significant wave heights [m] (0: calm; Tp "
                        "5.0 √Hs unless --tp) and report the probability of an unsafe takeoff at each and the "
                        "limiting sea state, where it reaches --unsafe-probability")
    s.add_argument("--unsafe-probability", type=_probability, default=None,
                   help="the probability of an unsafe takeoff that defines the limiting sea state (default 0.1)")
    m.add_argument("--json", action="store_true", help="print one JSON object")
    m.add_argument("--out", type=out_directory(),
                   help="directory for montecarlo.png, samples.csv and montecarlo.json (with --hs-sweep: "
                        "seastate.png, seastates.csv and seastate.json)")
    d = m.add_argument_group("multi-host (jax.distributed, gloo CPU collectives)")
    d.add_argument("--coordinator", help="coordinator address host:port (process 0 listens there)")
    d.add_argument("--num-processes", type=_positive_int("--num-processes"), help="number of processes")
    d.add_argument("--process-id", type=_nonnegative_int("--process-id"), help="this process's index")
    m.set_defaults(func=cmd_montecarlo)
    return m


def _distributed(args):
    """jax.distributed.initialize from --coordinator/--num-processes/--process-id (None: single
    process). Returns an error message or None."""
    given = [args.coordinator is not None, args.num_processes is not None, args.process_id is not None]
    if not any(given):
        return None
    if not all(given):
        return "--coordinator, --num-processes and --process-id go together"
    host, _, port = args.coordinator.rpartition(":")
    if not host or not port.isdigit() or not 0 < int(port) < 65536:
        return f"--coordinator must be host:port, got {args.coordinator!r}"
    if args.process_id >= args.num_processes:
        return f"--process-id must be below --num-processes ({args.num_processes}), got {args.process_id}"
    import jax

    jax.config.update("jax_cpu_collectives_implementation", "gloo")
    jax.distributed.initialize(coordinator_address=args.coordinator, num_processes=args.num_processes,
                               process_id=args.process_id)
    return None


def cmd_montecarlo(args):
    """Run the command; returns the exit code (1 if no sample lifted off, 2 on bad input)."""
    setup_jax()
    err = _distributed(args)
    if err:
        return fail(err)
    import jax

    from ..aircraft import load_aircraft
    from ..design import parameter
    from ..margins import DEFAULT_WIDTH
    from ..montecarlo import DVARV_PER_METRE, INDICATORS, histogram_figure, run_montecarlo, sea_state_dvarv
    from ..options import Accuracy
    from ..sweep import PEAKS, SEA_SWEEP_ACCURACY

    design = None
    if args.design is not None:
        design = tuple(n.strip() for n in args.design.split(",") if n.strip())
        if not design:
            return fail(f"--design: no parameter names in {args.design!r}; give e.g. 'hull.step_x_m,mass.cg_x_m'")
        for n in design:
            try:
                parameter(n)
            except KeyError as err:
                return fail(f"--design: {err.args[0]}")
    ac = load_aircraft(args.aircraft)
    if args.hs_sweep is not None:
        return _sea_state_sweep(ac, args)
    if args.unsafe_probability is not None:
        return fail("--unsafe-probability goes with --hs-sweep")
    if args.unsafe_width is not None and not args.unsafe_gradient:
        return fail("--unsafe-width goes with --unsafe-gradient")
    if args.unsafe_gradient and args.gradient_samples == 0:
        return fail("--unsafe-gradient needs gradient samples: --gradient-samples at least 1 (default min(N, 32))")
    if args.dvarv is None and args.sea_state is None and args.hs is None:
        return fail("give the cue noise or the sea: --dvarv, --sea-state or --hs")
    if args.dvarv is not None and args.sea_state is not None:
        return fail("--sea-state sets the cue noise (dvarv) too: give --dvarv with --hs/--tp instead")
    ac, err = sea_from_args(ac, args)
    if err:
        return fail(err)
    if args.dvarv is not None:
        dvarv = args.dvarv
    elif args.sea_state is not None:
        dvarv = sea_state_dvarv(args.sea_state)
    else:
        dvarv = DVARV_PER_METRE * args.hs
    accuracy = None if args.rtol is None else Accuracy(
        rtol=args.rtol, atol=args.rtol * 1e-2,
        max_steps=Accuracy().max_steps if ac.run.wave_spectrum == "none" else SEA_SWEEP_ACCURACY.max_steps)
    res = run_montecarlo(ac, args.samples, dvarv, seed=args.seed, design=design,
                         gradient_samples=args.gradient_samples, accuracy=accuracy, lanes=args.lanes,
                         progress=None if sys.stderr.isatty() else False, unsafe_gradient=args.unsafe_gradient,
                         unsafe_width=DEFAULT_WIDTH if args.unsafe_width is None else args.unsafe_width)
    lead = jax.process_index() == 0  # in a multi-process run every process has the whole result
    summary = res.summary
    summary["sea"] = sea_summary(ac)
    if args.sea_state is not None:
        summary["sea_state"] = {"code": args.sea_state, "description": SEA_STATES[args.sea_state][0],
                                "wave_height_m": list(SEA_STATES[args.sea_state][1:3])}
    if args.out and lead:
        out = Path(args.out)
        out.mkdir(parents=True, exist_ok=True)
        with written(out / "montecarlo.png") as tmp:
            histogram_figure(res, tmp, title=f"{ac.name} Monte-Carlo takeoffs")
        s = res.samples
        peaks = list(PEAKS) if "peak_normal_load_factor" in summary else []
        cols = ["sample", "status"] + [a for _, a, _, _ in INDICATORS] + ["num_steps"] + peaks
        data = np.column_stack([np.arange(len(s)), s.status] + [getattr(s, a) for _, a, _, _ in INDICATORS]
                               + [s.num_steps] + [getattr(s, a) for a in peaks])
        with written(out / "samples.csv") as tmp:
            np.savetxt(tmp, data, delimiter=",", header=",".join(cols), comments="",
                       fmt=["%d", "%d"] + ["%.17g"] * len(INDICATORS) + ["%d"] + ["%.17g"] * len(peaks))  # round-trips
        with written(out / "montecarlo.json") as tmp:
            tmp.write_text(dumps(summary, indent=2))
        if "unsafe" in res.extra:
            _write_unsafe_csv(out / "unsafe.csv", res.extra["unsafe"])
    ok_fraction = summary["status_fractions"][Status.LIFTED_OFF.label]
    if args.json:
        print_json(summary)
        return 0 if ok_fraction > 0 else 1
    print(f"amphijax montecarlo: {ac.name}   N = {args.samples}   dvarv = {dvarv:g}"
          + (f" (sea state {args.sea_state}: {SEA_STATES[args.sea_state][0]})" if args.sea_state is not None else "")
          + (f"   sea: {summary['sea']['spectrum']} Hs {summary['sea']['hs_m']:g} m Tp {summary['sea']['tp_s']:.3g} s"
             if summary["sea"] else "")
          + f"   seed {args.seed}   {summary['seconds']:.1f} s on {summary['devices']} device(s)")
    print(f"{'indicator':24s} {'mean':>10s} {'std':>9s} {'P5':>10s} {'P50':>10s} {'P95':>10s}  unit  (n lifted off)")
    for name, st in summary["indicators"].items():
        print(f"{name:24s} {st['mean']:10.5g} {st['std']:9.3g} {st['p5']:10.5g} {st['p50']:10.5g} {st['p95']:10.5g}"
              f"  {st['unit']:4s}  ({st['n']})")
    print("status: " + ", ".join(f"{k} {v:.1%}" for k, v in summary["status_fractions"].items() if v > 0))
    for where, st in summary.get("peak_normal_load_factor", {}).items():
        if st["n"]:
            print(f"peak normal load factor at the {'CG' if where == 'cg' else 'seat'}: mean {st['mean']:.3g} g, "
                  f"P95 {st['p95']:.3g} g, max {st['max']:.3g} g (every run, n {st['n']})")
    g = summary.get("gradient")
    if g:
        _print_gradient(f"d(mean liftoff distance)/d(design), common random numbers, {g['used']} of {g['samples']} "
                        f"samples (rtol {g['rtol']:g}): mean {g['mean_liftoff_distance_m']:.5g} m", g, "m")
    u = summary.get("unsafe_gradient")
    if u:
        _print_gradient(f"d(smoothed P(unsafe))/d(design), common random numbers, {u['used']} of {u['samples']} "
                        f"samples (logistic width {u['width']:g}): smoothed P {u['smoothed_probability']:.3g}, "
                        f"positive margins {u['positive_margin_share']:.1%}", u, "1")
    if args.out and lead:
        also = ", unsafe.csv" if "unsafe" in res.extra else ""
        print(f"wrote {Path(args.out) / 'montecarlo.png'}, samples.csv{also} and montecarlo.json")
    return 0 if ok_fraction > 0 else 1


def _print_gradient(title, g, quantity_unit):
    """A gradient's table: each parameter's value, mean gradient and standard error, per unit."""
    print("\n" + title)
    print(f"  {'parameter':28s} {'value':>10s} {'gradient':>13s} {'std error':>11s}  unit")
    for n, p in g["parameters"].items():
        print(f"  {n:28s} {p['value']:10.4g} {p['gradient']:13.6g} {p['standard_error']:11.3g}  "
              f"{quantity_unit}/{p['unit']}")


def _write_unsafe_csv(path, u):
    """``unsafe.csv``: per gradient sample its status (of the margins' solve), margin and parts,
    smoothed indicator and gradient per design parameter (per file unit)."""
    from ..margins import PARTS

    cols = (["sample", "status", "margin"] + [f"margin_{p}" for p in PARTS] + ["smoothed"]
            + [f"d_smoothed/d_{n}" for n in u["view"].names])
    data = np.column_stack([np.arange(u["margin"].size), u["status"], u["margin"]]
                           + [u[f"margin_{p}"] for p in PARTS] + [u["smoothed"], u["gradient"]])
    with written(path) as tmp:
        np.savetxt(tmp, data, delimiter=",", header=",".join(cols), comments="",
                   fmt=["%d", "%d"] + ["%.17g"] * (data.shape[1] - 2))


def _sea_state_sweep(ac, args):
    """``--hs-sweep``: the limiting sea state (amphijax.sea_limit); exit 0 when the calmest
    height has a takeoff that reached the screen height, 1 otherwise, 2 on bad input."""
    import jax

    from ..options import Accuracy
    from ..sea_limit import DEFAULT_PROBABILITY, limit_text, sea_state_figure, sea_state_sweep
    from ..sweep import SEA_SWEEP_ACCURACY

    for flag, given, why in (("--hs", args.hs, "--hs-sweep gives the heights"),
                             ("--sea-state", args.sea_state, "--hs-sweep gives the heights"),
                             ("--design", args.design, "no gradient is computed"),
                             ("--unsafe-width", args.unsafe_width, "no gradient is computed")):
        if given is not None:
            return fail(f"{flag} does not go with --hs-sweep ({why})")
    if args.gradient_samples:
        return fail("--gradient-samples does not go with --hs-sweep (no gradient is computed)")
    if args.unsafe_gradient:
        return fail("--unsafe-gradient does not go with --hs-sweep (no gradient is computed)")
    if args.gamma is not None and (args.spectrum or "jonswap") != "jonswap":
        return fail(f"--gamma is the JONSWAP peak enhancement; it does not go with --spectrum {args.spectrum}")
    probability = DEFAULT_PROBABILITY if args.unsafe_probability is None else args.unsafe_probability
    accuracy = None if args.rtol is None else Accuracy(rtol=args.rtol, atol=args.rtol * 1e-2,
                                                       max_steps=SEA_SWEEP_ACCURACY.max_steps)
    try:
        res = sea_state_sweep(ac, args.hs_sweep, args.samples, probability=probability, seed=args.seed,
                              spectrum=args.spectrum or "jonswap", tp=args.tp, gamma=args.gamma,
                              heading_deg=180.0 if args.heading_deg is None else args.heading_deg, dvarv=args.dvarv,
                              accuracy=accuracy, lanes=args.lanes, progress=None if sys.stderr.isatty() else False)
    except ValueError as err:  # a --tp the heights' seas refuse
        return fail(str(err))
    s = res.summary
    code = 0 if s["points"][0]["status_fractions"][Status.LIFTED_OFF.label] > 0 else 1
    if args.out and jax.process_index() == 0:
        out = Path(args.out)
        out.mkdir(parents=True, exist_ok=True)
        cols = ["hs_m", "tp_s", "dvarv", "samples", "unsafe", "resolved", "unresolved", "unsafe_probability",
                "wilson95_low", "wilson95_high", "liftoff_distance_mean_m", "liftoff_distance_std_m",
                "peak_nz_cg_p95", "peak_nz_seat_p95"]
        rows = [[p["hs_m"], np.nan if p["tp_s"] is None else p["tp_s"], p["dvarv"], p["samples"], p["unsafe"],
                 p["resolved"], p["unresolved"], np.nan if p["unsafe_probability"] is None else p["unsafe_probability"],
                 *p["wilson95"], p["liftoff_distance_m"]["mean"], p["liftoff_distance_m"]["std"],
                 *[p["peak_normal_load_factor"][w].get("p95", np.nan) for w in ("cg", "seat")]] for p in s["points"]]
        with written(out / "seastates.csv") as tmp:
            np.savetxt(tmp, np.array(rows, dtype=float), delimiter=",", header=",".join(cols), comments="",
                       fmt="%.17g")
        with written(out / "seastate.json") as tmp:
            tmp.write_text(dumps(s, indent=2))
        with written(out / "seastate.png") as tmp:  # last: the numbers are written whatever the figure does
            sea_state_figure(res, tmp)
    if args.json:
        print_json(s)
        return code
    print(f"amphijax montecarlo --hs-sweep: {ac.name}   N = {args.samples} per height (calm water without cue "
          f"noise: one run)   {s['spectrum']}, heading "
          f"{s['heading_deg']:g}°   seed {args.seed}")
    print(f"{'Hs [m]':>7s} {'Tp [s]':>7s} {'unsafe':>8s} {'Wilson 95 %':>16s} {'liftoff distance [m]':>22s} "
          f"{'peak n CG/seat, P95 [g]':>24s}  statuses")
    for p in s["points"]:
        pr = "-" if p["unsafe_probability"] is None else f"{p['unsafe_probability']:.1%}"
        d = p["liftoff_distance_m"]
        dist = f"{d['mean']:.1f} ± {d['std']:.1f}" if d["n"] else "-"
        tp = "-" if p["tp_s"] is None else f"{p['tp_s']:.2f}"
        fr = ", ".join(f"{k} {v:.0%}" for k, v in p["status_fractions"].items() if v > 0)
        pk = p["peak_normal_load_factor"]
        peak = "/".join("-" if not pk[w]["n"] else f"{pk[w]['p95']:.2f}" for w in ("cg", "seat"))
        print(f"{p['hs_m']:7.3g} {tp:>7s} {pr:>8s} {p['wilson95'][0]:7.1%}-{p['wilson95'][1]:<7.1%} {dist:>22s} "
              f"{peak:>24s}  {fr}")
    print(f"limiting sea state (P(unsafe) = {probability:.0%}): {limit_text(s)}")
    if args.out and jax.process_index() == 0:
        print(f"wrote {Path(args.out) / 'seastate.png'}, seastates.csv and seastate.json")
    return code
