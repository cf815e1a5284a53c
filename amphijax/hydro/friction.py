"""Friction and viscous-pressure resistance of the planing bottom (paper Eqs. 12-13)."""

import jax.numpy as jnp

from ..constants import NU_WATER
from ..smooth import soft_max, soft_relu

REYNOLDS_FLOOR = 1e5  # smooth lower bound on Re, keeps log10(Re) − 2 away from 0 [-]


def ittc57_friction_coefficient(reynolds):
    """ITTC-1957 model-ship correlation line, C_f = 0.075 / (log10 Re − 2)² (paper Eq. 12).

    Re is floored smoothly at 1e5 (docs/equations.md Eq. 12 pitfall): the line is singular at Re = 100.
    """
    re = REYNOLDS_FLOOR + soft_relu(reynolds - REYNOLDS_FLOOR, 0.05 * REYNOLDS_FLOOR)
    return 0.075 / (jnp.log10(re) - 2.0) ** 2


def roughness_allowance(reynolds, length, hull_roughness):
    """Townsin (1984) roughness allowance, as adopted by the ITTC-1978 performance method.

    ΔC_f = [44((k_s/L)^(1/3) − 10 Re^(−1/3)) + 0.125]·10⁻³, k_s the mean apparent amplitude of
    hull roughness [m] (150 µm is new-ship practice), L the wetted length [m] (floored at 5 cm).
    """
    re = REYNOLDS_FLOOR + soft_relu(reynolds - REYNOLDS_FLOOR, 0.05 * REYNOLDS_FLOOR)
    length = soft_max(length, 0.05, 0.01)
    return (44.0 * ((hull_roughness / length) ** (1.0 / 3.0) - 10.0 * re ** (-1.0 / 3.0)) + 0.125) * 1e-3


def mean_bottom_velocity(speed, mean_ratio, trim, deadrise):
    """Savitsky's (1964) mean bottom velocity V_m, reduced from V by the bottom pressure [m/s].

    V_m = V √(1 − (0.012 τ^1.1 λ^0.5 − 0.0065 β (0.012 λ^0.5 τ^1.1)^0.6) / (λ cos τ)), τ and β
    in degrees (as implemented in OpenPlaning, valid for C_v ≥ 1). The ratio under the root is
    kept in [0.05, 1] smoothly: it diverges as λ → 0, where the wetted area vanishes anyway.
    """
    lam = soft_max(mean_ratio, 0.02, 0.005)
    tau = jnp.degrees(trim)
    beta = jnp.degrees(deadrise)
    cl0 = 0.012 * jnp.sqrt(lam) * tau**1.1
    load = (cl0 - 0.0065 * beta * cl0**0.6) / (lam * jnp.cos(trim))
    return speed * jnp.sqrt(0.05 + soft_relu(0.95 - load, 0.005))


def friction_resistance(
    speed, mean_ratio, trim, deadrise, beam, *, form_factor=0.0, hull_roughness=0.0, nu=NU_WATER, rho
):
    """Friction plus viscous-pressure resistance (1 + k) R_f of the planing bottom [N].

    R_f = ½ρ V² S (C_f + ΔC_f) on the true wetted area S = λB²/cos β with Re = V_m λB/ν
    (Savitsky 1964; paper Eqs. 11-13, ITTC-1957 line, Townsin roughness); viscous pressure via
    the form factor k (paper Eq. 13). Returns (resistance [N], wetted area [m²]).
    """
    area = mean_ratio * beam * beam / jnp.cos(deadrise)
    vm = mean_bottom_velocity(speed, mean_ratio, trim, deadrise)
    length = mean_ratio * beam
    cf = friction_coefficient(vm * length / nu, length, hull_roughness)
    return 0.5 * rho * speed * speed * area * (1.0 + form_factor) * cf, area


def friction_coefficient(reynolds, length, hull_roughness):
    """C_f + ΔC_f: the ITTC-1957 line plus Townsin's allowance (none when k_s = 0) [-]."""
    cf = ittc57_friction_coefficient(reynolds)
    rough = hull_roughness > 0
    ks = jnp.where(rough, hull_roughness, 1e-6)  # double-where: no NaN gradient at k_s = 0
    return cf + jnp.where(rough, roughness_allowance(reynolds, length, ks), 0.0)


def afterbody_friction_resistance(speed, area, length, *, form_factor=0.0, hull_roughness=0.0, nu=NU_WATER, rho):
    """Friction plus viscous-pressure resistance of the wetted afterbody, (1 + k)·½ρV²S_a·C_f [N].

    The paper's friction (Eqs. 11-13) covers the planing forebody, S = λB²/cos β, yet its
    buoyancy by sections (Eq. 1) immerses the afterbody too, through the hump. amphijax gives
    that wetted surface S_a (:func:`amphijax.hull.afterbody_surface`) the same law: ITTC-1957
    line with Townsin's roughness allowance at Re = V L_a/ν and the form factor k. The free-stream
    V is used: Savitsky's V_m reduction belongs to the loaded planing bottom, and amphijax models
    no forebody wake that would slow (or unwet) the afterbody.
    """
    cf = friction_coefficient(speed * length / nu, length, hull_roughness)
    return 0.5 * rho * speed * speed * area * (1.0 + form_factor) * cf
