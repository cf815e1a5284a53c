"""Michell (1898) thin-ship wave resistance of a hull given by its offsets (paper Eq. 14).

Wang et al. 2020 (Chinese J. Aeronautics 33(12)) Eq. (14) uses Michell's integral, in the form of
Tuck (1989, "The wave resistance formula of J.H. Michell (1898) and its significance ..."):

    R_w = 4ρg²/(πV²) ∫_1^∞ |P + iQ|² λ²/√(λ²−1) dλ,
    P + iQ = ∬ ∂Y/∂x exp(k0 λ² z) exp(i k0 λ x) dx dz,   k0 = g/V²,

Y(x, z) ≥ 0 the half-breadth over the centre-plane, z ≤ 0. With λ = sec ϑ: dλ = sec ϑ tan ϑ dϑ
and √(λ²−1) = tan ϑ, so λ²/√(λ²−1) dλ = sec³ϑ dϑ exactly and

    R_w = 4ρg²/(πV²) ∫_0^{π/2} |P + iQ|²(λ = sec ϑ) sec³ϑ dϑ,

the angle form of D. Read (2009, PhD thesis, U. Maine) as coded in N. Bagazinski's ShipD
``ModifiedMichellCw.py``. Prefactor check: a point source of flux q at depth f gives
ρk0²q²/π ∫ exp(−2k0 f sec²ϑ) sec³ϑ dϑ = Havelock's (1932) 16πρk0²m² ∫ ... with m = q/4π
(tested). Discretisation, exact for the piecewise-linear interpolant of the offsets, so neither
the oscillation of exp(ikx) nor the decay of exp(κz) (k = k0 λ, κ = k0 λ²) needs resolving:

* z: Filon-trapezoid weights, ∫ Y e^{κz} dz = Σ_j W_j Y_j, written with e^{κ z_upper} ≤ 1 and
  a series for κΔz < 1: no overflow or cancellation at any Froude number.
* x: by parts, ∫ ∂Y/∂x e^{ikx} dx = [Y e^{ikx}] − ik ∫ Y e^{ikx} dx; for linear Y this is exact,
  evaluated in the cell form Σ_c (F_{c+1} − F_c) sinc(kΔx_c/2) e^{ik x̄_c}, F_i = ∫ Y_i e^{κz} dz
  (no slope of the offsets is estimated; stable as kΔx → 0). The boundary term [Y e^{ikx}] is
  KEPT: with a transom (Y ≠ 0 at an end) the wetted hull alone carries sources, i.e. the dry
  transom is not closed (as in Read's Pt/Qt terms); it vanishes for closed waterlines.
  ``close_ends=True`` instead closes the body with vertical end walls (drops the term).
* ϑ: Gauss–Legendre in u ∈ [0, 1] with λ = 1 + (λ_max − 1)u²: ϑ ∝ u near ϑ = 0, so the integrand
  is smooth there, and the nodes are near-uniform in λ where e^{ik0λx} oscillates uniformly.
  The tail decays as λ⁻⁵; λ_max = 1 + c_λ√(1 + 1/(k0 T)) truncates it below 1e-6.

Measured accuracy: see ``michell_wave_resistance`` (tests/test_wave.py checks it).
"""

import functools
import math

import jax
import jax.numpy as jnp
import numpy as np
from jaxtyping import Array, Float

MIN_FROUDE = 0.03  # speed is clamped smoothly to Fn ≥ this (k0 L ≤ 1/Fn², ~1100) [-]


@functools.lru_cache(maxsize=16)
def _gauss_legendre_01(n):
    """Gauss–Legendre nodes and weights on [0, 1] (numpy, cached per n)."""
    t, w = np.polynomial.legendre.leggauss(n)
    return 0.5 * (t + 1.0), 0.5 * w


def _exp_hat_weights(u):
    """∫_0^1 s e^{−us} ds and ∫_0^1 (1−s) e^{−us} ds, u ≥ 0 (series below u = 1)."""
    small = u < 1.0
    us = jnp.where(small, 1.0, u)  # double-where: no NaN/inf in the unused branch's gradient
    em = jnp.exp(-us)
    ga = (1.0 - em * (1.0 + us)) / us**2
    gb = (us - 1.0 + em) / us**2
    uz = jnp.where(small, u, 0.0)
    ga_s = gb_s = jnp.zeros_like(u)
    for n in range(17, -1, -1):  # Horner; truncation error < 1/18! ≈ 2e-16 at u = 1
        c = (-1.0) ** n / math.factorial(n)
        ga_s = ga_s * uz + c / (n + 2.0)
        gb_s = gb_s * uz + c / ((n + 1.0) * (n + 2.0))
    return jnp.where(small, ga_s, ga), jnp.where(small, gb_s, gb)


def _amplitude(x, z, y, k, kappa, close_ends):
    """P, Q [m²] at wavenumbers k = k0 λ [1/m], κ = k0 λ² [1/m] (arrays of shape (n,))."""
    dz = jnp.diff(z)
    u = kappa[:, None] * dz[None, :]
    ga, gb = _exp_hat_weights(u)
    e_up = jnp.exp(kappa[:, None] * z[None, 1:])  # ≤ 1: z[1:] ≤ 0
    w_lo, w_up = e_up * dz * ga, e_up * dz * gb
    wz = jnp.pad(w_lo, ((0, 0), (0, 1))) + jnp.pad(w_up, ((0, 0), (1, 0)))  # (n, nz)
    f = wz @ y.T  # F(x_i; ϑ) = ∫ Y(x_i, z) e^{κz} dz, shape (n, nx)
    dx = jnp.diff(x)
    xm = 0.5 * (x[1:] + x[:-1])
    s = jnp.sinc(k[:, None] * dx[None, :] / (2.0 * jnp.pi))  # sin(kΔ/2)/(kΔ/2)
    ph = k[:, None] * xm[None, :]
    ec, es = s * jnp.cos(ph), s * jnp.sin(ph)  # E_c: by parts, Σ_c (F_{c+1} − F_c) E_c
    df = jnp.diff(f, axis=1)
    p = jnp.sum(df * ec, axis=1)
    q = jnp.sum(df * es, axis=1)
    if close_ends:  # jump sources at vertical end walls: + F_0 e^{ikx_0} − F_N e^{ikx_N}
        p = p + f[:, 0] * jnp.cos(k * x[0]) - f[:, -1] * jnp.cos(k * x[-1])
        q = q + f[:, 0] * jnp.sin(k * x[0]) - f[:, -1] * jnp.sin(k * x[-1])
    return p, q


def _clamped_michell(x, z, y, speed, rho, g, n_angle, lambda_span, close_ends, min_froude):
    """Michell R_w [N] at the clamped speed v [m/s]; returns (R_w(v), v)."""
    dtype = jnp.result_type(x, z, y, speed)
    if not jnp.issubdtype(dtype, jnp.floating):
        dtype = jnp.result_type(float)
    x, z, y = (jnp.asarray(a, dtype) for a in (x, z, y))
    speed = jnp.asarray(speed, dtype)
    length = x[-1] - x[0]
    draft = jnp.maximum(z[-1] - z[0], 1e-6 * length)
    v_min = min_froude * jnp.sqrt(g * length)
    width = 0.1 * v_min
    v = v_min + width * jax.nn.softplus((speed - v_min) / width)  # v/V − 1 < 1e-11 at Fn ≥ 0.1
    k0 = g / v**2
    lam_max = 1.0 + lambda_span * jnp.sqrt(1.0 + 1.0 / (k0 * draft))
    u, wu = (jnp.asarray(a, dtype) for a in _gauss_legendre_01(n_angle))
    lam = 1.0 + (lam_max - 1.0) * u**2
    # sec³ϑ dϑ = λ²/√(λ²−1) dλ, dλ = 2(λ_max−1)u du, √(λ²−1) = u√((λ_max−1)(λ+1))
    jac = lam**2 * 2.0 * jnp.sqrt(lam_max - 1.0) / jnp.sqrt(lam + 1.0)
    p, q = _amplitude(x, z, y, k0 * lam, k0 * lam**2, close_ends)
    integral = jnp.sum(wu * jac * (p**2 + q**2))
    return 4.0 * rho * g**2 / (jnp.pi * v**2) * integral, v


def michell_wave_resistance(
    x: Float[Array, " nx"],
    z: Float[Array, " nz"],
    half_breadth: Float[Array, "nx nz"],
    speed: Float[Array, ""],
    *,
    rho: float = 1025.0,
    g: float = 9.80665,
    n_angle: int = 512,
    lambda_span: float = 24.0,
    close_ends: bool = False,
    min_froude: float = MIN_FROUDE,
) -> Float[Array, ""]:
    """Michell's thin-ship wave resistance R_w [N] (Michell 1898; Wang et al. 2020 Eq. 14).

    x: stations [m], increasing; z: waterlines [m], increasing from the keel to 0;
    half_breadth: Y[x_i, z_j] ≥ 0 [m]; speed: V [m/s] (≥ 0). rho [kg/m³], g [m/s²].
    Differentiable in x, z, Y and V; under jit keep n_angle and close_ends static.
    n_angle: Gauss nodes in ϑ; lambda_span: c_λ of the truncation λ_max (module docstring).
    close_ends: close transoms by vertical walls instead of keeping the boundary term.
    V is clamped smoothly from below at Fn = min_froude (softplus) and R_w scaled by
    V²/V_clamped², so R_w → 0 with a finite gradient as V → 0. Computed in the offsets' dtype.

    Measured accuracy (float64; Wigley L/B = 10, B/T = 1.6, vs scipy.quad of the exact integral,
    tests/test_wave.py): the ϑ quadrature (n_angle = 512) is converged to < 5e-5 for Fn ≥ 0.1 and
    < 1e-6 for Fn ≥ 0.15; λ_max truncation < 5e-6 (Fn ≤ 1.5). The offsets (piecewise linear in x and z) add
    a 2nd-order error: < 7e-4 with 81 × 41 offsets and < 2e-4 with 161 × 81 for 0.12 ≤ Fn ≤ 1.5;
    it grows once the wavelength 2πFn²L nears the station spacing (81 stations: 1.5 % at Fn =
    0.07, 8 % at Fn = 0.05), where R_w is negligible. float32 matches float64 to ~1e-6 (R_w) and
    ~3e-5 (dR_w/dV).
    """
    r_w, v = _clamped_michell(
        x, z, half_breadth, speed, rho, g, n_angle, lambda_span, close_ends, min_froude
    )
    return r_w * (speed / v) ** 2


def wave_resistance_coefficient(
    x: Float[Array, " nx"],
    z: Float[Array, " nz"],
    half_breadth: Float[Array, "nx nz"],
    speed: Float[Array, ""],
    wetted_area: Float[Array, ""],
    *,
    rho: float = 1025.0,
    g: float = 9.80665,
    n_angle: int = 512,
    lambda_span: float = 24.0,
    close_ends: bool = False,
    min_froude: float = MIN_FROUDE,
) -> Float[Array, ""]:
    """C_w = R_w / (½ρV²S) [-], S the wetted area [m²]; arguments as michell_wave_resistance.

    Below the speed clamp C_w is held at its value at Fn = min_froude (finite at V = 0).
    """
    r_w, v = _clamped_michell(
        x, z, half_breadth, speed, rho, g, n_angle, lambda_span, close_ends, min_froude
    )
    return r_w / (0.5 * rho * v**2 * wetted_area)


def wigley_offsets(length: float, beam: float, draft: float, nx: int = 81, nz: int = 41):
    """Wigley parabolic hull Y = (B/2)(1 − (2x/L)²)(1 − (z/T)²) on a uniform grid.

    Returns x [m] (nx, from −L/2 to L/2), z [m] (nz, from −T to 0), half_breadth [m] (nx, nz).
    """
    x = jnp.linspace(-0.5, 0.5, nx) * length
    z = jnp.linspace(-1.0, 0.0, nz) * draft
    y = 0.5 * beam * (1.0 - (2.0 * x[:, None] / length) ** 2) * (1.0 - (z[None, :] / draft) ** 2)
    return x, z, y


def wigley_wetted_area(length: float, beam: float, draft: float, n: int = 64) -> Float[Array, ""]:
    """Wetted area S = 2∬√(1 + Y_x² + Y_z²) dx dz of the Wigley hull [m²] (Gauss–Legendre, n²)."""
    t, w = _gauss_legendre_01(n)
    xi, zeta = jnp.asarray(2.0 * t - 1.0), jnp.asarray(-t)  # ξ = 2x/L ∈ [−1, 1], ζ = z/T ∈ [−1, 0]
    xi, zeta = xi[:, None], zeta[None, :]
    y_x = -2.0 * beam / length * xi * (1.0 - zeta**2)
    y_z = -beam / draft * zeta * (1.0 - xi**2)
    ww = jnp.asarray(w)[:, None] * jnp.asarray(w)[None, :]
    return 2.0 * length * draft * jnp.sum(ww * jnp.sqrt(1.0 + y_x**2 + y_z**2))
