"""A design view over the aircraft tree: named scalar parameters, in file units, as one vector.

``DesignView(["step_position_m", "deadrise_deg", "cg_x_m"])`` maps an :class:`Aircraft` to a flat
vector and back, so that ``jax.grad(lambda v: objective(view.apply(ac, v)))(view.values(ac))``
gives the gradient in engineering units (m, deg, gain) in one line. Each parameter names the
leaf it moves and the aircraft-file key it writes.
"""

import re
from dataclasses import dataclass
from pathlib import Path
from typing import Callable

import equinox as eqx
import jax.numpy as jnp
import numpy as np

from .smooth import hermite_interp


@dataclass(frozen=True)
class Parameter:
    name: str
    unit: str
    section: str  # aircraft-file section
    key: str  # aircraft-file key
    get: Callable  # aircraft -> file-unit scalar
    set: Callable  # (aircraft, file-unit scalar) -> aircraft
    doc: str = ""


def _leaf(name, unit, section, key, path, scale=1.0, doc=""):
    def get(ac):
        return path(ac) / scale

    def set_(ac, v):
        return eqx.tree_at(path, ac, jnp.asarray(v, dtype=jnp.result_type(path(ac))) * scale)

    return Parameter(name, unit, section, key, get, set_, doc)


def _deadrise_get(ac):
    h = ac.hull
    return jnp.degrees(hermite_interp(h.step_x, h.station_x, h.deadrise))


def _deadrise_set(ac, v):
    shift = jnp.radians(v) - hermite_interp(ac.hull.step_x, ac.hull.station_x, ac.hull.deadrise)
    return eqx.tree_at(lambda a: a.hull.deadrise, ac, ac.hull.deadrise + shift)


_DEG = float(np.pi / 180.0)
PARAMETERS: dict[str, Parameter] = {
    p.name: p
    for p in [
        _leaf("step_position_m", "m", "hull", "step_x_m", lambda a: a.hull.step_x, doc="main step, hull frame"),
        _leaf("step_depth_m", "m", "hull", "step_depth_m", lambda a: a.hull.step_depth),
        Parameter("deadrise_deg", "deg", "hull", "deadrise_deg", _deadrise_get, _deadrise_set,
                  "deadrise at the step; moves the whole deadrise distribution"),
        _leaf("afterbody_keel_angle_deg", "deg", "hull", "afterbody_keel_angle_deg",
              lambda a: a.hull.afterbody_keel_angle, _DEG),
        _leaf("cg_x_m", "m", "mass", "cg_x_m", lambda a: a.mass.cg_x),
        _leaf("cg_z_m", "m", "mass", "cg_z_m", lambda a: a.mass.cg_z),
        _leaf("mass_kg", "kg", "mass", "mass_kg", lambda a: a.mass.mass),
        _leaf("pitch_gain", "-", "pilot", "pitch_gain", lambda a: a.pilot.pitch_gain, doc="K_θ"),
        _leaf("rate_gain", "-", "pilot", "rate_gain", lambda a: a.pilot.rate_gain, doc="K_q"),
        _leaf("pitch_integral_gain_per_s", "1/s", "pilot", "pitch_integral_gain_per_s", lambda a: a.pilot.integral_gain),
        _leaf("gain_reduction", "-", "pilot", "gain_reduction", lambda a: a.pilot.gain_reduction, doc="f"),
        _leaf("speed_gain_per_mps", "1/(m/s)", "pilot", "speed_gain_per_mps", lambda a: a.pilot.speed_gain,
              doc="K_V, the speed loop on the throttle"),
        _leaf("throttle_ramp_time_s", "s", "pilot", "throttle_ramp_time_s", lambda a: a.pilot.throttle_ramp_time),
        _leaf("thrust_scale", "-", "propulsion", "thrust_scale", lambda a: a.propulsion.thrust_scale),
        _leaf("idle_throttle", "-", "propulsion", "idle_throttle", lambda a: a.propulsion.idle_throttle),
        _leaf("wave_resistance_factor", "-", "hydrodynamics", "wave_resistance_factor", lambda a: a.hydro.wave_factor),
        _leaf("form_factor", "-", "hydrodynamics", "form_factor", lambda a: a.hydro.form_factor, doc="k"),
        _leaf("pitch_damping_cmqw", "-", "hydrodynamics", "pitch_damping_cmqw", lambda a: a.hydro.pitch_damping),
        _leaf("bow_coefficient_deg", "deg", "hydrodynamics", "bow_coefficient_deg", lambda a: a.hydro.bow_coefficient, _DEG),
        _leaf("lift_at_zero_alpha", "-", "aerodynamics", "lift_at_zero_alpha", lambda a: a.aero.lift_zero),
        _leaf("moment_zero", "-", "aerodynamics", "moment_zero", lambda a: a.aero.moment_zero),
        _leaf("elevator_trim_deg", "deg", "pilot", "elevator_trim_deg", lambda a: a.pilot.elevator_trim, _DEG),
    ]
}


class DesignView:
    """Named scalar parameters of an aircraft as one flat vector (file units)."""

    def __init__(self, names):
        unknown = [n for n in names if n not in PARAMETERS]
        if unknown:
            raise KeyError(f"unknown design parameter(s) {unknown}; known: {sorted(PARAMETERS)}")
        self.names = tuple(names)
        self.parameters = tuple(PARAMETERS[n] for n in names)

    @property
    def units(self):
        return tuple(p.unit for p in self.parameters)

    def values(self, ac):
        return jnp.stack([jnp.asarray(p.get(ac)) for p in self.parameters])

    def apply(self, ac, vector):
        # deadrise is "deadrise at the step": set it after the step has moved
        order = sorted(range(len(self.parameters)), key=lambda i: self.parameters[i].name == "deadrise_deg")
        for i in order:
            ac = self.parameters[i].set(ac, vector[i])
        return ac


def write_values(path, updates: dict[tuple[str, str], float]) -> None:
    """Rewrite scalar ``key = value`` lines of a TOML file in place, keeping its comments."""
    text = Path(path).read_text()
    lines = text.splitlines(keepends=True)
    section = None
    done = set()
    for i, line in enumerate(lines):
        m = re.match(r"\s*\[([^\]]+)\]", line)
        if m:
            section = m.group(1).strip()
            continue
        m = re.match(r"(\s*)([A-Za-z0-9_]+)(\s*=\s*)([^#\n]*?)(\s*(#.*)?)(\n?)$", line)
        if m and (section, m.group(2)) in updates:
            value = updates[(section, m.group(2))]
            lines[i] = f"{m.group(1)}{m.group(2)}{m.group(3)}{value:.6g}{m.group(5)}{m.group(7)}"
            done.add((section, m.group(2)))
    missing = set(updates) - done
    if missing:
        raise KeyError(f"{path}: keys not found as scalar lines: {sorted(missing)}")
    Path(path).write_text("".join(lines))
