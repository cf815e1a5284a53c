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


def finite_positive(name):
    """An argparse type: a finite number > 0."""
    def parse(text):
        try:
            x = float(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"{name} must be a number, got {text!r}") from None
        if not math.isfinite(x) or x <= 0:
            raise argparse.ArgumentTypeError(f"{name} must be a finite number > 0, got {text!r}")
        return x

    return parse


def finite(name):
    """An argparse type: a finite number."""
    def parse(text):
        try:
            x = float(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"{name} must be a number, got {text!r}") from None
        if not math.isfinite(x):
            raise argparse.ArgumentTypeError(f"{name} must be finite, got {text!r}")
        return x

    return parse


def int_at_least(name, lowest):
    """An argparse type: a whole number >= ``lowest``."""
    def parse(text):
        try:
            x = int(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"{name} must be a whole number, got {text!r}") from None
        if x < lowest:
            raise argparse.ArgumentTypeError(f"{name} must be >= {lowest}, got {text!r}")
        return x

    return parse
