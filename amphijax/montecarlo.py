"""Monte-Carlo takeoffs: N runs with independent visual-cue noise, their statistics, and the
gradient of the mean liftoff distance with respect to the design at fixed noise.

Sample *i* uses the key ``fold_in(key(seed), i)`` (:func:`amphijax.sweep.sample_keys`), so a
sample's noise, and with :func:`amphijax.sweep.sweep`'s fixed-width blocks its result to the
last bit, depend only on (seed, i), never on the batch size, the chunking or the devices.

Sea state
---------
amphijax's water is calm: the sea state enters only through the pilot's visual-cue noise
(:func:`amphijax.pilot.cue_input`: the pitch and pitch-rate cues are multiplied by 1 + n,
n ~ N(0, dvarv) clipped smoothly at ±2 dvarv), standing for a pilot judging attitude against a
moving sea surface. No wave loads act on the hull. The wave-height bands are the WMO sea-state
code (WMO No. 306, Manual on Codes, code table 3700, "State of the sea"); the mapping to dvarv is
amphijax's own choice, not from a source: dvarv = 0.02 per metre of the band's upper wave
height, so that sea state 4 (waves to 2.5 m, near the 2 m often quoted for large amphibians)
gives dvarv = 0.05, a cue error clipped at ±10 %. Codes 7-9 (waves above 6 m) are beyond any
flying boat's takeoff limits and are refused.
"""

from __future__ import annotations

import argparse
import json
import math
import sys
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

#: WMO code 3700: (description, lowest and highest wave height [m], dvarv [-]).
SEA_STATES = {
    0: ("calm (glassy)", 0.0, 0.0, 0.0),
    1: ("calm (rippled)", 0.0, 0.1, 0.002),
    2: ("smooth (wavelets)", 0.1, 0.5, 0.01),
    3: ("slight", 0.5, 1.25, 0.025),
    4: ("moderate", 1.25, 2.5, 0.05),
    5: ("rough", 2.5, 4.0, 0.08),
    6: ("very rough", 4.0, 6.0, 0.12),
}
DVARV_PER_METRE = 0.02

#: The indicators summarised: (name in the output, SweepResult field, unit, scale from SI).
INDICATORS = (
    ("liftoff_time_s", "liftoff_time", "s", 1.0),
    ("liftoff_distance_m", "liftoff_distance", "m", 1.0),
    ("liftoff_speed_mps", "liftoff_speed", "m/s", 1.0),
    ("liftoff_pitch_deg", "liftoff_pitch", "deg", 180.0 / math.pi),
    ("screen_time_s", "screen_time", "s", 1.0),
    ("screen_distance_m", "screen_distance", "m", 1.0),
    ("screen_speed_mps", "screen_speed", "m/s", 1.0),
)


def sea_state_dvarv(code: int) -> float:
    """dvarv for a WMO sea-state code 0-6 (see the module docstring)."""
    if code not in SEA_STATES:
        raise ValueError(f"sea state must be a WMO code 0-6, got {code} (7-9: waves over 6 m, beyond any flying "
                         "boat's takeoff limits)")
    return SEA_STATES[code][3]


def _gradient_options():
    from .simulate import SolverOptions

    # Tighter than simulate's default (1e-7): reverse mode differentiates the solver's steps,
    # finite differences of the mean also see the adaptive steps move; at rtol 1e-8 the two
    # agree to about 1e-6 relative (tests/test_sweep.py), at 1e-7 only to about 1e-4.
    return SolverOptions(rtol=1e-8, atol=1e-10, history_dt=0.0, max_steps=16384)


GRADIENT_SAMPLES = 32  # default number of samples for the gradient (about 1 s each on one core)


def with_dvarv(aircraft, dvarv):
    import equinox as eqx
    import jax.numpy as jnp

    return eqx.tree_at(lambda a: a.pilot.dvarv, aircraft, jnp.asarray(dvarv, dtype=jnp.result_type(aircraft.pilot.dvarv)))


def statistics(result, indicators=INDICATORS) -> dict:
    """Mean, std, P5, P50, P95 of each indicator over the samples that lifted off and reached the
    screen (status 0); NaN where there are none."""
    ok = result.ok
    out = {}
    for name, attr, unit, scale in indicators:
        x = np.asarray(getattr(result, attr), dtype=float)[ok] * scale
        if x.size == 0:
            out[name] = {k: float("nan") for k in ("mean", "std", "p5", "p50", "p95")} | {"unit": unit, "n": 0}
            continue
        p5, p50, p95 = np.percentile(x, [5, 50, 95])
        out[name] = {"mean": float(np.mean(x)), "std": float(np.std(x, ddof=1)) if x.size > 1 else 0.0,
                     "p5": float(p5), "p50": float(p50), "p95": float(p95), "unit": unit, "n": int(x.size)}
    return out


def _gradient_element(view, options, impl, table_per_element):
    import jax

    from .simulate import rest_wave_table, simulate

    def one(ac, table, key_data, v):
        key = jax.random.wrap_key_data(key_data, impl=impl)

        def distance(u):
            a = view.apply(ac, u)
            r = simulate(a, key=key, table=rest_wave_table(a) if table_per_element else table, options=options)
            return r.liftoff_distance, r.status

        (d, status), g = jax.value_and_grad(distance, has_aux=True)(v)
        return {"distance": d, "status": status, "gradient": g}

    return one


def distance_gradients(aircraft, keys, design, *, options=None, lanes=4, chunk_size=256, devices=None,
                       placement="devices", progress=None):
    """Per-sample liftoff distance and its gradient with respect to ``design`` (names or a
    DesignView) at each sample's fixed noise. Returns (distance [M], status [M], gradient [M, k],
    view, design values, info). Reverse mode through the solve (RecursiveCheckpointAdjoint): the
    memory per lane is large, hence the narrow default ``lanes``.
    """
    import jax

    from .design import DesignView
    from .sweep import map_blocks, table_depends_on

    options = options or _gradient_options()
    view = design if isinstance(design, DesignView) else DesignView(list(design))
    v0 = np.asarray(view.values(aircraft))
    impl = str(jax.random.key_impl(keys))
    per_table = table_depends_on(view.names)
    import equinox as eqx

    from .simulate import rest_wave_table

    table = None if per_table else eqx.filter_jit(rest_wave_table)(aircraft)
    m = int(keys.shape[0])
    key_host = np.asarray(jax.random.key_data(keys))
    v_host = np.broadcast_to(v0, (m, v0.shape[0])).copy()
    arrays, info = map_blocks(
        "distance_gradient", lambda: _gradient_element(view, options, impl, per_table),
        shared=(aircraft, table), per_element=(key_host, v_host), n=m,
        cache_key=(view.names, options, impl, per_table), lanes=lanes, chunk_size=chunk_size, devices=devices,
        placement=placement, progress=progress, desc="gradient")
    return arrays["distance"], arrays["status"].astype(np.int64), arrays["gradient"], view, v0, info


@dataclass
class MonteCarloResult:
    summary: dict  # the JSON-able report
    samples: object  # SweepResult of the forward sweep
    gradients: np.ndarray | None = None  # per-sample d(liftoff distance)/d(design) [M, k]
    gradient_status: np.ndarray | None = None
    extra: dict = field(default_factory=dict)


def run_montecarlo(aircraft, samples: int, dvarv: float, *, seed: int = 0, design=None, gradient_samples=None,
                   options=None, lanes=None, chunk_size=None, devices=None, progress=None) -> MonteCarloResult:
    """N noisy takeoffs (the forward sweep, :data:`amphijax.sweep.SWEEP_OPTIONS` by default),
    their statistics and status fractions, and the CRN gradient of the mean liftoff distance
    over the first ``gradient_samples`` samples (default min(N, 32); 0 skips it) at rtol 1e-8,
    with its standard error over those samples."""
    from .sensitivity import DEFAULT_DESIGN
    from .simulate import STATUS
    from .sweep import DEFAULT_CHUNK, DEFAULT_LANES, SWEEP_OPTIONS, sample_keys, sweep

    if samples < 1:
        raise ValueError(f"samples must be >= 1, got {samples}")
    ac = with_dvarv(aircraft, dvarv)
    keys = sample_keys(seed, samples)
    opts = options or SWEEP_OPTIONS
    res = sweep(ac, keys=keys, options=opts, lanes=lanes or DEFAULT_LANES, chunk_size=chunk_size or DEFAULT_CHUNK,
                devices=devices, progress=progress)
    summary = {
        "aircraft": ac.name, "samples": samples, "seed": seed, "dvarv": float(dvarv),
        "solver": {"rtol": opts.rtol, "atol": opts.atol, "lanes": res.info["lanes"], "dtype": res.info["dtype"]},
        "devices": res.info["devices"], "processes": res.info["processes"], "seconds": res.info["seconds"],
        "status_fractions": res.fractions(),
        "indicators": statistics(res),
    }
    out = MonteCarloResult(summary=summary, samples=res)
    m = min(samples, GRADIENT_SAMPLES) if gradient_samples is None else min(int(gradient_samples), samples)
    if m > 0:
        names = tuple(design) if design else DEFAULT_DESIGN
        d, st, g, view, v0, info = distance_gradients(ac, keys[:m], names, devices=devices, progress=progress)
        ok = st == 0
        n_ok = int(ok.sum())
        mean_g = g[ok].mean(axis=0) if n_ok else np.full(len(names), np.nan)
        se = g[ok].std(axis=0, ddof=1) / math.sqrt(n_ok) if n_ok > 1 else np.full(len(names), np.nan)
        gopt = _gradient_options()
        summary["gradient"] = {
            "quantity": "mean liftoff distance [m] over the gradient samples that lifted off",
            "samples": m, "used": n_ok, "rtol": gopt.rtol, "atol": gopt.atol,
            "mean_liftoff_distance_m": float(d[ok].mean()) if n_ok else float("nan"),
            "seconds": info["seconds"],
            "parameters": {n: {"value": float(v0[j]), "unit": view.units[j], "gradient": float(mean_g[j]),
                               "standard_error": float(se[j])} for j, n in enumerate(view.names)},
            "status_fractions": {STATUS[i]: float(np.mean(st == i)) for i in range(len(STATUS))},
        }
        out.gradients, out.gradient_status = g, st
    return out


def histogram_figure(result: MonteCarloResult, path, title=""):
    """Histograms of liftoff distance, liftoff time, screen distance and liftoff speed."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    res = result.samples
    ok = res.ok
    panels = [("liftoff_distance_m", "liftoff_distance", "liftoff distance [m]", 1.0),
              ("liftoff_time_s", "liftoff_time", "liftoff time [s]", 1.0),
              ("screen_distance_m", "screen_distance", "distance to the screen [m]", 1.0),
              ("liftoff_speed_mps", "liftoff_speed", "liftoff speed [m/s]", 1.0)]
    fig, axes = plt.subplots(2, 2, figsize=(10, 7))
    for ax, (name, attr, label, scale) in zip(axes.flat, panels):
        x = np.asarray(getattr(res, attr), dtype=float)[ok] * scale
        s = result.summary["indicators"][name]
        if x.size:
            ax.hist(x, bins=max(10, min(60, int(np.sqrt(x.size)) * 2)), color="tab:blue", alpha=0.8)
            for q, style in (("p5", ":"), ("p50", "-"), ("p95", ":")):
                ax.axvline(s[q], color="k", ls=style, lw=1)
        ax.set_xlabel(label)
        ax.set_ylabel("samples")
        ax.set_title(f"mean {s['mean']:.4g}, std {s['std']:.3g} (P5/P50/P95 lines)", fontsize=9)
    fr = result.summary["status_fractions"]
    failed = ", ".join(f"{k} {v:.1%}" for k, v in fr.items() if v > 0 and k != "lifted off") or "none"
    fig.suptitle(f"{title}\nN = {len(res)}, dvarv = {result.summary['dvarv']:g}; lifted off "
                 f"{fr['lifted off']:.1%}; other statuses: {failed}", fontsize=10)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


# ----------------------------------------------------------------------------------------- CLI


def _int_at_least(name, lowest):
    def parse(text):
        try:
            x = int(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"{name} must be a whole number, got {text!r}") from None
        if x < lowest:
            raise argparse.ArgumentTypeError(f"{name} must be >= {lowest}, got {text!r}")
        return x

    return parse


def _positive_int(name):
    return _int_at_least(name, 1)


def _nonnegative_int(name):
    return _int_at_least(name, 0)


def _dvarv(text):
    try:
        x = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"--dvarv must be a number, got {text!r}") from None
    if not math.isfinite(x) or not 0.0 <= x <= 1.0:
        raise argparse.ArgumentTypeError(f"--dvarv must lie in [0, 1] (a variance; the aircraft file's range), got {text!r}")
    return x


def _sea_state(text):
    try:
        x = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"--sea-state must be a WMO code 0-6, got {text!r}") from None
    if x not in SEA_STATES:
        raise argparse.ArgumentTypeError(f"--sea-state must be a WMO code 0-6, got {text!r} (7-9: waves over 6 m, "
                                         "beyond flying-boat takeoff limits)")
    return x


def _rtol(text):
    try:
        x = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"--rtol must be a number, got {text!r}") from None
    if not math.isfinite(x) or not 1e-12 <= x <= 1e-2:
        raise argparse.ArgumentTypeError(f"--rtol must lie in [1e-12, 1e-2], got {text!r}")
    return x


def _seed(text):
    try:
        x = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"--seed must be a whole number, got {text!r}") from None
    if not 0 <= x < 2**32:
        raise argparse.ArgumentTypeError(f"--seed must lie in [0, 2**32), got {text!r}")
    return x


def add_montecarlo_parser(subparsers):
    """Register ``amphijax montecarlo`` on an argparse subparsers object."""
    sea = "; ".join(f"{k}: {v[0]}, {v[1]:g}-{v[2]:g} m, dvarv {v[3]:g}" for k, v in SEA_STATES.items())
    m = subparsers.add_parser(
        "montecarlo", help="N takeoffs with visual-cue noise: statistics, status fractions, histogram, gradient",
        description="N takeoffs with independent visual-cue noise (sample i uses fold_in(seed, i)). "
                    f"Sea states (WMO code 3700, calm water; only the pilot's cues are noisy): {sea}.")
    m.add_argument("aircraft", nargs="?", default="ag600-class", help="built-in name or .toml path")
    m.add_argument("--samples", type=_positive_int("--samples"), required=True, help="number of takeoffs N")
    noise = m.add_mutually_exclusive_group(required=True)
    noise.add_argument("--dvarv", type=_dvarv, help="cue-noise variance [-]")
    noise.add_argument("--sea-state", type=_sea_state, help="WMO sea-state code 0-6 (mapped to dvarv)")
    m.add_argument("--seed", type=_seed, default=0)
    m.add_argument("--gradient-samples", type=_nonnegative_int("--gradient-samples"), default=None,
                   help="samples for the gradient of the mean liftoff distance (default min(N, 32); 0: none)")
    m.add_argument("--design", default=None,
                   help="comma-separated design parameters for the gradient (default: the sensitivity set)")
    m.add_argument("--rtol", type=_rtol, default=None, help="adaptive solve at this relative tolerance (default: amphijax.sweep.SWEEP_OPTIONS, constant steps at the noise knots on the water, 1e-3 in the climb)")
    m.add_argument("--lanes", type=_positive_int("--lanes"), default=None,
                   help="takeoffs per compiled call (default 64); results depend on it in the last bits only")
    m.add_argument("--json", action="store_true", help="print one JSON object")
    m.add_argument("--out", help="directory for montecarlo.png, samples.csv and montecarlo.json")
    d = m.add_argument_group("multi-host (jax.distributed, gloo CPU collectives)")
    d.add_argument("--coordinator", help="coordinator address host:port (process 0 listens there)")
    d.add_argument("--num-processes", type=_positive_int("--num-processes"), help="number of processes")
    d.add_argument("--process-id", type=_nonnegative_int("--process-id"), help="this process's index")
    m.set_defaults(func=cmd_montecarlo)
    return m


def _fail(message):
    print(f"error: {message}", file=sys.stderr)
    return 2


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
    from .cli import _jax

    _jax()
    err = _distributed(args)
    if err:
        return _fail(err)
    import jax

    from .aircraft import load_aircraft
    from .design import PARAMETERS
    from .simulate import STATUS, SolverOptions

    design = None
    if args.design is not None:
        design = tuple(n.strip() for n in args.design.split(",") if n.strip())
        unknown = [n for n in design if n not in PARAMETERS]
        if not design or unknown:
            return _fail(f"--design: unknown parameter(s) {unknown or [args.design]}; known: {', '.join(sorted(PARAMETERS))}")
    if args.out is not None and Path(args.out).exists() and not Path(args.out).is_dir():
        return _fail(f"--out {args.out} exists and is not a directory")
    ac = load_aircraft(args.aircraft)
    dvarv = args.dvarv if args.dvarv is not None else sea_state_dvarv(args.sea_state)
    options = None if args.rtol is None else SolverOptions(rtol=args.rtol, atol=args.rtol * 1e-2, history_dt=0.0)
    res = run_montecarlo(ac, args.samples, dvarv, seed=args.seed, design=design,
                         gradient_samples=args.gradient_samples, options=options, lanes=args.lanes,
                         progress=None if sys.stderr.isatty() else False)
    lead = jax.process_index() == 0  # in a multi-process run every process has the whole result
    summary = res.summary
    if args.sea_state is not None:
        summary["sea_state"] = {"code": args.sea_state, "description": SEA_STATES[args.sea_state][0],
                                "wave_height_m": list(SEA_STATES[args.sea_state][1:3])}
    if args.out and lead:
        out = Path(args.out)
        out.mkdir(parents=True, exist_ok=True)
        histogram_figure(res, out / "montecarlo.png", title=f"{ac.name} Monte-Carlo takeoffs")
        s = res.samples
        cols = ["sample", "status"] + [a for _, a, _, _ in INDICATORS] + ["num_steps"]
        data = np.column_stack([np.arange(len(s)), s.status] + [getattr(s, a) for _, a, _, _ in INDICATORS]
                               + [s.num_steps])
        np.savetxt(out / "samples.csv", data, delimiter=",", header=",".join(cols), comments="",
                   fmt=["%d", "%d"] + ["%.17g"] * len(INDICATORS) + ["%d"])  # round-trips float64
        (out / "montecarlo.json").write_text(json.dumps(summary, indent=2))
    ok_fraction = summary["status_fractions"]["lifted off"]
    if args.json:
        print(json.dumps(summary))
        return 0 if ok_fraction > 0 else 1
    print(f"amphijax montecarlo: {ac.name}   N = {args.samples}   dvarv = {dvarv:g}"
          + (f" (sea state {args.sea_state}: {SEA_STATES[args.sea_state][0]})" if args.sea_state is not None else "")
          + f"   seed {args.seed}   {summary['seconds']:.1f} s on {summary['devices']} device(s)")
    print(f"{'indicator':24s} {'mean':>10s} {'std':>9s} {'P5':>10s} {'P50':>10s} {'P95':>10s}  unit  (n lifted off)")
    for name, st in summary["indicators"].items():
        print(f"{name:24s} {st['mean']:10.5g} {st['std']:9.3g} {st['p5']:10.5g} {st['p50']:10.5g} {st['p95']:10.5g}"
              f"  {st['unit']:4s}  ({st['n']})")
    print("status: " + ", ".join(f"{k} {v:.1%}" for k, v in summary["status_fractions"].items() if v > 0))
    g = summary.get("gradient")
    if g:
        print(f"\nd(mean liftoff distance)/d(design), common random numbers, {g['used']} of {g['samples']} samples "
              f"(rtol {g['rtol']:g}): mean {g['mean_liftoff_distance_m']:.5g} m")
        print(f"  {'parameter':28s} {'value':>10s} {'gradient':>13s} {'std error':>11s}  unit")
        for n, p in g["parameters"].items():
            print(f"  {n:28s} {p['value']:10.4g} {p['gradient']:13.6g} {p['standard_error']:11.3g}  m/{p['unit']}")
    if args.out and lead:
        print(f"wrote {Path(args.out) / 'montecarlo.png'}, samples.csv and montecarlo.json")
    return 0 if ok_fraction > 0 else 1


def main(argv=None):
    """Standalone entry (until the command is wired into amphijax.cli)."""
    from .validation import InputError

    p = argparse.ArgumentParser(prog="amphijax")
    p.add_argument("--debug", action="store_true")
    sub = p.add_subparsers(dest="command", required=True)
    add_montecarlo_parser(sub)
    args = p.parse_args(argv)
    try:
        return args.func(args)
    except InputError as err:
        if args.debug:
            raise
        print(f"error: {err}", file=sys.stderr)
        return 2


if __name__ == "__main__":
    sys.exit(main())
