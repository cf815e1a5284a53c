"""Multi-host Monte Carlo: two processes over loopback (jax.distributed, gloo CPU collectives)
give every process the whole result, bit for bit the single-process one.

This is the README's two-process example: the same ``montecarlo`` command started twice with
``--coordinator 127.0.0.1:PORT --num-processes 2 --process-id {0,1}``.
"""

import json
import os
import socket
import subprocess
import sys

import jax
import numpy as np
import pytest

import amphijax
from amphijax.montecarlo import run_montecarlo

pytestmark = pytest.mark.slow  # takeoffs in batches: left out of `make check`


def _free_port():
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def _last_json(text):
    # gloo prints its connection lines on stdout; the command's JSON is the last line
    return json.loads(text.strip().splitlines()[-1])


def test_two_processes_over_loopback(tmp_path):
    # the single-process reference. (The two processes compile their own program: its cache key
    # differs from this one's in the computation, the compile options and the device topology,
    # measured from jax's cache-key components, so the cache does not share it.)
    single = run_montecarlo(amphijax.load_aircraft("ag600-class"), 8, 0.05, seed=5, lanes=4, gradient_samples=0,
                            devices=jax.devices()[:1])
    port = _free_port()
    env = {k: v for k, v in os.environ.items() if k != "JAX_NUM_CPU_DEVICES"}  # one device each
    # keep the other XLA flags (the compilation cache's key includes them), drop a device count
    env["XLA_FLAGS"] = " ".join(f for f in env.get("XLA_FLAGS", "").split()
                                if not f.startswith("--xla_force_host_platform_device_count"))
    env["EQX_ON_ERROR"] = "nan"
    common = [sys.executable, "-m", "amphijax.cli", "montecarlo", "--samples", "8", "--dvarv", "0.05",
              "--seed", "5", "--lanes", "4", "--gradient-samples", "0", "--json",
              "--coordinator", f"127.0.0.1:{port}", "--num-processes", "2"]
    procs = [subprocess.Popen(common + ["--process-id", str(i), "--out", str(tmp_path / f"p{i}")], env=env,
                              stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True) for i in range(2)]
    outs = []
    try:
        for p in procs:
            out, err = p.communicate(timeout=600)
            assert p.returncode == 0, err[-3000:]
            outs.append(_last_json(out))
    finally:
        for p in procs:
            if p.poll() is None:
                p.kill()
    a, b = outs
    assert a["processes"] == 2 and a["devices"] == 2
    for s in (a, b):
        s.pop("seconds")
    assert a == b  # every process has the whole result
    assert (tmp_path / "p0" / "samples.csv").exists() and not (tmp_path / "p1").exists()  # process 0 writes
    # bit for bit the single-process run (one device here: a block's result is the same on any)
    csv = np.loadtxt(tmp_path / "p0" / "samples.csv", delimiter=",", skiprows=1)
    s = single.samples
    assert np.array_equal(csv[:, 1], s.status)
    assert np.array_equal(csv[:, 3], s.liftoff_distance)  # %.17g round-trips float64
    assert np.array_equal(csv[:, 7], s.screen_distance)
    assert a["indicators"] == single.summary["indicators"]
    assert a["status_fractions"]["lifted off"] == pytest.approx(1.0)
