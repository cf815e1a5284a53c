"""Many takeoffs at once: :func:`sweep` runs a batch of takeoffs through one ``jit(vmap)``.

The batch is a leading axis over any mix of: cue-noise keys (one aircraft, many noisy runs), a
grid of design values (one aircraft and a :class:`amphijax.design.DesignView`), or a stack of
aircraft (:func:`stack`). Every element is an independent :func:`amphijax.simulate` call: a
failure (no liftoff, porpoising, divergence, NaN) sets that element's status and never touches
its neighbours.

How the work is cut, and why results do not depend on it
--------------------------------------------------------
A plain ``jit(vmap)`` over the whole batch gives results that differ in the last bits with the
batch size, and an SPMD program partitioned over two devices differs from the one-device
program, for two reasons: XLA compiles different programs differently (fusion decides where
multiply-adds contract into FMAs: with ``--xla_cpu_max_isa=AVX``, no FMA, that part goes away),
and under vmap diffrax's event root find iterates until every element of the batch has
converged, so an element's refined event time depends on its companions. ``sweep``
therefore compiles one program of a fixed width, ``lanes`` takeoffs, and feeds the batch
through it in *blocks* of ``lanes`` elements (the last block padded with copies of the last
element, dropped afterwards). Each block is one call of that ``jit(vmap)``. Blocks are dispatched
a *chunk* at a time (``chunk_size`` elements in flight bound the memory; the progress bar counts
them) and spread over the devices:

* ``placement="devices"`` (default): blocks are dealt round-robin to the devices, each running
  the same compiled program (data parallel, like ``pmap``). A block holds the same elements
  whatever the batch is cut into, so element *i* is the same to the last bit whatever the chunk
  size, the number of devices or of processes, and whatever N beyond i's own block.
* ``placement="mesh"``: ``lanes × devices`` elements per call of one SPMD program, the batch
  sharded with a NamedSharding over a one-dimensional ``("batch",)`` mesh with
  ``AxisType.Auto`` (diffrax's event handling does not partition under an Explicit mesh or
  ``shard_map``). Independent of batch and chunk size, but not bit-identical to the one-device
  run (measured: a few 1e-10 relative in liftoff distance).

For a fixed ``lanes``, dtype and :class:`amphijax.options.Accuracy` the "devices" result is reproducible
bit for bit (tests/test_sweep.py, float64); ``lanes`` itself changes the last bits. By default
``lanes`` is min(:data:`DEFAULT_LANES`, N): a batch of 4 takeoffs runs 4 lanes, not 60 padded
copies of its last element (a 4-sample sweep in a sea took 64 lanes' time), so batches of 64 or
more share one width (and one compiled program) and agree to the bit with each other.

Multi-host: after ``jax.distributed.initialize`` every process calls :func:`sweep` with the same
arguments (SPMD); each runs the blocks of its own devices and all get the whole result.
"""

from __future__ import annotations

import math
import os
from dataclasses import dataclass, field, fields

import equinox as eqx
import jax
import jax.numpy as jnp
import numpy as np

from .design import DesignView, moves_hull_at_rest
from .options import Accuracy
from .solve import rest_wave_table, simulate, simulate_with_history
from .status import Status, status_fractions
from .error_mode import scoped

#: Accuracy for large sweeps: with cue noise, constant Tsit5 steps at the 20 Hz
#: noise knots (Accuracy.fixed_step; porpoising is still detected: it is an event of the
#: solve); without noise adaptive at rtol 1e-3. Against rtol 1e-8, on 128 noisy takeoffs
#: (dvarv 0.05, float64) the liftoff distance differs by 2.0e-4 (median) and 9e-4 (90th
#: percentile) relative, the screen distance by 1.0e-4 and 2.7e-4; a few samples with a grazing
#: first water exit move by up to 5 % (the exit shifts to the next bounce), and the mean moves by
#: 0.01 m, far inside its standard error (1.7 m) and the 2.6 % spread the noise itself causes.
#: Adaptive rtol 1e-3 gives the same agreement 1.35x slower. Noise-free takeoffs agree with SciPy
#: at 1e-10 within 5e-4 (benchmarks/peer_scipy.py).
SWEEP_ACCURACY = Accuracy(rtol=1e-3, atol=1e-5, fixed_step=True)
#: Accuracy for sweeps in a sea (``[run] wave_spectrum`` not "none"): adaptive, since the wave
#: loads and the hull's skips off crests need steps well below the noise knots' 0.05 s (constant
#: steps there diverged on 36 of 64 reference takeoffs at Hs 0.5 m, measured before commit 9c57390's
#: heave-damping and liftoff fixes); its agreement with a tight
#: float64 solve is in README.md (waves).
SEA_SWEEP_ACCURACY = Accuracy(rtol=1e-4, atol=1e-6, max_steps=16384)

#: Takeoffs compiled side by side per call. Wider blocks gain little per takeoff on a CPU (1024
#: was about 15 % faster than 64 in one measurement) and make every element of a block wait for
#: its slowest one (a failed takeoff runs to the end time).
DEFAULT_LANES = 64

#: Elements dispatched before the host collects them (bounds memory, paces the progress bar).
DEFAULT_CHUNK = 4096

#: Scalar results per takeoff, in SI units and radians (TakeoffResult's fields).
INDICATORS = ("liftoff_time", "liftoff_distance", "liftoff_speed", "liftoff_pitch", "screen_time",
              "screen_distance", "screen_speed", "max_speed")
#: The peak normal load factors of a takeoff [-] (g; 1 at rest): at the CG and at the pilot's seat
#: (NaN where the aircraft file gives no seat), the largest of the states saved every
#: :data:`PEAK_DT` over the water run and the climb (:func:`amphijax.history.normal_accelerations`).
PEAKS = ("peak_nz_cg", "peak_nz_seat")
#: Spacing of the saved states the peaks are read from [s] (50 Hz). Costs one force evaluation
#: per saved state (about 4,500 for a 60 s water run and the 30 s climb: some 10 % of a takeoff
#: in a sea, nearly doubling a calm one), so sweeps compute the peaks only when asked.
PEAK_DT = 0.02


@dataclass(frozen=True)
class Stacked:
    """A batch of aircraft: the leaves of one :class:`amphijax.Aircraft` tree with a leading axis."""

    tree: object
    size: int


def stack(aircraft_list) -> Stacked:
    """Stack aircraft of one structure (same stations, same static fields) into a batch."""
    aircraft_list = list(aircraft_list)
    if not aircraft_list:
        raise ValueError("stack() needs at least one aircraft")
    treedefs = {jax.tree.structure(a) for a in aircraft_list}
    if len(treedefs) != 1:
        raise ValueError("stack(): the aircraft differ in structure or static fields (names, station "
                         "counts, switches); only numbers may differ across a batch")
    tree = jax.tree.map(lambda *xs: np.stack([np.asarray(x) for x in xs]), *aircraft_list)
    return Stacked(tree=tree, size=len(aircraft_list))


@dataclass
class SweepResult:
    """Per-element results as NumPy arrays of length N (SI units, radians)."""

    status: np.ndarray  # int, the value of an amphijax.Status
    liftoff_time: np.ndarray
    liftoff_distance: np.ndarray
    liftoff_speed: np.ndarray
    liftoff_pitch: np.ndarray
    screen_time: np.ndarray
    screen_distance: np.ndarray
    screen_speed: np.ndarray
    max_speed: np.ndarray
    num_steps: np.ndarray
    peak_nz_cg: np.ndarray  # NaN unless the sweep's outputs asked for it (PEAKS)
    peak_nz_seat: np.ndarray
    info: dict = field(default_factory=dict)  # lanes, devices, blocks, seconds, dtype, options

    def __len__(self):
        return int(self.status.shape[0])

    @property
    def ok(self) -> np.ndarray:
        """Mask of takeoffs that lifted off and reached the screen height."""
        return self.status == Status.LIFTED_OFF

    def fractions(self) -> dict[str, float]:
        """Fraction of the batch in each status (every status listed, zeros included)."""
        return status_fractions(self.status)

    def arrays(self) -> dict[str, np.ndarray]:
        """name -> array of every per-element result."""
        return {f.name: getattr(self, f.name) for f in fields(self) if f.name != "info"}

    def __getitem__(self, index) -> "SweepResult":
        return SweepResult(**{k: v[index] for k, v in self.arrays().items()}, info=dict(self.info))


def sample_keys(seed: int, n: int, start: int = 0):
    """Per-sample keys ``fold_in(key(seed), i)`` for i in [start, start + n): sample i's noise
    depends on (seed, i) only, never on how the batch is cut."""
    base = jax.random.key(int(seed))
    return jax.vmap(lambda i: jax.random.fold_in(base, i))(jnp.arange(start, start + n, dtype=jnp.uint32))


def make_mesh(devices=None):
    """A one-dimensional ``("batch",)`` mesh over ``devices`` (default: every device of every
    process), with ``AxisType.Auto`` (an Explicit mesh fails with diffrax events)."""
    from jax.sharding import AxisType, Mesh

    devices = list(jax.devices() if devices is None else devices)
    return Mesh(np.asarray(devices), ("batch",), axis_types=(AxisType.Auto,))


def _is_key_array(x) -> bool:
    return hasattr(x, "dtype") and jnp.issubdtype(x.dtype, jax.dtypes.prng_key)


class SweepElement(eqx.Module):
    """One takeoff as :func:`sweep` vmaps it: (aircraft, table, key data, design vector) -> dict
    of scalars, the aircraft after the table when it is a batch (``stacked``). A Module of
    static fields, so the compiled block is cached by them."""

    view: DesignView | None
    accuracy: Accuracy
    noisy: bool = eqx.field(static=True)
    impl: str | None = eqx.field(static=True)
    table_per_element: bool = eqx.field(static=True)
    outputs: tuple = eqx.field(static=True)
    stacked: bool = eqx.field(static=True, default=False)

    def __call__(self, first, second, key_data, values):
        """The chosen outputs of one takeoff (see the class docstring for the arguments)."""
        ac, table = (second, first) if self.stacked else (first, second)
        if self.view is not None:
            ac = self.view.apply(ac, values)
        if self.table_per_element:
            table = rest_wave_table(ac)
        key = jax.random.wrap_key_data(key_data, impl=self.impl) if self.noisy else None
        if not any(k in PEAKS for k in self.outputs):
            r = simulate(ac, key=key, table=table, accuracy=self.accuracy)
            return {k: getattr(r, k) for k in self.outputs}
        r, h = simulate_with_history(ac, key=key, table=table, accuracy=self.accuracy, history_dt=PEAK_DT,
                                     history_forces="accelerations")
        reached = jnp.isfinite(h.time)
        peaks = {f"peak_{k}": jnp.max(jnp.where(reached, h.records[k], -jnp.inf)) for k in ("nz_cg", "nz_seat")}
        return {k: peaks[k] if k in PEAKS else getattr(r, k) for k in self.outputs}


@eqx.filter_jit
def _run_block(element, in_axes, sharding, *args):
    """``vmap(element)`` over one block (compiled once per element, axes and sharding)."""
    out = jax.vmap(element, in_axes=in_axes)(*args)
    if sharding is not None:
        out = jax.lax.with_sharding_constraint(out, sharding)
    return out


def _put_tree(tree, put):
    """Apply ``put`` to the array leaves of ``tree`` (None stays None)."""
    if tree is None:
        return None
    dynamic, static = eqx.partition(tree, eqx.is_array)
    return eqx.combine(jax.tree.map(lambda x: put(np.asarray(x)), dynamic), static)


def _global(host, sharding):
    """A global array built from the same host array on every process (each keeps its shards)."""
    return jax.make_array_from_callback(host.shape, sharding, lambda idx: host[idx])


def _to_host(x):
    if not x.is_fully_addressable:
        from jax.experimental import multihost_utils

        return np.asarray(multihost_utils.process_allgather(x, tiled=True))
    return np.asarray(x)


def _gather_blocks(arrays, owned):
    """Multi-host "devices" placement: every process filled the elements of its own devices;
    gather each element from its owner to every process."""
    from jax.experimental import multihost_utils

    who = np.asarray(multihost_utils.process_allgather(owned.astype(np.int32)))  # [processes, n]
    pick = np.argmax(who, axis=0)
    cols = np.arange(owned.shape[0])
    out = {}
    for k, v in arrays.items():
        allv = np.asarray(multihost_utils.process_allgather(v))  # [processes, n, ...]
        out[k] = allv[pick, cols]
    return out


def map_blocks(element, *, shared, per_element, n, lanes=None, chunk_size=DEFAULT_CHUNK,
               devices=None, placement="devices", progress=None, desc="sweep"):
    """Evaluate ``vmap(element)(*shared, *per_element)`` over n elements in fixed-width blocks.

    ``element``: an ``eqx.Module`` called as ``element(*shared, *per_element_rows)`` whose output
    is a dict of arrays; its compiled block is cached by its static fields. ``shared``: a tuple
    of pytrees broadcast to every element (a batched pytree goes in ``per_element`` instead);
    ``per_element``: a tuple of host pytrees with leading axis n. Returns (dict of NumPy arrays
    with leading axis n, info dict). ``lanes``: None is min(DEFAULT_LANES, n). See the module
    docstring for ``lanes``, ``chunk_size``,
    ``devices`` and ``placement``.
    """
    import time

    from jax.sharding import NamedSharding, PartitionSpec as P
    from tqdm.auto import tqdm

    if placement not in ("devices", "mesh"):
        raise ValueError(f"placement must be 'devices' or 'mesh', got {placement!r}")
    if lanes is None:
        lanes = min(DEFAULT_LANES, n)
    if lanes < 1 or chunk_size < 1:
        raise ValueError("lanes and chunk_size must be >= 1")
    devs = list(jax.devices() if devices is None else devices)
    ndev = len(devs)
    me = jax.process_index()
    in_axes = tuple([None] * len(shared) + [0] * len(per_element))
    if placement == "mesh":
        mesh = make_mesh(devs)
        width = lanes * ndev
        batch_sharding = NamedSharding(mesh, P("batch"))
        rep = NamedSharding(mesh, P())
        shared_on = {None: tuple(_put_tree(t, lambda x: _global(x, rep)) for t in shared)}
    else:
        width = lanes
        batch_sharding = None
        local = [d for d in devs if d.process_index == me]
        if not local:
            raise ValueError("none of the given devices belongs to this process")
        shared_on = {d: tuple(_put_tree(t, lambda x, d=d: jax.device_put(x, d)) for t in shared) for d in local}

    def fn(*args):
        return _run_block(element, in_axes, batch_sharding, *args)

    per_chunk = max(1, math.ceil(chunk_size / width))  # blocks per chunk
    n_blocks = math.ceil(n / width)
    n_chunks = math.ceil(n_blocks / per_chunk)
    host = [jax.tree.map(np.asarray, t) for t in per_element]
    if progress is None:
        progress = n_chunks > 1
    bar = tqdm(total=n, unit="takeoff", desc=desc, disable=not progress or me != 0)
    results = None
    owned = np.zeros(n, dtype=bool)
    t0 = time.perf_counter()
    for c in range(n_chunks):
        blocks = range(c * per_chunk, min((c + 1) * per_chunk, n_blocks))
        pending = []
        for b in blocks:
            if placement == "mesh":
                d = None

                def put(x):
                    return _global(x, batch_sharding)
            else:
                d = devs[b % ndev]  # round-robin
                if d.process_index != me:
                    continue  # another process's device

                def put(x, d=d):
                    return jax.device_put(x, d)
            idx = np.minimum(np.arange(b * width, (b + 1) * width), n - 1)  # pad with the last element
            rows = tuple(_put_tree(jax.tree.map(lambda x: x[idx], t), put) for t in host)
            pending.append((b, fn(*shared_on[d], *rows)))
        for b, out in pending:
            lo, hi = b * width, min((b + 1) * width, n)
            out = {k: _to_host(v)[: hi - lo] for k, v in out.items()}
            if results is None:
                results = {k: np.zeros((n,) + v.shape[1:], v.dtype) for k, v in out.items()}
            for k, v in out.items():
                results[k][lo:hi] = v
            owned[lo:hi] = True
        bar.update(min(n, blocks.stop * width) - min(n, blocks.start * width))
    bar.close()
    if jax.process_count() > 1 and placement == "devices":
        if results is None:  # this process owned no block: only the shapes are needed
            idx = np.zeros(width, dtype=np.int64)
            rows = tuple(jax.tree.map(lambda x: x[idx], t) for t in host)
            shapes = jax.eval_shape(fn, *next(iter(shared_on.values())), *rows)
            results = {k: np.zeros((n,) + v.shape[1:], v.dtype) for k, v in shapes.items()}
        results = _gather_blocks(results, owned)
    info = {"n": n, "lanes": lanes, "devices": ndev, "processes": jax.process_count(), "placement": placement,
            "blocks": n_blocks, "chunks": n_chunks, "padded": n_blocks * width - n,
            "seconds": time.perf_counter() - t0}
    return results, info


@scoped
def per_sample_design(make_element, aircraft, keys, design, *, values=None, lanes=4, chunk_size=256, devices=None,
                      placement="devices", progress=None, desc="gradient"):
    """One element per sample key, each at a design vector (for the per-sample gradients of
    :mod:`amphijax.montecarlo` and :mod:`amphijax.margins`): ``make_element(view, key impl,
    table_per_element)`` builds the element, called as (aircraft, table, key data, design vector).

    ``design``: names or a DesignView; ``values``: an [M, k] array of design values per sample
    (file units), None for the aircraft's own. The rest wave table is shared unless the design
    moves the hull at rest. Returns (arrays, view, the aircraft's design values [k], info) of
    :func:`map_blocks`.
    """
    view = design if isinstance(design, DesignView) else DesignView(list(design))
    v0 = np.asarray(view.values(aircraft))
    per_table = moves_hull_at_rest(view.names)
    table = None if per_table else eqx.filter_jit(rest_wave_table)(aircraft)
    m = int(keys.shape[0])
    key_host = np.asarray(jax.random.key_data(keys))
    if values is None:
        v_host = np.broadcast_to(v0, (m, v0.shape[0])).copy()
    else:
        v_host = np.asarray(values, dtype=v0.dtype)
        if v_host.shape != (m, v0.shape[0]):
            raise ValueError(f"values must have shape [{m}, {v0.shape[0]}] (samples, design), got {v_host.shape}")
    element = make_element(view, str(jax.random.key_impl(keys)), per_table)
    arrays, info = map_blocks(element, shared=(aircraft, table), per_element=(key_host, v_host), n=m, lanes=lanes,
                              chunk_size=chunk_size, devices=devices, placement=placement, progress=progress,
                              desc=desc)
    return arrays, view, v0, info


def sweep(
    aircraft,
    *,
    keys=None,
    design: DesignView | list | tuple | None = None,
    values=None,
    table=None,
    accuracy: Accuracy | None = None,
    lanes: int | None = None,
    chunk_size: int = DEFAULT_CHUNK,
    devices=None,
    placement: str = "devices",
    progress: bool | None = None,
    outputs: tuple = INDICATORS + ("status", "num_steps"),
) -> SweepResult:
    """Run N takeoffs, batched, chunked and spread over devices.

    ``aircraft``: one :class:`amphijax.Aircraft`, or a :class:`Stacked` batch from :func:`stack`.
    ``keys``: N PRNG keys (e.g. :func:`sample_keys`) for visual-cue noise with variance
    ``pilot.dvarv``; None runs without noise. ``design`` + ``values``: a DesignView (or a list of
    parameter names) and an [N, k] array of design values in file units, applied to the aircraft
    per element. N is the common leading length of whichever of these are batched.
    ``table``: a Michell wave table to share; by default it is computed once when the hull and
    the mass properties are the same for every element, and per element otherwise.
    ``accuracy``: the solve's accuracy (default :data:`SWEEP_ACCURACY`, and
    :data:`SEA_SWEEP_ACCURACY` for an aircraft with a ``[run]`` sea). ``lanes``:
    takeoffs per compiled call, per device with ``placement="mesh"`` (None: min(DEFAULT_LANES, N));
    results are independent of batch, chunk and device count for a fixed ``lanes`` (module docstring). ``chunk_size``:
    elements in flight at once. ``devices``: the devices to use (default: all, every process).
    ``placement``: "devices" or "mesh" (module docstring). ``progress``: a tqdm bar over chunks
    (default: on when there is more than one chunk).
    ``outputs``: the per-element results to compute (:data:`INDICATORS`, "status",
    "num_steps", and the peak load factors :data:`PEAKS`, which cost a force evaluation every
    :data:`PEAK_DT`); those not asked for are NaN.
    Returns a :class:`SweepResult` of NumPy arrays.
    """
    if os.environ.get("EQX_ON_ERROR", "nan") != "nan":
        import warnings

        warnings.warn("EQX_ON_ERROR is not 'nan': a runtime check failing in one element raises for the whole "
                      "batch instead of setting that element's status", stacklevel=2)
    batched_ac = isinstance(aircraft, Stacked)
    tree = aircraft.tree if batched_ac else aircraft
    if accuracy is None:
        accuracy = SWEEP_ACCURACY if tree.run.wave_spectrum == "none" else SEA_SWEEP_ACCURACY
    view = None
    if design is not None:
        view = design if isinstance(design, DesignView) else DesignView(list(design))
        if values is None:
            raise ValueError("sweep(design=...) needs values, an [N, k] array of design values")
    sizes = {}
    if batched_ac:
        sizes["aircraft"] = aircraft.size
    if keys is not None:
        if not _is_key_array(keys):
            raise TypeError("keys must be a PRNG key array (jax.random.key / sample_keys), got "
                            f"{getattr(keys, 'dtype', type(keys))}")
        if keys.ndim != 1:
            raise ValueError(f"keys must have shape [N], got {keys.shape}")
        sizes["keys"] = int(keys.shape[0])
    if view is not None:
        values = np.asarray(values, dtype=float)
        if values.ndim != 2 or values.shape[1] != len(view.names):
            raise ValueError(f"values must have shape [N, {len(view.names)}] for design {list(view.names)}, "
                             f"got {values.shape}")
        sizes["values"] = int(values.shape[0])
    if not sizes:
        raise ValueError("nothing to sweep over: give keys, design values or a stack of aircraft")
    if len(set(sizes.values())) != 1:
        raise ValueError(f"batch lengths differ: {sizes}")
    n = next(iter(sizes.values()))
    if n == 0:
        raise ValueError("empty batch")

    if batched_ac:
        table_per_element = table is None
        proto = jax.tree.map(lambda x: x[0], tree)
    else:
        proto = tree
        table_per_element = table is None and view is not None and moves_hull_at_rest(view.names)
    if table is None and not table_per_element:
        table = eqx.filter_jit(rest_wave_table)(proto)
    dtype = jnp.result_type(jax.tree.leaves(eqx.filter(proto, eqx.is_inexact_array))[0])
    noisy = keys is not None
    impl = str(jax.random.key_impl(keys)) if noisy else None
    key_host = np.asarray(jax.random.key_data(keys)) if noisy else np.zeros((n, 2), np.uint32)
    val_host = values.astype(dtype) if view is not None else np.zeros((n, 0), dtype)
    element = SweepElement(view=view, accuracy=accuracy, noisy=noisy, impl=impl,
                           table_per_element=table_per_element, outputs=tuple(outputs), stacked=batched_ac)
    if batched_ac:
        shared, per_element = (table,), (tree, key_host, val_host)
    else:
        shared, per_element = (tree, table), (key_host, val_host)
    arrays, info = map_blocks(element, shared=shared, per_element=per_element, n=n, lanes=lanes,
                              chunk_size=chunk_size, devices=devices, placement=placement, progress=progress)
    full = {f.name: arrays.get(f.name, np.full(n, np.nan)) for f in fields(SweepResult) if f.name != "info"}
    full["status"] = np.asarray(full["status"]).astype(np.int64) if "status" in arrays else np.zeros(n, np.int64)
    info.update({"dtype": str(dtype), "rtol": accuracy.rtol, "atol": accuracy.atol, "noisy": noisy,
                 "table_per_element": table_per_element})
    return SweepResult(**full, info=info)
