"""What every command shares: JAX set-up, argument parsers, the error line."""

import argparse
import contextlib
import math
import os
import sys
from pathlib import Path


#: False after ``amphijax --no-cache``: compile everything afresh, read and write no cache
CACHE_ENABLED = True


def cache_directory() -> Path:
    """Where the commands keep compiled programs: ``JAX_COMPILATION_CACHE_DIR`` if set, else
    ``~/.cache/amphijax/jax``."""
    return Path(os.environ.get("JAX_COMPILATION_CACHE_DIR") or Path.home() / ".cache" / "amphijax" / "jax")


def setup_jax():
    """float64 and JAX's persistent compilation cache in :func:`cache_directory` (off with
    ``amphijax --no-cache``); the first time the directory is made, one stderr line says where it
    is and how to move or disable it. Returns the jax module."""
    import jax

    jax.config.update("jax_enable_x64", True)
    if not CACHE_ENABLED:
        jax.config.update("jax_enable_compilation_cache", False)
        return jax
    cache = cache_directory()
    if not cache.exists():
        print(f"amphijax: compiled programs are cached in {cache} (move it: JAX_COMPILATION_CACHE_DIR=DIR; "
              "disable it: amphijax --no-cache ...)", file=sys.stderr)
    jax.config.update("jax_enable_compilation_cache", True)
    jax.config.update("jax_compilation_cache_dir", str(cache))
    jax.config.update("jax_persistent_cache_min_compile_time_secs", 0.5)
    return jax


def fail(message) -> int:
    """Print ``error: message`` on stderr; return the bad-input exit code 2."""
    print(f"error: {message}", file=sys.stderr)
    return 2


def checked(name, convert, ok, requirement, *, what="a number", note=""):
    """An argparse type: ``convert(text)`` (a ValueError says "NAME must be WHAT"), then
    ``ok(x)`` or "NAME must REQUIREMENT, got TEXT" (+ ``note``)."""
    def parse(text):
        try:
            x = convert(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"{name} must be {what}, got {text!r}") from None
        if not ok(x):
            raise argparse.ArgumentTypeError(f"{name} must {requirement}, got {text!r}{note}")
        return x

    return parse


def finite(name):
    """An argparse type: a finite number."""
    return checked(name, float, math.isfinite, "be finite")


def int_at_least(name, lowest):
    """An argparse type: a whole number >= ``lowest``."""
    return checked(name, int, lambda x: x >= lowest, f"be >= {lowest}", what="a whole number")


def jsonable(x):
    """``x`` for a strict JSON writer: every non-finite float becomes None (JSON null), numpy
    scalars and arrays become Python numbers and lists, recursively through dicts, lists and
    tuples. A quantity that does not exist (NaN: not reached, or a failed solve) is absent, never
    ``NaN`` or ``Infinity``, which are not JSON."""
    import numpy as np

    if isinstance(x, dict):
        return {k: jsonable(v) for k, v in x.items()}
    if isinstance(x, (list, tuple)):
        return [jsonable(v) for v in x]
    if isinstance(x, np.ndarray):
        return jsonable(x.tolist())
    if isinstance(x, np.generic):
        x = x.item()
    if isinstance(x, float) and not math.isfinite(x):
        return None
    return x


def dumps(obj, **kwargs) -> str:
    """Strict JSON text of ``obj`` (:func:`jsonable`; ``allow_nan=False``)."""
    import json

    return json.dumps(jsonable(obj), allow_nan=False, **kwargs)


def print_json(obj) -> None:
    """Print ``obj`` as one line of strict JSON (:func:`dumps`)."""
    print(dumps(obj))


def out_directory(name="--out"):
    """An argparse type for an output directory, checked before any work: an existing path must
    be a directory, and a file must be creatable in it, or for a new path the directory must be
    creatable (both tried, then undone: the files' writer creates the directory, and only the
    process that writes does)."""
    def parse(text):
        import shutil
        import tempfile

        path = Path(text).expanduser()
        if path.exists() and not path.is_dir():
            raise argparse.ArgumentTypeError(f"{name} {text} exists and is not a directory; give a directory")
        first_new = None
        for p in [path, *path.absolute().parents]:
            if p.exists():
                break
            first_new = p
        try:
            path.mkdir(parents=True, exist_ok=True)
            with tempfile.TemporaryFile(dir=path):
                pass
        except OSError as err:
            raise argparse.ArgumentTypeError(f"{name} {text} cannot be written ({err.strerror or err}); "
                                             "give a directory you can write") from None
        finally:
            if first_new is not None and first_new.is_dir():
                shutil.rmtree(first_new, ignore_errors=True)
        return text

    return parse


def in_range(name, lo, hi, unit="", note=""):
    """An argparse type: a finite number in [lo, hi] (``unit`` and ``note`` in the message)."""
    u = f" {unit}" if unit else ""
    return checked(name, float, lambda x: math.isfinite(x) and lo <= x <= hi, f"lie in [{lo:g}, {hi:g}]{u}",
                   note=note)


@contextlib.contextmanager
def written(path):
    """Write a file whole or not at all: yields a temporary name beside ``path`` (same suffix,
    so that writers that read it, such as matplotlib, pick the format), renamed to ``path`` when
    the block succeeds and removed when it does not (an error or Ctrl-C leaves no partial file
    that looks complete)."""
    path = Path(path)
    tmp = path.with_name(f".{path.stem}.part{path.suffix}")
    try:
        yield tmp
        os.replace(tmp, path)
    finally:
        if tmp.exists():
            tmp.unlink()


@contextlib.contextmanager
def phase(label: str, *, interval: float = 0.5):
    """A progress line for a long single step (a compile and solve, a Jacobian): ``label`` and
    the elapsed time, refreshed every ``interval`` [s] on stderr while the step runs; nothing when
    stderr is not a terminal (logs, pipes, CI). Steps made of many parts (a sweep's chunks) have
    their own bar (:func:`amphijax.sweep.sweep`)."""
    if not sys.stderr.isatty():
        yield
        return
    import threading

    from tqdm.auto import tqdm

    bar = tqdm(total=None, desc=label, bar_format="{desc}: {elapsed}", file=sys.stderr, leave=False)
    done = threading.Event()

    def tick():
        while not done.wait(interval):
            bar.refresh()

    thread = threading.Thread(target=tick, daemon=True)
    thread.start()
    try:
        yield
    finally:
        done.set()
        thread.join()
        bar.close()
