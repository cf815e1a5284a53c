"""Planing lift, wave rise, bow correction and pressure centre (Wang et al. 2020, §2.2, §2.4).

Savitsky's empirical laws take trim and deadrise in degrees: they are converted here, inside the
law, never at call sites. Every fractional power is guarded so that values and gradients stay
finite on a dry hull and at zero speed.
"""

import jax.numpy as jnp

from ..constants import G, RHO_WATER
from ..smooth import soft_relu

_LAMBDA_EPS = 1e-3  # λ below which λ^0.5 is replaced by a smooth surrogate [-]


def _smooth_positive(x, eps):
    """x²/√(x² + ε²): ≥ 0, = x − ε²/(2x) + … for x >> ε (unbiased, unlike √(x² + ε²) − ε, which
    is off by ε), zero value and slope at 0, so powers of it stay differentiable."""
    return x * x / jnp.sqrt(x * x + eps * eps)


def wave_rise(mean_ratio):
    """Running wetted length-beam ratio λ1 from the calm-water λ (paper Eq. 5, as reconstructed).

    λ1 = 1.60 λ − 0.30 λ² for λ ≤ 1 and λ + 0.30 above: the branches meet with equal value and
    slope at λ = 1, so the law is C¹ (docs/equations.md Eq. 5, [REC]). Both branches are finite everywhere,
    so a plain ``where`` is safe for gradients.
    """
    lam = mean_ratio
    return jnp.where(lam <= 1.0, 1.60 * lam - 0.30 * lam * lam, lam + 0.30)


def bow_corrected_trim(trim, wetted_keel_length, straight_keel_length, k_bow):
    """Trim corrected for a curved bow, paper Eq. (8) as reconstructed in docs/equations.md.

    θ_b = θ + k_b·(L_s − L_b)/L_s when the keel/water intersection lies on the curved bow
    (L_s > L_b), smoothed with a 1 cm softplus. ``k_bow`` [rad]; lengths [m].
    """
    excess = soft_relu(wetted_keel_length - straight_keel_length, 0.01)
    return trim + k_bow * excess / (wetted_keel_length + 0.01)


def lift_coefficient(mean_ratio, trim, deadrise, beam_froude, *, hydrostatic_term=False):
    """Savitsky's (1964) planing lift coefficient on B², with the deadrise correction.

    C_L0 = τ^1.1 (0.0120 λ^0.5 [+ 0.0055 λ^2.5 / C_v²]) and C_Lβ = C_L0 − 0.0065 β C_L0^0.6,
    τ and β in degrees (Savitsky 1964, Eqs. 14 and 15; paper Eqs. 4, 9, 10). amphijax's takeoff
    counts buoyancy by sections, so it drops the hydrostatic 0.0055 term (docs/equations.md part 1);
    ``hydrostatic_term=True`` keeps it for the steady prismatic equilibrium.
    Arguments: λ [-], trim [rad], deadrise [rad], beam Froude number C_v [-].
    """
    lam = _smooth_positive(mean_ratio, _LAMBDA_EPS)
    tau_deg = jnp.degrees(trim)
    beta_deg = jnp.degrees(deadrise)
    cl0 = tau_deg**1.1 * 0.0120 * jnp.sqrt(lam + 1e-12)
    if hydrostatic_term:
        cv2 = beam_froude * beam_froude + 1e-6
        cl0 = cl0 + tau_deg**1.1 * 0.0055 * lam**2.5 / cv2
    clb = cl0 - 0.0065 * beta_deg * (cl0 + 1e-9) ** 0.6
    # C_Lβ < 0 at tiny λ (below (0.0065 β)^2.5): fade to zero smoothly instead (MODEL Eq. 9 pitfall);
    # the softplus alone leaves a floor of ~1e-5 on a dry hull, so it is faded out for λ → 0 too
    return soft_relu(clb, 2e-5) * jnp.tanh(lam / _LAMBDA_EPS)


def pressure_centre_ratio(mean_ratio, beam_froude):
    """Savitsky's centre of pressure, l_p/(λB), forward of the trailing edge (paper Eq. 16).

    l_p/l = 0.75 − λ²/(5.21 C_v² + 2.39 λ²): 0.75 at high speed, 0.332 hydrostatic limit
    (Savitsky 1964 Eq. 16; Doctors 1985 Eq. 4.41). Written in the form finite at λ = 0.
    """
    lam2 = mean_ratio * mean_ratio
    return 0.75 - lam2 / (5.21 * beam_froude * beam_froude + 2.39 * lam2 + 1e-9)


def porpoising_critical_trim(lift_coefficient_b2, deadrise):
    """Upper stable trim of a prismatic hull, Day & Haag (1952) via Savitsky (1964) Fig. 18 [rad]:
    "combinations of τ and C_L which fall below the limit curves indicate stable operation while
    those above the line indicate the existence of porpoising" (Savitsky 1964).

    Polynomial fits in x = √(C_L/2), C_L = Δ/(½ρV²B²), for β = 0°, 10°, 20° as in OpenPlaning
    (``check_porpoising``), interpolated quadratically in β. Valid for 0.13 ≤ x ≤ 0.30, β ≤ 20°.
    """
    x = jnp.sqrt(jnp.maximum(lift_coefficient_b2, 0.0) / 2.0 + 1e-12)
    t0 = -376.37 * x**3 + 329.74 * x**2 - 38.485 * x + 1.3415
    t10 = -356.05 * x**3 + 314.36 * x**2 - 41.674 * x + 3.5786
    t20 = -254.51 * x**3 + 239.65 * x**2 - 23.936 * x + 3.0195
    b = jnp.degrees(deadrise)
    # Lagrange quadratic through (0, t0), (10, t10), (20, t20)
    tcrit = (
        t0 * (b - 10.0) * (b - 20.0) / 200.0
        - t10 * b * (b - 20.0) / 100.0
        + t20 * b * (b - 10.0) / 200.0
    )
    return jnp.radians(tcrit)


#: Where the Day & Haag chart applies (Savitsky 1964, Fig. 18): x = √(C_L/2) and C_V ≥ 3.
CHART_X = (0.13, 0.30)
CHART_MIN_SPEED_COEFFICIENT = 3.0


def critical_trim_on_chart(water_load, speed, beam, deadrise, g=G, rho=RHO_WATER):
    """Day & Haag's critical trim [deg] (:func:`porpoising_critical_trim`) at each point, NaN
    where the chart does not apply (x = √(C_L/2) outside 0.13-0.30, or C_V < 3). NumPy in and
    out, for charts: ``water_load`` [N], ``speed`` [m/s], ``beam`` [m], ``deadrise`` [rad]."""
    import numpy as np

    speed = np.asarray(speed, dtype=float)
    cl = np.asarray(water_load, dtype=float) / (0.5 * rho * np.maximum(speed, 1e-9) ** 2 * beam**2)
    x = np.sqrt(np.maximum(cl, 0.0) / 2.0)
    chart = (x >= CHART_X[0]) & (x <= CHART_X[1]) & (speed / np.sqrt(g * beam) >= CHART_MIN_SPEED_COEFFICIENT)
    return np.where(chart, np.degrees(np.asarray(porpoising_critical_trim(cl, deadrise))), np.nan)
