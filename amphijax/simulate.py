"""One pure function runs a takeoff: :func:`simulate` (the paper's "digital virtual flight").

Two diffrax solves. The water run ends at liftoff, the instant the raw (unsmoothed) keel at the
step leaves the water, i.e. the wetted length-beam ratio reaches 0: a real-valued event refined
by a Newton root find, so its time and distance are differentiable (JAX_NOTES A). The climb then
runs to the screen height of the hull's lowest point. Failures end the solve early and set a
status; nothing is raised from traced code.
"""

import dataclasses

import diffrax as dfx
import equinox as eqx
import jax
import jax.numpy as jnp
import numpy as np
import optimistix as optx

from .constants import G
from .dynamics import (CQ, CT, DE, DP, H, N_STATES, NE, NP, PL1, PL2, Q, TH, VX, VZ, X, TakeoffArgs, forces,
                       pitch_oscillation,
                       vector_field)
from .hull import flotation, hull_points, point_height, raw_step_height
from .hydro.forces import wave_table
from .pilot import elevator_command, pitch_reference, sample_cue_noise

STATUS = (
    "lifted off",  # 0: liftoff and screen height reached
    "no liftoff by the end time",  # 1
    "porpoising",  # 2: pitch oscillation on the water beyond 1° (dynamics.pitch_oscillation)
    "diverged",  # 3: nose-in, pitch or draft out of bounds
    "non-finite state",  # 4
    "step limit reached",  # 5: of the solver, or of the event root find
    "no screen height",  # 6: lifted off, then touched the water again or did not climb
)
LIFTED_OFF, NO_LIFTOFF, PORPOISING, DIVERGED, NON_FINITE, STEP_LIMIT, NO_SCREEN = range(7)

PITCH_LIMIT = np.radians(20.0)  # |θ| beyond this on the water is a nose-in or a stall [rad]
PORPOISING_AMPLITUDE = np.radians(1.0)  # |θ − 2 lag₁θ + lag₂θ| on the water beyond this [rad]
CLIMB_TIME = 30.0  # the screen must be reached within this time after liftoff [s]
DT0 = 0.02  # first trial step of the adaptive solves [s]


class SolverOptions(eqx.Module):
    rtol: float = eqx.field(static=True, default=1e-7)
    atol: float = eqx.field(static=True, default=1e-9)
    max_steps: int = eqx.field(static=True, default=8192)
    dtmax: float = eqx.field(static=True, default=0.25)  # guards against skipping two crossings
    history_dt: float = eqx.field(static=True, default=0.1)  # [s]; 0 saves no history
    #: With cue noise (a key): constant Tsit5 steps of the noise knot interval (1/cue_noise_rate),
    #: on the water from t = 0 (on the knots) and in the climb from liftoff. For large noisy
    #: sweeps: with 20 Hz noise the adaptive solve is clipped to every knot anyway, and constant
    #: steps drop the controller's work (about 1.35x faster, accuracy as rtol 1e-3:
    #: amphijax.sweep.SWEEP_OPTIONS). rtol/atol are then unused. Without a key the solve stays
    #: adaptive (a calm run needs a quarter of the steps).
    fixed_step: bool = eqx.field(static=True, default=False)
    #: Gauss-Legendre sections per body (fore and aft) for the force calls of the run; 0 keeps
    #: the hull's own (``quadrature_points``, 48 by default; flotation and the wave table always
    #: use it). Fewer trade accuracy for speed. Measured against 96 (noise-free, rtol 1e-10):
    #: liftoff distance 7e-5 off at 48, 2.7e-4 at 32, 4.0e-4 at 24. In noisy sweeps 32 ran 14 %
    #: and 24 ran 24 % faster than 48 (float32, one core), but against rtol 1e-8 on 128 noisy
    #: takeoffs (float64) 32 gave a median error of 3.0e-4 and a mean shift of 0.44 m, against
    #: 2.0e-4 and 0.01 m at 48, and 24 about 1e-3. Sweeps keep 48.
    sections: int = eqx.field(static=True, default=0)
    #: How the solve is differentiated: "reverse" (RecursiveCheckpointAdjoint with a checkpoint
    #: every step, for jax.grad / jacrev) or "forward" (diffrax.ForwardMode, for jax.jvp /
    #: jacfwd). benchmarks/grad_cost.py, 7 parameters: reverse 4.0x a forward takeoff, forward
    #: 4.8x (tight tolerances: 4.5x and 3.7x); forward mode gives every quantity in one pass.
    adjoint: str = eqx.field(static=True, default="reverse")

    def __check_init__(self):
        if self.adjoint not in ("reverse", "forward"):
            raise ValueError(f"SolverOptions.adjoint must be 'reverse' or 'forward', got {self.adjoint!r}")
        if self.sections < 0:
            raise ValueError(f"SolverOptions.sections must be >= 0 (0 = the hull's own), got {self.sections}")


class TakeoffResult(eqx.Module):
    """Outcome of one takeoff. Times [s], distances [m], speeds [m/s], angles [rad]."""

    status: jnp.ndarray  # index into STATUS
    liftoff_time: jnp.ndarray
    liftoff_distance: jnp.ndarray
    liftoff_speed: jnp.ndarray
    liftoff_pitch: jnp.ndarray
    screen_time: jnp.ndarray
    screen_distance: jnp.ndarray
    screen_speed: jnp.ndarray
    max_speed: jnp.ndarray  # highest speed reached on the water [m/s]
    liftoff_state: jnp.ndarray  # [N_STATES] the state at liftoff (or at the end of the water run)
    num_steps: jnp.ndarray
    times: jnp.ndarray  # [n] history times, +inf where unused
    states: jnp.ndarray  # [n, N_STATES]

    @property
    def status_text(self) -> str:
        return STATUS[int(self.status)]


def lowest_point_height(hull, x_cg, z_cg, altitude, pitch, points=None):
    """Height above water of the hull's lowest keel point [m] (screen height is measured here)."""
    p = hull_points(hull) if points is None else points
    return jnp.min(point_height(p.x, p.keel_z, x_cg, z_cg, altitude, pitch))


def _liftoff(t, y, args, **kwargs):
    m = args.aircraft.mass
    return raw_step_height(args.aircraft.hull, m.cg_x, m.cg_z, y[H], y[TH], args.points)


def _water_failure(t, y, args, **kwargs):
    m = args.aircraft.mass
    sunk = lowest_point_height(args.aircraft.hull, m.cg_x, m.cg_z, y[H], y[TH], args.points) < -4.0
    return (jnp.abs(y[TH]) > PITCH_LIMIT) | sunk | ~jnp.all(jnp.isfinite(y))


def _porpoising(t, y, args, **kwargs):
    return jnp.abs(pitch_oscillation(y)) > PORPOISING_AMPLITUDE


def _screen(t, y, args, **kwargs):
    ac = args.aircraft
    return lowest_point_height(ac.hull, ac.mass.cg_x, ac.mass.cg_z, y[H], y[TH], args.points) - ac.run.screen_height


def _touchdown(t, y, args, **kwargs):
    m = args.aircraft.mass
    low = lowest_point_height(args.aircraft.hull, m.cg_x, m.cg_z, y[H], y[TH], args.points)
    return (low < -0.05) | (jnp.abs(y[TH]) > PITCH_LIMIT) | ~jnp.all(jnp.isfinite(y))


def _event_tolerance(dtype):
    return 1e-10 if np.finfo(dtype).eps < 1e-12 else 1e-4


def _events(dtype):
    """The water-run and climb events, their crossing refined by a root find converged to 1e-10
    in float64 (Levenberg-Marquardt) and to 1e-4 in float32 (Newton).

    Why these choices, all measured on noisy takeoffs: in float64 Newton (optimistix) failed to
    converge on 2 of 48 takeoffs of a tight pilot (K_θ × 1.8, dvarv 0.025), where the step keel
    skims the surface and its height touches zero almost tangentially within a step; the damped
    steps of Levenberg-Marquardt converge on all of them and give the same roots elsewhere (the
    reference liftoff distance moves by 2e-14). In float32 a tolerance of 1e-10 cannot be met:
    the event heights carry 1e-6-1e-5 m of round-off (Newton at 1e-5: 8 of 128 reference
    takeoffs failed; at 1e-4 none; Levenberg-Marquardt at 1e-4: 1 of 8); 1e-4 m is 1e-3 s at the
    slowest liftoff climb rate (0.1 m/s). A refined crossing is checked afterwards
    (:func:`simulate`): a residual above 100× the tolerance is reported as 'step limit reached',
    never as a liftoff.
    """
    tol = _event_tolerance(dtype)
    if tol < 1e-9:
        root = optx.LevenbergMarquardt(rtol=tol, atol=tol)
    else:
        root = optx.Newton(rtol=tol, atol=tol)
    water = dfx.Event((_liftoff, _water_failure, _porpoising), root_finder=root, direction=(True, None, None))
    air = dfx.Event((_screen, _touchdown), root_finder=root, direction=(True, None))
    return water, air


WATER_EVENT, AIR_EVENT = _events(np.float64)


def _step_limit(result):
    """The solver's step limit, or the event root finder's (its step limit or divergence)."""
    r = dfx.RESULTS
    return ((result == r.max_steps_reached) | (result == r.nonlinear_max_steps_reached)
            | (result == r.nonlinear_divergence))


def initial_state(aircraft, table, noise, points=None):
    """State at the paper's start: given speed and pitch, heave in vertical equilibrium, the
    elevator at the pilot's command and the engines at ground idle."""
    ac = aircraft
    run, p = ac.run, ac.pilot
    fl = flotation(ac.hull, ac.mass.mass, ac.mass.cg_x, ac.mass.cg_z)
    idle = ac.propulsion.idle_throttle
    de0 = elevator_command(p, pitch_reference(p, run.initial_speed), run.initial_pitch, 0.0, 0.0)
    z = jnp.zeros(())

    def make(h):
        return jnp.stack([z, h, run.initial_speed, z, run.initial_pitch, z, de0, idle,
                          de0, z, idle, z, run.initial_pitch, z, z, run.initial_pitch, run.initial_pitch])

    points = hull_points(ac.hull) if points is None else points
    args = TakeoffArgs(aircraft=ac, points=points, table=table, noise=noise, liftoff_time=jnp.asarray(jnp.inf))

    def vertical(h, _):
        f = forces(0.0, make(h), args)
        return f.up / (ac.mass.mass * G) - 1.0

    sol = optx.root_find(vertical, optx.Newton(rtol=1e-12, atol=1e-12), fl.altitude, max_steps=64, throw=False)
    return make(sol.value), args


def _controller(opts: SolverOptions, noise, use_noise: bool):
    if opts.fixed_step and use_noise:
        return dfx.ConstantStepSize()
    pid = dfx.PIDController(rtol=opts.rtol, atol=opts.atol, dtmax=opts.dtmax)
    if use_noise:
        return dfx.ClipStepSizeController(pid, step_ts=noise.knots)
    return pid


def rest_wave_table(aircraft):
    """The Michell wave table of the aircraft's hull at its rest attitude (None if switched off)."""
    ac = aircraft
    if not ac.hydro.wave_resistance:
        return None
    fl = flotation(ac.hull, ac.mass.mass, ac.mass.cg_x, ac.mass.cg_z)
    return wave_table(ac.hull, ac.mass.cg_x, ac.mass.cg_z, fl.altitude, fl.pitch)


def _saveat(ts):
    if ts is None:
        return dfx.SaveAt(t1=True)
    return dfx.SaveAt(subs=[dfx.SubSaveAt(t1=True), dfx.SubSaveAt(ts=ts)])


def _split(sol):
    """((final times, history times), (final states, history states)) of a solve."""
    if isinstance(sol.ts, (list, tuple)):
        return (sol.ts[0], sol.ts[1]), (sol.ys[0], sol.ys[1])
    return (sol.ts, jnp.zeros((0,))), (sol.ys, jnp.zeros((0, N_STATES)))


def simulate(aircraft, *, key=None, table=None, options: SolverOptions = SolverOptions()) -> TakeoffResult:
    """Run one takeoff of ``aircraft`` (an :class:`amphijax.Aircraft`), pure and jittable.

    ``key``: a JAX PRNG key for the pilot's visual-cue noise (variance ``pilot.dvarv``); None is
    glassy water with no noise. ``table``: a precomputed Michell wave table (built from the hull
    at rest when None). Differentiable with respect to every float leaf of the aircraft.
    """
    ac = aircraft
    end = ac.run.end_time
    noise = sample_cue_noise(key, ac.pilot, end + CLIMB_TIME)
    if table is None:
        table = rest_wave_table(ac)
    points = None
    if options.sections and options.sections != ac.hull.quadrature_points:
        points = hull_points(dataclasses.replace(ac.hull, quadrature_points=options.sections))
    y0, args = initial_state(ac, table, noise, points)
    water_event, air_event = _events(y0.dtype)
    term = dfx.ODETerm(vector_field)
    solver = dfx.Tsit5()
    ctrl = _controller(options, noise, key is not None)
    dt0 = 1.0 / ac.pilot.cue_noise_rate if options.fixed_step and key is not None else DT0
    if options.adjoint == "forward":
        adjoint = dfx.ForwardMode()
    else:
        adjoint = dfx.RecursiveCheckpointAdjoint(checkpoints=options.max_steps)
    n_hist = int(round(end / options.history_dt)) + 1 if options.history_dt > 0 else 0
    saveat1 = _saveat(jnp.linspace(0.0, end, n_hist) if n_hist else None)
    s1 = dfx.diffeqsolve(term, solver, 0.0, end, dt0, y0, args=args, stepsize_controller=ctrl,
                         event=water_event, saveat=saveat1, adjoint=adjoint, max_steps=options.max_steps,
                         throw=False)
    (t1s, h1s), (y1s, hy1s) = _split(s1)
    y_lof = y1s[-1]
    t_lof = t1s[-1]
    lifted = dfx.is_event(s1.result) & s1.event_mask[0]
    failed = dfx.is_event(s1.result) & s1.event_mask[1]
    porpoising = dfx.is_event(s1.result) & s1.event_mask[2] & ~s1.event_mask[1]
    # the solver's or the event root finder's step limit: never reported as a plain 'no liftoff';
    # nor a root find that ended off the crossing
    tol = 100 * _event_tolerance(y0.dtype)
    off_crossing = lifted & (jnp.abs(_liftoff(t_lof, y_lof, args)) > tol)
    step_limit = _step_limit(s1.result) | off_crossing
    lifted = lifted & ~off_crossing
    # climb: start at liftoff (or, when there was none, at a harmless dummy time)
    t0_2 = jnp.where(lifted, t_lof, 0.0)
    y0_2 = jnp.where(lifted, y_lof, y0)
    args2 = eqx.tree_at(lambda a: a.liftoff_time, args, t0_2)
    n2 = int(round(CLIMB_TIME / options.history_dt)) if options.history_dt > 0 else 0
    saveat2 = _saveat(t0_2 + jnp.linspace(0.0, CLIMB_TIME, n2 + 1)[1:] if n2 else None)
    s2 = dfx.diffeqsolve(term, solver, t0_2, t0_2 + CLIMB_TIME, dt0, y0_2, args=args2, stepsize_controller=ctrl,
                         event=air_event, saveat=saveat2, adjoint=adjoint, max_steps=options.max_steps, throw=False)
    (t2s, h2s), (y2s, hy2s) = _split(s2)
    y_scr = y2s[-1]
    screened = dfx.is_event(s2.result) & s2.event_mask[0]
    screen_off = screened & (jnp.abs(_screen(t2s[-1], y_scr, args2)) > tol)
    step_limit = step_limit | (lifted & (_step_limit(s2.result) | screen_off))
    finite = jnp.all(jnp.isfinite(y_lof)) & (~lifted | jnp.all(jnp.isfinite(y_scr)))
    status = jnp.select(
        [~finite | (failed & ~jnp.all(jnp.isfinite(y_lof))), failed, porpoising, step_limit, ~lifted, ~screened],
        [NON_FINITE, DIVERGED, PORPOISING, STEP_LIMIT, NO_LIFTOFF, NO_SCREEN],
        LIFTED_OFF,
    )
    if n_hist:
        times = jnp.concatenate([h1s, jnp.where(lifted, h2s, jnp.inf)])
        states = jnp.concatenate([hy1s, jnp.where(lifted, hy2s, jnp.inf)])
        speed_hist = jnp.where(jnp.isfinite(h1s), jnp.hypot(hy1s[:, VX], hy1s[:, VZ]), 0.0)
        max_speed = jnp.maximum(jnp.max(speed_hist), jnp.hypot(y_lof[VX], y_lof[VZ]))
    else:
        times = jnp.zeros((0,))
        states = jnp.zeros((0, N_STATES))
        max_speed = jnp.hypot(y_lof[VX], y_lof[VZ])
    return TakeoffResult(
        status=status, liftoff_time=t_lof, liftoff_distance=y_lof[X], liftoff_speed=jnp.hypot(y_lof[VX], y_lof[VZ]),
        liftoff_pitch=y_lof[TH], screen_time=t2s[-1], screen_distance=y_scr[X],
        screen_speed=jnp.hypot(y_scr[VX], y_scr[VZ]), max_speed=max_speed, liftoff_state=y_lof,
        num_steps=s1.stats["num_steps"] + s2.stats["num_steps"], times=times, states=states,
    )


simulate_jit = eqx.filter_jit(simulate)
