"""Engine thrust with lag (Wang et al. 2020, Eqs. 23-24): turboprops, power over speed."""

import equinox as eqx
import jax.numpy as jnp

from .array_types import Batched, Scalar
from .parameters import param



class Propulsion(eqx.Module):
    """Turboprop engines and their lag, section ``[propulsion]``."""

    shaft_power: Scalar = param("shaft_power_kw", "kW", lo=0, open_lo=True, plausible=(10.0, 2e4),
                                hint="power is in kilowatts per engine", doc="shaft power per engine")
    propeller_efficiency: Scalar = param("propeller_efficiency", lo=0.1, hi=0.95, doc="η_p")
    static_thrust: Scalar = param("static_thrust_kn", "kN", lo=0, open_lo=True, plausible=(0.5, 500.0),
                                  hint="static thrust is in kilonewtons per engine",
                                  doc="static thrust per engine at full power")
    thrust_scale: Scalar = param("thrust_scale", lo=0.2, hi=3.0, doc="installed-thrust factor (calibrated)")
    idle_throttle: Scalar = param("idle_throttle", lo=0, hi=1, doc="ground-idle throttle")
    lag: Scalar = param("throttle_lag_s", "s", lo=0, open_lo=True, hi=20, doc="engine lag τ_p")
    thrust_angle: Scalar = param("thrust_angle_deg", "deg", lo=-15, hi=15, doc="φ_T, nose-up to the hull x-axis")
    thrust_offset: Scalar = param("thrust_offset_m", "m", lo=-20, hi=20, doc="thrust line below the CG, positive")
    engine_count: int = param("engine_count", kind="int", static=True, lo=1, hi=16, doc="number of engines")


class EngineState(eqx.Module):
    """The engines' state: the throttle they have reached, after the lag of Eq. 24."""

    throttle: Batched  # δ_p [-]


def engine_rates(prop: Propulsion, s: EngineState, lever) -> EngineState:
    """d/dt of the engines' state: a first-order lag τ_p to the throttle lever (paper Eq. 24).

    ``lever``: the lever position [-], the pilot's neuromuscular output on the throttle.
    """
    return EngineState(throttle=(lever - s.throttle) / prop.lag)


def engine_thrust(prop: Propulsion, throttle, airspeed):
    """Thrust of all engines [N] (paper Eq. 23, docs/equations.md part 1 turboprop form).

    T = n δ_p η_p P / √(V² + V*²) with V* = η_p P / T_static: the propeller's η_p P / V at speed
    joined smoothly to the static thrust at V = 0. Sea level, no Mach dependence below M 0.2.
    """
    power = prop.propeller_efficiency * prop.shaft_power
    v_star = power / prop.static_thrust
    per_engine = throttle * power / jnp.sqrt(airspeed**2 + v_star**2)
    return prop.engine_count * prop.thrust_scale * per_engine


def thrust_components(prop: Propulsion, thrust):
    """Body-axis thrust (x forward, z down) and pitching moment (paper Eq. 23)."""
    fx = thrust * jnp.cos(prop.thrust_angle)
    fz = -thrust * jnp.sin(prop.thrust_angle)
    return fx, fz, thrust * prop.thrust_offset
