"""The takeoff solve (the paper's "digital virtual flight"): :func:`simulate`, pure and jittable.

Two diffrax solves. The water run ends at liftoff, the instant the raw (unsmoothed) keel at the
step leaves the water, i.e. the wetted length-beam ratio reaches 0: a real-valued event refined
by a root find, so its time and distance are differentiable (implicit function theorem). The
climb then runs to the screen height of the hull's lowest point. Failures end the solve early and
set a :class:`amphijax.status.Status`; nothing is raised from traced code. Histories (states,
forces, load factors, pilot commands) are computed inside the solve at saved times
(``diffrax.SubSaveAt(fn=...)``): :func:`simulate_with_history`;
:func:`amphijax.takeoffs.takeoff` is the study-ready entry on top.
"""

from __future__ import annotations

import functools

import diffrax as dfx
import equinox as eqx
import jax
import jax.numpy as jnp
import numpy as np
import optimistix as optx

from .constants import G
from .dynamics import RigidBody, TakeoffArgs, forces, sea_under_hull
from .history import record, record_accelerations, record_state
from .hull import flotation, hull_points, point_height, point_horizontal, raw_step_height
from .hydro.forces import wave_table
from .monitors import Monitors, pitch_oscillation
from .options import Accuracy, Differentiation
from .pilot import elevator_command, pitch_reference, sample_cue_noise, steady_pilot_state
from .propulsion import EngineState
from .sea import realise, sea_key
from .state import State, pack, unpack, vector_field
from .status import Status, reached_liftoff
from .error_mode import scoped

PITCH_LIMIT = np.radians(20.0)  # |θ| beyond this on the water is a nose-in or a stall [rad]
PORPOISING_AMPLITUDE = np.radians(1.0)  # |θ − 2 lag₁θ + lag₂θ| on the water beyond this [rad]
CLIMB_TIME = 30.0  # the screen must be reached within this time after liftoff [s]
DT0 = 0.02  # first trial step of the adaptive solves [s]
SUPPORT_LENGTH = 1.0  # [m] per unit of the wing's support margin in the sea's liftoff event (:func:`_liftoff`)
TOUCHDOWN_DEPTH = 0.05  # the hull's lowest point this far under the (local) surface in the climb is a touchdown [m]


class TakeoffResult(eqx.Module):
    """Outcome of one takeoff. Times [s], distances [m], speeds [m/s], angles [rad].

    ``status`` is the integer value of a :class:`amphijax.status.Status`. The liftoff and screen
    quantities exist only for the statuses that reach them, and are NaN otherwise: ``liftoff_*``
    unless the run lifted off (``Status.LIFTED_OFF``, ``Status.NO_SCREEN`` or ``Status.BOUNCED``), ``screen_*``
    unless it reached the screen (``Status.LIFTED_OFF``); so a failed run never returns a number that looks like a
    result. Their derivatives there are zero (a ``jnp.where``): check the status before using a
    gradient. ``max_speed`` and ``liftoff_state`` (the state at liftoff, or where the water run
    ended) always exist.
    """

    status: jax.Array
    liftoff_time: jax.Array
    liftoff_distance: jax.Array
    liftoff_speed: jax.Array
    liftoff_pitch: jax.Array
    screen_time: jax.Array
    screen_distance: jax.Array
    screen_speed: jax.Array
    max_speed: jax.Array  # highest speed on the water [m/s]: over the history when one is saved, else at its end
    water_end_time: jax.Array  # when the water run ended [s]: the liftoff, or the failure, or the end time
    liftoff_state: State  # the state at liftoff (or at the end of the water run)
    num_steps: jax.Array

    @property
    def status_text(self) -> str:
        """The status label (:attr:`amphijax.status.Status.label`)."""
        return Status(int(self.status)).label


def lowest_point_height(hull, x_cg, z_cg, altitude, pitch, points=None, water=None):
    """Height of the hull's lowest keel point [m] above calm water (the screen height is measured
    here), or with ``water`` (:class:`amphijax.sea.HullWater`) above the local sea surface."""
    p = hull_points(hull) if points is None else points
    h = point_height(p.x, p.keel_z, x_cg, z_cg, altitude, pitch)
    if water is not None:
        h = h - water.height(point_horizontal(p.x, p.keel_z, x_cg, z_cg, pitch))
    return jnp.min(h)


def _body(y) -> RigidBody:
    return unpack(y).body


def _liftoff(t, y, args, **kwargs):
    """The liftoff event's function: the step keel's height above the water [m]. In a sea, the
    smaller of the step keel's and the hull's lowest keel point's heights above the local surface
    (the stations' surface, which the climb's touchdown, :func:`_touchdown`, is judged against, so a
    liftoff is never a touchdown) and
    :data:`SUPPORT_LENGTH` × the wing's support margin (L cos γ + T sin φ)/W − 1, so that a skip
    off a crest below flying speed is not a liftoff: the run goes on when the hull falls back."""
    m, b = args.aircraft.mass, _body(y)
    sea = sea_under_hull(t, b, args)
    if sea is None:
        return raw_step_height(args.aircraft.hull, m.cg_x, m.cg_z, b.altitude, b.pitch, args.points)
    hull, p = args.aircraft.hull, args.points
    step = (raw_step_height(hull, m.cg_x, m.cg_z, b.altitude, b.pitch, p)
            - sea.height(point_horizontal(hull.step_x, p.step_keel_z, m.cg_x, m.cg_z, b.pitch)))
    low = jnp.minimum(step, lowest_point_height(hull, m.cg_x, m.cg_z, b.altitude, b.pitch, p, water=sea))
    f = forces(t, unpack(y), args)
    support = (f.lift * jnp.cos(f.flight_path) + f.thrust * jnp.sin(f.thrust_line)) / (m.mass * G) - 1.0
    return jnp.minimum(low, SUPPORT_LENGTH * support)


def _water_failure(t, y, args, **kwargs):
    m, b = args.aircraft.mass, _body(y)
    sunk = lowest_point_height(args.aircraft.hull, m.cg_x, m.cg_z, b.altitude, b.pitch, args.points) < -4.0
    return (jnp.abs(b.pitch) > PITCH_LIMIT) | sunk | ~jnp.all(jnp.isfinite(y))


def bow_deck_height(t, body, args):
    """Height [m] of the bow's deck edge (``[hull] bow_deck_z_m`` over the last station) above
    the local water surface (calm water, or the sea's interpolated surface at the bow)."""
    hull, m = args.aircraft.hull, args.aircraft.mass
    x = hull.station_x[-1]
    h = point_height(x, hull.bow_deck_z, m.cg_x, m.cg_z, body.altitude, body.pitch)
    sea = sea_under_hull(t, body, args)
    if sea is None:
        return h
    return h - sea.height(point_horizontal(x, hull.bow_deck_z, m.cg_x, m.cg_z, body.pitch))


def _bow_immersed(t, y, args, **kwargs):
    return bow_deck_height(t, _body(y), args) < 0.0


def _porpoising(t, y, args, **kwargs):
    s = unpack(y)
    return jnp.abs(pitch_oscillation(s.monitors, s.body.pitch)) > PORPOISING_AMPLITUDE


def _screen(t, y, args, **kwargs):
    ac, b = args.aircraft, _body(y)
    low = lowest_point_height(ac.hull, ac.mass.cg_x, ac.mass.cg_z, b.altitude, b.pitch, args.points)
    return low - ac.run.screen_height


def _touchdown(t, y, args, **kwargs):
    m, b = args.aircraft.mass, _body(y)
    low = lowest_point_height(args.aircraft.hull, m.cg_x, m.cg_z, b.altitude, b.pitch, args.points,
                              water=sea_under_hull(t, b, args))
    return (low < -TOUCHDOWN_DEPTH) | (jnp.abs(b.pitch) > PITCH_LIMIT) | ~jnp.all(jnp.isfinite(y))


def _climb_failure(t, y, args, **kwargs):
    """The climb's event without the touchdown (the margins' solve, :func:`simulate_with_history`)."""
    return (jnp.abs(_body(y).pitch) > PITCH_LIMIT) | ~jnp.all(jnp.isfinite(y))


def record_margins(t, y, args) -> dict:
    """What the safety margins (:mod:`amphijax.margins`) are read from at time ``t`` [s]: the
    porpoising monitor's |θ − 2 lag₁θ + lag₂θ| (``oscillation``) [rad], the hull's lowest keel
    point above the local surface (``clearance``, as the climb's touchdown judges it) and the
    bow's deck edge above it (``bow_clearance``, NaN when the file gives no deck) [m]."""
    s = unpack(y)
    b, ac = s.body, args.aircraft
    low = lowest_point_height(ac.hull, ac.mass.cg_x, ac.mass.cg_z, b.altitude, b.pitch, args.points,
                              water=sea_under_hull(t, b, args))
    bow = bow_deck_height(t, b, args) if ac.hull.bow_deck_z is not None else jnp.full_like(low, jnp.nan)
    return {"oscillation": jnp.abs(pitch_oscillation(s.monitors, b.pitch)), "clearance": low, "bow_clearance": bow}


def _event_tolerance(dtype):
    return 1e-10 if np.finfo(dtype).eps < 1e-12 else 1e-4


def _events(dtype, bow: bool = False, margins: bool = False):
    """The water-run and climb events (with ``bow`` the bow's immersion too, the water run's
    fourth event; with ``margins`` only liftoff and divergence on the water, the screen and the
    pitch limit in the climb), their crossing refined by a root find converged to 1e-10
    in float64 (Levenberg-Marquardt) and to 1e-4 in float32 (Newton).

    Why these choices, all measured on noisy takeoffs: in float64 Newton (optimistix) failed to
    converge on 2 of 48 takeoffs of a tight pilot (K_θ × 1.8, dvarv 0.025), where the step keel
    skims the surface and its height touches zero almost tangentially within a step; the damped
    steps of Levenberg-Marquardt converge on all of them and give the same roots elsewhere (the
    reference liftoff distance moves by 2e-14). In float32 a tolerance of 1e-10 cannot be met:
    the event heights carry 1e-6-1e-5 m of round-off (Newton at 1e-5: 8 of 128 reference
    takeoffs failed; at 1e-4 none; Levenberg-Marquardt at 1e-4: 1 of 8); 1e-4 m is 1e-3 s at the
    slowest liftoff climb rate (0.1 m/s). A refined crossing is checked afterwards
    (:func:`simulate_with_history`): a residual above 100× the tolerance is reported as
    :attr:`Status.STEP_LIMIT`, never as a liftoff.
    """
    tol = _event_tolerance(dtype)
    if tol < 1e-9:
        root = optx.LevenbergMarquardt(rtol=tol, atol=tol)
    else:
        root = optx.Newton(rtol=tol, atol=tol)
    if margins:
        return (dfx.Event((_liftoff, _water_failure), root_finder=root, direction=(True, None)),
                dfx.Event((_screen, _climb_failure), root_finder=root, direction=(True, None)))
    if bow:
        water = dfx.Event((_liftoff, _water_failure, _porpoising, _bow_immersed), root_finder=root,
                          direction=(True, None, None, None))
    else:
        water = dfx.Event((_liftoff, _water_failure, _porpoising), root_finder=root, direction=(True, None, None))
    air = dfx.Event((_screen, _touchdown), root_finder=root, direction=(True, None))
    return water, air


def _step_limit(result):
    """The solver's step limit, or the event root finder's (its step limit or divergence)."""
    r = dfx.RESULTS
    return ((result == r.max_steps_reached) | (result == r.nonlinear_max_steps_reached)
            | (result == r.nonlinear_divergence))


def initial_state(aircraft, table, noise, waves=None) -> tuple[State, TakeoffArgs]:
    """The state at the paper's start, and the solve's arguments.

    The given speed and pitch, no pitch rate; the heave in vertical equilibrium (buoyancy,
    planing lift and aerodynamic lift carry the weight; from the hull's flotation draft); the
    elevator at the pilot's command with the cues equal to the true attitude; the engines at
    ground idle; the porpoising monitor at rest. ``waves``: the sea (:func:`amphijax.sea.realise`),
    None for calm water; the heave equilibrium is then found on the sea's surface at t = 0.
    """
    ac = aircraft
    run, p = ac.run, ac.pilot
    fl = flotation(ac.hull, ac.mass.mass, ac.mass.cg_x, ac.mass.cg_z)
    idle = ac.propulsion.idle_throttle
    elevator = elevator_command(p, pitch_reference(p, run.initial_speed), run.initial_pitch, 0.0, 0.0)
    z = jnp.zeros_like(run.initial_pitch)

    def at_altitude(h):
        body = RigidBody(distance=z, altitude=h, forward_speed=run.initial_speed, climb_rate=z,
                         pitch=run.initial_pitch, pitch_rate=z)
        return State(body=body, pilot=steady_pilot_state(p, elevator, idle, run.initial_pitch),
                     engines=EngineState(throttle=idle),
                     monitors=Monitors(pitch_lag1=run.initial_pitch, pitch_lag2=run.initial_pitch))

    args = TakeoffArgs(aircraft=ac, points=hull_points(ac.hull), table=table, noise=noise,
                       liftoff_time=jnp.asarray(jnp.inf), waves=waves)

    def vertical(h, _):
        return forces(0.0, at_altitude(h), args).up / (ac.mass.mass * G) - 1.0

    sol = optx.root_find(vertical, optx.Newton(rtol=1e-12, atol=1e-12), fl.altitude, max_steps=64, throw=False)
    return at_altitude(sol.value), args


def _controller(accuracy: Accuracy, noise, use_noise: bool):
    if accuracy.fixed_step and use_noise:
        return dfx.ConstantStepSize()
    pid = dfx.PIDController(rtol=accuracy.rtol, atol=accuracy.atol, dtmax=accuracy.dtmax)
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


def _records(ts, ys, liftoff_times, args, y_safe, with_forces: bool | str) -> dict:
    """The history records of the saved states ``ys`` at ``ts`` (+inf rows: not reached), one
    vectorised evaluation after the solve (:func:`amphijax.history.record`;
    :func:`amphijax.history.record_state` without forces; ``"accelerations"``:
    :func:`amphijax.history.record_accelerations` alone; ``"margins"``: :func:`record_margins`).

    Evaluating the loads here rather than inside the solve (``SubSaveAt(fn=record)``) gives the
    same values from the same saved states, with one copy of the force model in the compiled
    program instead of one per place the solver evaluates a saved quantity. Rows not reached are
    evaluated at ``y_safe`` and returned as +inf, so no NaN reaches a gradient.
    """
    ok = jnp.isfinite(ts)
    fn = {"accelerations": record_accelerations, "margins": record_margins}.get(
        with_forces, record if with_forces else record_state)

    def one(t, y, t_lof, reached):
        y = jnp.where(reached, y, y_safe)
        rec = fn(jnp.where(reached, t, 0.0), y, eqx.tree_at(lambda a: a.liftoff_time, args, t_lof))
        return jax.tree.map(lambda r: jnp.where(reached, r, jnp.inf), rec)

    return jax.vmap(one)(ts, ys, liftoff_times, ok)


def _split(sol):
    """(final times, final states, history times, history records) of a solve."""
    if isinstance(sol.ts, (list, tuple)):
        return sol.ts[0], sol.ys[0], sol.ts[1], sol.ys[1]
    return sol.ts, sol.ys, None, None


_JVP_OF_REVERSE = "can't apply forward-mode autodiff (jvp) to a custom_vjp function"


def _forward_traced(tree) -> bool:
    """Whether a leaf of ``tree`` carries jax.jvp / jax.jacfwd tangents (``JVPTracer``; JAX 0.10
    traces jax.grad with another tracer, ``LinearizeTracer``)."""
    from jax.interpreters import ad

    return any(isinstance(x, ad.JVPTracer) for x in jax.tree.leaves(tree))


def choose_adjoint(fn):
    """``fn`` (with a ``differentiation`` keyword) in the mode its caller differentiates it in,
    when :class:`Differentiation` is ``"auto"`` (the default): forward when its arguments carry
    forward-mode tangents (jax.jvp, jax.jacfwd), reverse otherwise. Where the tangents are hidden
    inside another transformation (``jax.jacfwd(jax.vmap(...))``), the reverse adjoint's refusal
    (it is a ``custom_vjp``, which JAX pushes no tangents through) triggers the forward retry. With
    ``"reverse"`` named, the refusal becomes one line naming the option."""
    @functools.wraps(fn)
    def wrapper(*args, differentiation: Differentiation = Differentiation(), **kwargs):
        if differentiation.mode == "auto" and _forward_traced((args, kwargs)):
            differentiation = Differentiation(mode="forward")
        try:
            return fn(*args, differentiation=differentiation, **kwargs)
        except TypeError as e:
            if _JVP_OF_REVERSE not in str(e) or differentiation.mode == "forward":
                raise
            if differentiation.mode == "auto":
                return fn(*args, differentiation=Differentiation(mode="forward"), **kwargs)
            raise TypeError("forward-mode differentiation (jax.jvp, jax.jacfwd) of a takeoff needs "
                            "differentiation=Differentiation(mode='forward') or the default 'auto'; "
                            "this call names mode='reverse'") from None

    return wrapper


class History(eqx.Module):
    """Saved histories of a takeoff: ``time`` [n] (+inf where unused) and the records
    (:func:`amphijax.history.record`: the state's variables, forces, load factors, commands)."""

    time: jax.Array
    records: dict


@choose_adjoint
@scoped
def simulate_with_history(aircraft, *, key=None, table=None, accuracy: Accuracy = Accuracy(),
                          differentiation: Differentiation = Differentiation(), history_dt: float = 0.0,
                          history_forces: bool | str = True, margins: bool = False
                          ) -> tuple[TakeoffResult, History | None]:
    """One takeoff and, with ``history_dt`` > 0 [s], its histories, differentiable like the result.

    See :func:`simulate` for the other arguments. ``history_forces``: record the loads, load
    factors and commands with the state (:func:`amphijax.history.record`); False records the
    state alone (:func:`amphijax.history.record_state`), cheaper inside a gradient;
    ``"accelerations"`` the normal load factors at the CG and the seat alone
    (:func:`amphijax.history.record_accelerations`, for the peaks of a sweep); ``"margins"``
    what the safety margins are read from (:func:`record_margins`). ``margins``: porpoising, the
    bow's immersion and the climb's touchdown do not end the run (their thresholds are judged
    afterwards from the histories, :mod:`amphijax.margins`, so that how far a run came from each
    is a continuous function of the design); the status then reports none of them. It needs
    ``history_dt`` > 0 and ``history_forces="margins"``, and appends the water run's last state
    (at ``water_end_time``) as the history's last row.

    Returns:
        (result, :class:`History` or None).
    """
    if margins and (history_dt <= 0 or history_forces != "margins"):
        raise ValueError("margins=True judges the thresholds from the histories: give history_dt > 0 and "
                         "history_forces='margins' (amphijax.margins.takeoff_margins does)")
    ac = aircraft
    end = ac.run.end_time
    noise = sample_cue_noise(key, ac.pilot, end + CLIMB_TIME)
    if table is None:
        table = rest_wave_table(ac)
    run = ac.run
    waves = None if run.wave_spectrum == "none" else realise(
        sea_key(key), run.wave_spectrum, run.wave_height, run.wave_period, run.wave_gamma, run.wave_heading,
        run.wave_components)
    state0, args = initial_state(ac, table, noise, waves)
    y0 = pack(state0)
    bow = ac.hull.bow_deck_z is not None
    water_event, air_event = _events(y0.dtype, bow, margins)
    term = dfx.ODETerm(vector_field)
    solver = dfx.Tsit5()
    ctrl = _controller(accuracy, noise, key is not None)
    dt0 = 1.0 / ac.pilot.cue_noise_rate if accuracy.fixed_step and key is not None else DT0
    if differentiation.mode == "forward":
        adjoint = dfx.ForwardMode()
    else:
        adjoint = dfx.RecursiveCheckpointAdjoint(checkpoints=accuracy.max_steps)
    n_hist = int(round(end / history_dt)) + 1 if history_dt > 0 else 0
    saveat1 = _saveat(jnp.linspace(0.0, end, n_hist) if n_hist else None)
    s1 = dfx.diffeqsolve(term, solver, 0.0, end, dt0, y0, args=args, stepsize_controller=ctrl,
                         event=water_event, saveat=saveat1, adjoint=adjoint, max_steps=accuracy.max_steps,
                         throw=False)
    t1s, y1s, h1_t, h1_rec = _split(s1)
    y_lof = y1s[-1]
    t_lof = t1s[-1]
    lifted = dfx.is_event(s1.result) & s1.event_mask[0]
    failed = dfx.is_event(s1.result) & s1.event_mask[1]
    no = jnp.asarray(False)
    porpoising = no if margins else dfx.is_event(s1.result) & s1.event_mask[2] & ~s1.event_mask[1]
    bow_under = (dfx.is_event(s1.result) & s1.event_mask[3] & ~s1.event_mask[1]) if bow and not margins else no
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
    n2 = int(round(CLIMB_TIME / history_dt)) if history_dt > 0 else 0
    saveat2 = _saveat(t0_2 + jnp.linspace(0.0, CLIMB_TIME, n2 + 1)[1:] if n2 else None)
    s2 = dfx.diffeqsolve(term, solver, t0_2, t0_2 + CLIMB_TIME, dt0, y0_2, args=args2, stepsize_controller=ctrl,
                         event=air_event, saveat=saveat2, adjoint=adjoint, max_steps=accuracy.max_steps,
                         throw=False)
    t2s, y2s, h2_t, h2_rec = _split(s2)
    y_scr = y2s[-1]
    screened = dfx.is_event(s2.result) & s2.event_mask[0]
    screen_off = screened & (jnp.abs(_screen(t2s[-1], y_scr, args2)) > tol)
    step_limit = step_limit | (lifted & (_step_limit(s2.result) | screen_off))
    finite = jnp.all(jnp.isfinite(y_lof)) & (~lifted | jnp.all(jnp.isfinite(y_scr)))
    # the climb's touchdown event by the hull's height (not by the pitch limit): a bounce
    bounced = no if margins else (dfx.is_event(s2.result) & s2.event_mask[1] & ~screened
                                  & (jnp.abs(_body(y_scr).pitch) <= PITCH_LIMIT) & jnp.all(jnp.isfinite(y_scr)))
    status = jnp.select(
        [~finite | (failed & ~jnp.all(jnp.isfinite(y_lof))), failed, bow_under, porpoising, step_limit, ~lifted,
         bounced, ~screened],
        [Status.NON_FINITE, Status.DIVERGED, Status.BOW_IMMERSED, Status.PORPOISING, Status.STEP_LIMIT,
         Status.NO_LIFTOFF, Status.BOUNCED, Status.NO_SCREEN],
        Status.LIFTED_OFF,
    )
    lof, scr = unpack(y_lof).body, unpack(y_scr).body
    nan = jnp.asarray(jnp.nan, dtype=y0.dtype)
    lifted_status = reached_liftoff(status)
    reached_screen = status == Status.LIFTED_OFF

    def at_liftoff(x):
        return jnp.where(lifted_status, x, nan)

    def at_screen(x):
        return jnp.where(reached_screen, x, nan)
    history = None
    if n_hist:
        h_t = jnp.concatenate([h1_t, jnp.where(lifted, h2_t, jnp.inf)])
        h_y = jnp.concatenate([h1_rec, h2_rec])
        h_lof = jnp.concatenate([jnp.full(h1_t.shape, args.liftoff_time), jnp.full(h2_t.shape, t0_2)])
        if margins:  # the water run's last state as a last row: its thresholds are judged up to its end
            h_t = jnp.concatenate([h_t, t_lof[None]])
            h_y = jnp.concatenate([h_y, y_lof[None]])
            h_lof = jnp.concatenate([h_lof, args.liftoff_time[None]])
        records = _records(h_t, h_y, h_lof, args, y0, history_forces)
        history = History(time=h_t, records=records)
    if n_hist and "forward_speed" in records:
        n1 = h1_t.shape[0]
        speed_hist = jnp.where(jnp.isfinite(h1_t), jnp.hypot(records["forward_speed"][:n1], records["climb_rate"][:n1]),
                               0.0)
        max_speed = jnp.maximum(jnp.max(speed_hist), jnp.hypot(lof.forward_speed, lof.climb_rate))
    else:
        max_speed = jnp.hypot(lof.forward_speed, lof.climb_rate)
    result = TakeoffResult(
        status=status, liftoff_time=at_liftoff(t_lof), liftoff_distance=at_liftoff(lof.distance),
        liftoff_speed=at_liftoff(jnp.hypot(lof.forward_speed, lof.climb_rate)), liftoff_pitch=at_liftoff(lof.pitch),
        screen_time=at_screen(t2s[-1]), screen_distance=at_screen(scr.distance),
        screen_speed=at_screen(jnp.hypot(scr.forward_speed, scr.climb_rate)),
        max_speed=max_speed, water_end_time=t_lof, liftoff_state=unpack(y_lof),
        num_steps=s1.stats["num_steps"] + s2.stats["num_steps"],
    )
    return result, history


def _simulate(aircraft, *, key=None, table=None, accuracy: Accuracy = Accuracy(),
              differentiation: Differentiation = Differentiation()) -> TakeoffResult:
    """Run one takeoff of ``aircraft`` (an :class:`amphijax.Aircraft`), pure and jittable.

    Args:
        aircraft: the aircraft; differentiable with respect to every float leaf.
        key: a JAX PRNG key for the pilot's visual-cue noise (variance ``pilot.dvarv``) and, with
            a sea in ``[run]`` (``wave_spectrum``), for its realisation (:func:`amphijax.sea.sea_key`:
            one key, one physical situation); None: no cue noise (and the sea of key 0).
        table: a precomputed Michell wave table (built from the hull at rest when None).
        accuracy: tolerances or constant steps (:class:`amphijax.options.Accuracy`).
        differentiation: reverse or forward mode (:class:`amphijax.options.Differentiation`);
            the default picks forward under jax.jvp / jax.jacfwd and reverse otherwise.

    Returns:
        A :class:`TakeoffResult` (no histories: see :func:`amphijax.takeoffs.takeoff`).

    Jitted (``eqx.filter_jit``): compiled once per aircraft structure and options; inside
    another jit, vmap or grad it is inlined.
    """
    result, _ = simulate_with_history(aircraft, key=key, table=table, accuracy=accuracy,
                                      differentiation=differentiation)
    return result


simulate = choose_adjoint(eqx.filter_jit(_simulate))
