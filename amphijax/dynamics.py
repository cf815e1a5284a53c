"""Longitudinal rigid-body motion on and above the water (Wang et al. 2020, Eq. 19).

Translational states are written in the earth frame (distance x_e, altitude h of the CG, their
rates) and attitude by pitch θ and rate q. This is Eq. (19) for φ = ψ = p = r = v = 0, only
rotated: the water forces are earth-fixed (MODEL.md part 1), so the earth frame keeps them
simple and avoids the body-axis coupling terms. The state also holds the elevator, the throttle,
the two neuromuscular filters and the two visual-cue filters.
"""

import equinox as eqx
import jax.numpy as jnp

from .aero import aero_forces
from .constants import G, RHO_AIR, RHO_WATER
from .hull import point_height
from .hydro.forces import WaveTable, water_forces
from .pilot import CueNoise, cue_input, elevator_command, neuromuscular_rates, pitch_reference, throttle_command
from .propulsion import engine_thrust
from .smooth import smoothstep

STATE_NAMES = (
    "distance", "altitude", "forward_speed", "climb_rate", "pitch", "pitch_rate",
    "elevator", "throttle", "nm_elevator", "nm_elevator_rate", "nm_throttle", "nm_throttle_rate",
    "pitch_cue", "rate_cue", "pitch_error_integral", "pitch_lag1", "pitch_lag2",
)
(X, H, VX, VZ, TH, Q, DE, DP, NE, NED, NP, NPD, CT, CQ, EI, PL1, PL2) = range(len(STATE_NAMES))
PORPOISING_LAG = 0.5  # time constant of the two pitch lags of the porpoising detector [s]
N_STATES = len(STATE_NAMES)


class Forces(eqx.Module):
    """Everything the vector field computes at one instant (for histories and load factors)."""

    forward: jnp.ndarray  # non-gravity force, earth frame [N]
    up: jnp.ndarray
    moment: jnp.ndarray  # about the CG [N m]
    water: object  # WaterForces
    lift: jnp.ndarray  # aerodynamic [N]
    drag: jnp.ndarray
    aero_moment: jnp.ndarray
    thrust: jnp.ndarray
    elevator_cmd: jnp.ndarray
    throttle_cmd: jnp.ndarray
    pitch_ref: jnp.ndarray
    airspeed: jnp.ndarray
    flight_path: jnp.ndarray  # γ [rad]
    pitch: jnp.ndarray  # θ [rad]
    thrust_line: jnp.ndarray  # thrust direction above the horizon [rad]


class TakeoffArgs(eqx.Module):
    aircraft: object
    points: object  # HullPoints of the aircraft's hull, computed once per takeoff
    table: WaveTable | None
    noise: CueNoise
    liftoff_time: jnp.ndarray  # +inf on the water; sets the climb pitch reference afterwards


def forces(t, y, args: TakeoffArgs) -> Forces:
    ac = args.aircraft
    m = ac.mass
    speed = jnp.sqrt(y[VX] ** 2 + y[VZ] ** 2 + 1e-9)
    gamma = jnp.arctan2(y[VZ], y[VX])
    alpha = y[TH] - gamma
    water = water_forces(ac.hull, ac.hydro, args.table, m.cg_x, m.cg_z, y[H], y[TH], y[VX], y[VZ], y[Q],
                         rho=RHO_WATER, points=args.points)
    wing_h = point_height(ac.aero.wing_x, ac.aero.wing_z, m.cg_x, m.cg_z, y[H], y[TH])
    a = aero_forces(ac.aero, speed, alpha, y[DE], y[Q], wing_h, rho=RHO_AIR)
    thrust = engine_thrust(ac.propulsion, y[DP], speed)
    phi = y[TH] + ac.propulsion.thrust_angle
    forward = -a.drag * jnp.cos(gamma) - a.lift * jnp.sin(gamma) + thrust * jnp.cos(phi) + water.forward
    up = a.lift * jnp.cos(gamma) - a.drag * jnp.sin(gamma) + thrust * jnp.sin(phi) + water.up
    moment = a.moment + thrust * ac.propulsion.thrust_offset + water.moment
    p = ac.pilot
    blend = smoothstep((t - args.liftoff_time) / 3.0)
    ref_water = pitch_reference(p, speed)
    ref = ref_water + blend * (p.climb_pitch - ref_water)
    elev = elevator_command(p, ref, y[CT], y[CQ], y[EI])
    # the speed cue: multiplicative noise as for θ and q, unfiltered (the neuromuscular model and
    # the engine lag already low-pass the throttle)
    speed_cue = cue_input(p, speed, args.noise(t)[2])
    thr = throttle_command(p, ac.propulsion.idle_throttle, t, speed_cue)
    return Forces(forward=forward, up=up, moment=moment, water=water, lift=a.lift, drag=a.drag,
                  aero_moment=a.moment, thrust=thrust, elevator_cmd=elev, throttle_cmd=thr,
                  pitch_ref=ref, airspeed=speed, flight_path=gamma, pitch=y[TH], thrust_line=phi)


def vector_field(t, y, args: TakeoffArgs):
    """dy/dt of the whole takeoff (paper Eqs. 19, 24, 25 and the cue filters)."""
    ac = args.aircraft
    f = forces(t, y, args)
    m = ac.mass.mass
    p = ac.pilot
    noise = args.noise(t)
    d_ne, d_ned = neuromuscular_rates(p, f.elevator_cmd, y[NE], y[NED])
    d_np, d_npd = neuromuscular_rates(p, f.throttle_cmd, y[NP], y[NPD])
    return jnp.stack([
        y[VX],
        y[VZ],
        f.forward / m,
        f.up / m - G,
        y[Q],
        f.moment / ac.mass.pitch_inertia,
        (y[NE] - y[DE]) / p.elevator_lag,
        (y[NP] - y[DP]) / ac.propulsion.lag,
        d_ne, d_ned, d_np, d_npd,
        p.cue_filter * (cue_input(p, y[TH], noise[0]) - y[CT]),
        p.cue_filter * (cue_input(p, y[Q], noise[1]) - y[CQ]),
        f.pitch_ref - y[CT],
        (y[TH] - y[PL1]) / PORPOISING_LAG,
        (y[PL1] - y[PL2]) / PORPOISING_LAG,
    ])


def pitch_oscillation(y):
    """θ − 2·lag₁(θ) + lag₂(θ) [rad]: zero for constant or steadily ramping pitch, so that only
    an oscillation (porpoising, periods of 1-3 s) or a sharp reversal shows."""
    return y[TH] - 2.0 * y[PL1] + y[PL2]


def load_factors(f: Forces, weight):
    """Longitudinal and normal load factors (n_x, n_y) [-], as the flight test measures them:
    the non-gravity force (water included) along the body x axis and along the body normal
    (up), over W, at the CG — the readings of body-fixed accelerometers.

    MODEL.md part 1 names the flight-path axes (the paper says "tangential"); amphijax reads the
    test's numbers as body-axis accelerometer data, because thrust minus drag cannot be measured
    in flight, a flight-path n_x on the water is dV/dt / g (integral ΔV/g = 4.25 s, against
    about 7.8 s for the paper's stated history), and the test's n_x peaks with the pitch, as
    the body-axis term n_y,path sin α does. The README's load-factor paragraph has the numbers; the
    flight-path pair is :func:`flight_path_load_factors`.
    """
    return _along_and_normal(f, f.pitch, weight)


def flight_path_load_factors(f: Forces, weight):
    """Non-gravity force along V and normal to V (up), water included, over W [-] (MODEL.md
    part 1's definition; on the water n_x is then dV/dt / g)."""
    return _along_and_normal(f, f.flight_path, weight)


def _along_and_normal(f: Forces, angle, weight):
    """Non-gravity force along, and normal (up) to, a direction ``angle`` [rad] above the
    horizon, over ``weight`` [-]."""
    c, s = jnp.cos(angle), jnp.sin(angle)
    return (f.forward * c + f.up * s) / weight, (-f.forward * s + f.up * c) / weight


def excess_thrust_load_factor(f: Forces, weight):
    """(Thrust along V − aerodynamic drag)/W [-]: the runway performance texts' tangential load
    factor, the water's reaction left out (amphijax's n_x before body axes, kept for comparison)."""
    return (f.thrust * jnp.cos(f.thrust_line - f.flight_path) - f.drag) / weight
