"""Throughput: complete noisy takeoffs per second against batch size, float32 and float64.

Every takeoff runs from the start of the water run to the screen height with visual-cue noise
(dvarv 0.05, sea state 4; sample i uses fold_in(key(0), i)), histories off, through
amphijax.sweep with its default accuracy (SWEEP_ACCURACY: constant Tsit5 steps at the 20 Hz
cue-noise knots). Batch sizes 1, 64, 1024 and 10000;
the compile time is measured apart (first call minus a warm call of the same shape), every
timing below is warm. Each dtype runs in its own processes (float32 needs jax_enable_x64 off).

How the cores are used: AMPHIJAX_BENCH_PROCESSES processes (default: one per core), joined by
jax.distributed over loopback (gloo), each with one CPU device whose XLA thread pool is created
with a single thread. On this kind of machine that beats one process with a device per core:
XLA's CPU runtime splits every solver step of a block across its pool threads at a loss (one
process on two cores: 20 ms per takeoff; on one core: 16 ms), and all devices of a process
share that pool. AMPHIJAX_BENCH_PROCESSES=1 runs one process with AMPHIJAX_BENCH_DEVICES
forced devices (default 2) instead.

float32 is used for the headline only where it is valid: its lifted-off fraction within 1 % of
float64's and its mean liftoff distance within 4 standard errors (different dtypes draw
different noise from the same key, so only the statistics can be compared).

Writes benchmarks/results/throughput.json.
"""

import json
import os
import subprocess
import sys
import time
from pathlib import Path

HERE = Path(__file__).resolve().parent
BATCHES = (1, 64, 1024, 10000)
DVARV = 0.05


def worker(dtype, batches, processes=1, process_id=0, coordinator=None):
    if processes > 1:  # a one-thread XLA pool: restrict the affinity while the client is made
        cores = os.sched_getaffinity(0)
        os.sched_setaffinity(0, {sorted(cores)[process_id % len(cores)]})
    import jax

    jax.config.update("jax_enable_x64", dtype == "float64")
    if os.environ.get("JAX_COMPILATION_CACHE_DIR"):
        jax.config.update("jax_compilation_cache_dir", os.environ["JAX_COMPILATION_CACHE_DIR"])
    if processes > 1:
        jax.config.update("jax_cpu_collectives_implementation", "gloo")
        jax.distributed.initialize(coordinator_address=coordinator, num_processes=processes, process_id=process_id)
        jax.devices()
        os.sched_setaffinity(0, cores)
    else:
        jax.config.update("jax_num_cpu_devices", int(os.environ.get("AMPHIJAX_BENCH_DEVICES", "2")))

    import amphijax
    from amphijax.montecarlo import with_dvarv
    from amphijax.sweep import DEFAULT_LANES, SWEEP_ACCURACY, sample_keys, sweep

    ac = with_dvarv(amphijax.load_aircraft("ag600-class"), DVARV)
    nmax = max(batches)
    keys = sample_keys(0, nmax)
    ndev = len(jax.devices())
    rows = []
    compile_s = {}
    for b in batches:
        lanes = min(DEFAULT_LANES, b)
        if lanes not in compile_s:  # compile apart: first call minus a warm call, one block per device
            t = time.perf_counter()
            sweep(ac, keys=keys[:lanes * ndev], lanes=lanes, progress=False)
            first = time.perf_counter() - t
            t = time.perf_counter()
            sweep(ac, keys=keys[:lanes * ndev], lanes=lanes, progress=False)
            warm = time.perf_counter() - t
            compile_s[lanes] = first - warm
        repeat = 3 if b <= 64 else 1
        best, res = float("inf"), None
        for _ in range(repeat):
            t = time.perf_counter()
            res = sweep(ac, keys=keys[:b], lanes=lanes, progress=False)
            best = min(best, time.perf_counter() - t)
        ok = res.ok
        rows.append({
            "batch": b, "lanes": lanes, "seconds": best, "takeoffs_per_second": b / best,
            "ms_per_takeoff": 1e3 * best / b, "lifted_off_fraction": float(ok.mean()),
            "status_fractions": res.fractions(), "mean_steps": float(res.num_steps.mean()),
            "mean_liftoff_distance_m": float(res.liftoff_distance[ok].mean()) if ok.any() else float("nan"),
            "std_liftoff_distance_m": float(res.liftoff_distance[ok].std(ddof=1)) if ok.sum() > 1 else float("nan"),
        })
        if jax.process_index() == 0:
            print(f"  [{dtype}] batch {b:6d}: {best:8.2f} s, {b / best:8.1f} takeoffs/s, lifted off {ok.mean():.1%}",
                  file=sys.stderr, flush=True)
    return {"dtype": dtype, "devices": ndev, "processes": jax.process_count(), "rtol": SWEEP_ACCURACY.rtol,
            "atol": SWEEP_ACCURACY.atol, "fixed_step": SWEEP_ACCURACY.fixed_step,
            "compile_seconds": {str(k): v for k, v in compile_s.items()}, "rows": rows}


def _free_port():
    import socket

    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def _valid_float32(f32, f64):
    a, b = f32["rows"][-1], f64["rows"][-1]
    if abs(a["lifted_off_fraction"] - b["lifted_off_fraction"]) > 0.01 or a["lifted_off_fraction"] == 0:
        return False, "lifted-off fraction differs from float64 by more than 1 %"
    n = a["batch"]
    se = ((a["std_liftoff_distance_m"] ** 2 + b["std_liftoff_distance_m"] ** 2) / n) ** 0.5
    if abs(a["mean_liftoff_distance_m"] - b["mean_liftoff_distance_m"]) > 4 * se:
        return False, "mean liftoff distance differs from float64 by more than 4 standard errors"
    return True, "statistics agree with float64"


def main(batches=BATCHES):
    sys.path.insert(0, str(HERE))
    from _common import save

    out = {}
    nproc = int(os.environ.get("AMPHIJAX_BENCH_PROCESSES", str(len(os.sched_getaffinity(0)))))
    for dtype in ("float64", "float32"):
        cmd = [sys.executable, str(Path(__file__).resolve()), "--worker", dtype, ",".join(map(str, batches))]
        if nproc > 1:
            addr = f"127.0.0.1:{_free_port()}"
            procs = [subprocess.Popen(cmd + [str(nproc), str(i), addr], stdout=subprocess.PIPE, text=True)
                     for i in range(nproc)]
            outs = [p.communicate()[0] for p in procs]
            if any(p.returncode for p in procs):
                raise RuntimeError(f"throughput worker failed ({dtype})")
            text = outs[0]
        else:
            text = subprocess.run(cmd, stdout=subprocess.PIPE, text=True, check=True).stdout
        out[dtype] = json.loads(text.strip().splitlines()[-1])
    print(f"\n{'dtype':8s} {'batch':>6s} {'seconds':>9s} {'takeoffs/s':>11s} {'ms/takeoff':>11s} {'lifted off':>10s} "
          f"{'steps':>6s}")
    for dtype, r in out.items():
        for row in r["rows"]:
            print(f"{dtype:8s} {row['batch']:6d} {row['seconds']:9.2f} {row['takeoffs_per_second']:11.1f} "
                  f"{row['ms_per_takeoff']:11.2f} {row['lifted_off_fraction']:10.1%} {row['mean_steps']:6.0f}")
        print(f"{dtype:8s} compile {', '.join(f'lanes {k}: {v:.1f} s' for k, v in r['compile_seconds'].items())}")
    ok32, why = _valid_float32(out["float32"], out["float64"])
    head = "float32" if ok32 and out["float32"]["rows"][-1]["seconds"] < out["float64"]["rows"][-1]["seconds"] else "float64"
    last = out[head]["rows"][-1]
    lanes = str(last["lanes"])
    print(f"\nfloat32 {'valid' if ok32 else 'NOT valid'}: {why}")
    print(f"headline ({head}, {out[head]['processes']} process(es), {out[head]['devices']} devices): {last['batch']} noisy takeoffs to the screen in "
          f"{last['seconds']:.1f} s warm ({last['takeoffs_per_second']:.0f}/s); compile {out[head]['compile_seconds'][lanes]:.1f} s")
    return save("throughput", {
        "seconds_for_10000": last["seconds"] * 10000 / last["batch"], "takeoffs_per_second": last["takeoffs_per_second"],
        "compile_seconds": out[head]["compile_seconds"][lanes], "headline_dtype": head,
        "float32_valid": ok32, "float32_check": why, "dvarv": DVARV, "results": out,
    })


if __name__ == "__main__":
    if len(sys.argv) > 1 and sys.argv[1] == "--worker":
        extra = sys.argv[4:]
        res = worker(sys.argv[2], tuple(int(x) for x in sys.argv[3].split(",")),
                     *((int(extra[0]), int(extra[1]), extra[2]) if extra else ()))
        print(json.dumps(res))
    else:
        quick = "--quick" in sys.argv
        main((1, 64, 256) if quick else BATCHES)
