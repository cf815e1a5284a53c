"""What a takeoff records at each saved time: the state, the loads, the load factors and the
pilot's commands (evaluated inside the solve, ``diffrax.SubSaveAt(fn=record)``).

Column names and units are those of :data:`COLUMNS`; every quantity is SI with angles in
radians (files and figures convert).
"""

from __future__ import annotations

import numpy as np

from .constants import G
from .dynamics import excess_thrust_load_factor, flight_path_load_factors, forces, load_factors
from .state import unpack, variables


def record(t, y, args) -> dict:
    """The history record at time ``t`` [s] of the flat state ``y`` (see the module docstring)."""
    s = unpack(y)
    f = forces(t, s, args)
    weight = args.aircraft.mass.mass * G
    nx, ny = load_factors(f, weight)
    nx_path, ny_path = flight_path_load_factors(f, weight)
    w = f.water
    out = variables(s)
    out.update(nx=nx, ny=ny, nx_flight_path=nx_path, ny_flight_path=ny_path,
               nx_excess_thrust=excess_thrust_load_factor(f, weight), thrust=f.thrust,
               aero_lift=f.lift, aero_drag=f.drag, buoyancy=w.buoyancy, planing_lift=w.planing_lift,
               friction=w.friction, afterbody_friction=w.afterbody_friction,
               pressure_drag=w.pressure_drag, spray=w.spray, wave=w.wave,
               mean_ratio=w.mean_ratio, water_moment=w.moment, aero_moment=f.aero_moment,
               pitch_reference=f.pitch_ref, speed=f.airspeed, elevator_command=f.elevator_cmd,
               throttle_command=f.throttle_cmd)
    return out


def record_state(t, y, args) -> dict:
    """The state's variables alone at time ``t`` [s] (name -> value)."""
    return variables(unpack(y))


def finite_histories(time, records, liftoff_time) -> dict[str, np.ndarray]:
    """The saved rows that were reached, as NumPy arrays: ``time``, every record and
    ``on_water`` (before liftoff)."""
    t = np.asarray(time)
    ok = np.isfinite(t)
    out = {"time": t[ok]}
    out.update({k: np.asarray(v)[ok] for k, v in records.items()})
    out["on_water"] = out["time"] < float(liftoff_time)
    return out
