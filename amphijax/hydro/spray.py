"""Whisker-spray resistance (paper Eq. 15) after Savitsky, DeLorme & Datla (2007)."""

import jax.numpy as jnp

from ..constants import NU_WATER
from ..smooth import soft_max, soft_relu
from .friction import ittc57_friction_coefficient


def whisker_spray_resistance(speed, mean_ratio, trim, deadrise, beam, *, rho, nu=NU_WATER):
    """Spray resistance R_s = ½ρ V² A_s C_fs of the whisker-spray area [N].

    Savitsky, DeLorme & Datla (2007), "Inclusion of whisker spray drag in performance
    prediction method for high-speed planing hulls", Marine Technology 44(1), as in docs/equations.md
    Eq. 15: α = atan(π tan τ / (2 tan β)), θ_ws = 2α / cos β, A_s = B² cos θ_ws / (4 sin 2α cos β),
    spray length L_ws = B / (4 sin 2α cos β). One smooth friction law (ITTC-1957 on Re_s) replaces
    the laminar/turbulent switch. The area fades with tanh(λ/0.1) so that the spray vanishes at
    liftoff, and β is kept above 2° (sin 2α → 0 for a flat bottom).
    """
    beta = soft_max(deadrise, jnp.radians(2.0), jnp.radians(0.2))
    alpha = jnp.arctan(jnp.pi * jnp.tan(trim) / (2.0 * jnp.tan(beta)))
    theta_ws = 2.0 * alpha / jnp.cos(beta)
    s2a = jnp.sin(2.0 * alpha)
    area = beam * beam * soft_relu(jnp.cos(theta_ws), 0.01) / (4.0 * s2a * jnp.cos(beta))
    length = beam / (4.0 * s2a * jnp.cos(beta))
    cfs = ittc57_friction_coefficient(speed * length / nu)
    # λ²/√(λ² + ε²) rather than a softplus, whose ε·ln 2 floor left spray on a dry hull
    wet = jnp.tanh(mean_ratio * mean_ratio / jnp.sqrt(mean_ratio * mean_ratio + 1e-6) / 0.1)
    return 0.5 * rho * speed * speed * area * cfs * wet
