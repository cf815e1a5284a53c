"""What a takeoff records at each saved time: the state, the loads, the load factors and the
pilot's commands (evaluated inside the solve, ``diffrax.SubSaveAt(fn=record)``).

The columns are the state's variables (:data:`amphijax.state.NAMES`) and then
:data:`FORCE_COLUMNS`; every quantity is SI with angles in radians (files and figures convert).
"""

from __future__ import annotations

import numpy as np

from .constants import G
from .dynamics import excess_thrust_load_factor, flight_path_load_factors, forces, load_factors
from .state import NAMES, unpack, variables

#: The record's columns after the state, in order: load factors (body and flight-path axes, and
#: thrust minus drag), thrust and aerodynamic lift and drag [N], water force terms [N], λ [-],
#: water moment and its terms (forebody buoyancy, planing lift, drag and friction; the afterbody;
#: damping), the afterbody's buoyancy and lift [N] and the step's ventilated fraction [-], aerodynamic
#: and thrust moments about the CG [N m], the pilot's pitch reference [rad], airspeed [m/s] and
#: the elevator [rad] and throttle [-] commands.
FORCE_COLUMNS = ("nx", "ny", "nx_flight_path", "ny_flight_path", "nx_excess_thrust", "thrust", "aero_lift",
                 "aero_drag", "buoyancy", "planing_lift", "friction", "afterbody_friction", "pressure_drag", "spray",
                 "wave", "mean_ratio", "water_moment", "buoyancy_moment", "planing_moment", "water_drag_moment",
                 "afterbody_moment", "water_damping_moment", "afterbody_buoyancy", "afterbody_lift", "ventilation",
                 "aero_moment", "thrust_moment", "pitch_reference", "speed",
                 "elevator_command", "throttle_command")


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
               thrust_moment=f.thrust_moment, buoyancy_moment=w.buoyancy_moment, planing_moment=w.planing_moment,
               water_drag_moment=w.drag_moment, afterbody_moment=w.afterbody_moment,
               water_damping_moment=w.damping_moment, afterbody_buoyancy=w.afterbody_buoyancy,
               afterbody_lift=w.afterbody_lift, ventilation=w.ventilation,
               pitch_reference=f.pitch_ref, speed=f.airspeed, elevator_command=f.elevator_cmd,
               throttle_command=f.throttle_cmd)
    return out


def record_state(t, y, args) -> dict:
    """The state's variables alone at time ``t`` [s] (name -> value)."""
    return variables(unpack(y))


def finite_histories(time, records, water_end_time) -> dict[str, np.ndarray]:
    """The saved rows that were reached, as NumPy arrays: ``time``, every record and
    ``on_water`` (before the water run ended [s]: the liftoff, or where a failed run stopped)."""
    t = np.asarray(time)
    ok = np.isfinite(t)
    out = {"time": t[ok]}
    order = [k for k in NAMES + FORCE_COLUMNS if k in records]  # jax.tree.map sorts the dict's keys
    out.update({k: np.asarray(records[k])[ok] for k in order})
    out["on_water"] = out["time"] < float(water_end_time)
    return out
