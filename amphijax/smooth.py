"""Smoothing primitives: C-infinity stand-ins for max, clip, abs and steps.

Every wet-to-dry switch in amphijax goes through these, so that forces and their gradients stay
finite and continuous (see the JAX FAQ, "gradients contain NaN where using where", for the
double-``where`` pattern used in :func:`safe_sqrt` and :func:`safe_pow`).
"""

import jax
import jax.numpy as jnp


def soft_relu(x, width):
    """Softplus approximation of ``max(x, 0)``: error at most ``width·ln 2`` (at x = 0)."""
    return width * jax.nn.softplus(x / width)


def soft_ramp(x, width):
    """C³ piecewise-polynomial ``max(x, 0)``: exactly 0 for x <= -width, exactly x for x >= width.

    The integral of the quintic smootherstep 6u⁵ − 15u⁴ + 10u³ (Ebert, Musgrave et al.,
    *Texturing and Modeling*, 3rd ed. 2003, §2.1), scaled to [−width, width]:
    2w·u⁴(u² − 3u + 2.5) with u = (x/w + 1)/2, so the slope rises from 0 to 1 with continuous
    first, second and third derivatives. Value at x = 0: 0.15625·width (a softplus of the same
    width gives 0.693·width). Why not a softplus for the hull sections: no exp or log (XLA's CPU
    log1p made the 96-section buoyancy sum 60 % of a solver step; measured 1.65× faster takeoffs
    in float32 and 1.8× in float64), and a section more than ``width`` clear of the water is dry
    to round-off (when its chine height exceeds ``width``), so no buoyancy tail is left on a hull
    in the air. Liftoff distance of the reference takeoff moved by 1.2e-6 m (see
    ``tests/test_takeoff.py::test_draft_smoothing_bias_on_liftoff_distance``).
    """
    u = jnp.clip(0.5 * (x / width + 1.0), 0.0, 1.0)
    u2 = u * u
    inner = 2.0 * width * u2 * u2 * (u2 - 3.0 * u + 2.5)
    return jnp.where(x >= width, x, inner)


def soft_clip(x, lo, hi, width):
    """Smooth ``clip(x, lo, hi)``, flat outside the interval."""
    return lo + soft_relu(x - lo, width) - soft_relu(x - hi, width)


def soft_step(x, width):
    """Smooth Heaviside step, 0 for x << -width, 1 for x >> width."""
    return jax.nn.sigmoid(x / width)


def soft_abs(x, eps):
    """Smooth ``|x|``: sqrt(x² + eps²)."""
    return jnp.sqrt(x * x + eps * eps)


def soft_max(a, b, width):
    """Smooth ``max(a, b)`` (log-sum-exp, overflow-safe)."""
    return width * jnp.logaddexp(a / width, b / width)


def soft_min(a, b, width):
    """Smooth ``min(a, b)``."""
    return -soft_max(-a, -b, width)


def sat(x, limit):
    """Saturation ``limit·tanh(x/limit)`` for actuator and pilot commands."""
    return limit * jnp.tanh(x / limit)


def safe_sqrt(x):
    """``sqrt(max(x, 0))`` with a finite (zero) gradient for x <= 0."""
    pos = x > 0
    xs = jnp.where(pos, x, 1.0)
    return jnp.where(pos, jnp.sqrt(xs), 0.0)


def safe_pow(x, p):
    """``max(x, 0)**p`` with finite gradients at and below zero (p > 0)."""
    pos = x > 0
    xs = jnp.where(pos, x, 1.0)
    return jnp.where(pos, xs**p, 0.0)


def safe_divide(a, b, eps):
    """``a / b`` with the denominator kept at least ``eps`` in magnitude (b >= 0 expected)."""
    return a / soft_max(b, eps, 0.1 * eps)


def hermite_interp(x, xs, ys):
    """C¹ piecewise-cubic interpolation of a table (Catmull-Rom tangents), flat outside it.

    Used for every tabulated law inside the vector field: ``jnp.interp`` is only C⁰, which the
    adaptive integrator (kinks cost step rejections) and the gradients (jumps in the slope) both
    notice.
    """
    xs = jnp.asarray(xs)
    ys = jnp.asarray(ys)
    h = jnp.diff(xs)
    secant = jnp.diff(ys) / h
    inner = (secant[1:] * h[:-1] + secant[:-1] * h[1:]) / (h[1:] + h[:-1])
    slopes = jnp.concatenate([secant[:1], inner, secant[-1:]])
    slopes = slopes.at[0].set(0.0).at[-1].set(0.0)  # flat ends: C¹ continuation outside
    xc = jnp.clip(x, xs[0], xs[-1])
    # compare_all: one vectorised comparison against the (short) table; the default binary-search
    # loop cost 4 % of a batched takeoff on the CPU (measured)
    i = jnp.clip(jnp.searchsorted(xs, xc, side="right", method="compare_all") - 1, 0, xs.shape[0] - 2)
    t = (xc - xs[i]) / h[i]
    h00 = (1 + 2 * t) * (1 - t) ** 2
    h10 = t * (1 - t) ** 2
    h01 = t * t * (3 - 2 * t)
    h11 = t * t * (t - 1)
    return h00 * ys[i] + h10 * h[i] * slopes[i] + h01 * ys[i + 1] + h11 * h[i] * slopes[i + 1]


def smoothstep(x):
    """C¹ ramp from 0 (x <= 0) to 1 (x >= 1): 3x² − 2x³."""
    u = jnp.clip(x, 0.0, 1.0)
    return u * u * (3.0 - 2.0 * u)
