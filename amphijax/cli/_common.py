"""What every command shares: JAX set-up, argument parsers, the error line."""

import argparse
import math
import os
import sys
from pathlib import Path


def setup_jax():
    """float64 and the persistent compilation cache (``JAX_COMPILATION_CACHE_DIR`` or
    ``~/.cache/amphijax/jax``); returns the jax module."""
    import jax

    jax.config.update("jax_enable_x64", True)
    cache = os.environ.get("JAX_COMPILATION_CACHE_DIR") or str(Path.home() / ".cache" / "amphijax" / "jax")
    jax.config.update("jax_compilation_cache_dir", cache)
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


def finite_positive(name):
    """An argparse type: a finite number > 0."""
    return checked(name, float, lambda x: math.isfinite(x) and x > 0, "be a finite number > 0")


def finite(name):
    """An argparse type: a finite number."""
    return checked(name, float, math.isfinite, "be finite")


def int_at_least(name, lowest):
    """An argparse type: a whole number >= ``lowest``."""
    return checked(name, int, lambda x: x >= lowest, f"be >= {lowest}", what="a whole number")
