"""A design view over the aircraft tree: named parameters, in file units, as one vector.

Every float leaf of an :class:`amphijax.Aircraft` is a design parameter under its aircraft-file
key, ``section.key`` (``"hull.step_x_m"``, ``"mass.cg_x_m"``, ``"pilot.pitch_gain"``), in the
file's unit; one element of an array leaf is ``section.key[i]`` (``"hull.deadrise_deg[10]"``).
Derived parameters (:data:`DERIVED`) move several leaves at once, such as the deadrise at the step
that shifts the whole distribution. ``DesignView([...])`` maps an aircraft to a flat vector and
back, so that ``jax.grad(lambda v: objective(view.apply(ac, v)))(view.values(ac))`` is the
gradient per file unit (m, deg, gain). The view is an ``eqx.Module`` with static names, so a
compiled function that closes over it is cached by them.
"""

from __future__ import annotations

import difflib
import re
from dataclasses import dataclass
from pathlib import Path
from collections.abc import Callable

import equinox as eqx
import jax.numpy as jnp

from .aircraft import sections
from .parameters import described_fields
from .smooth import hermite_interp


@dataclass(frozen=True)
class Parameter:
    """One design parameter: its name (``section.key``), file unit and how to read and move it."""

    name: str
    unit: str  # file unit ("-" for dimensionless)
    section: str  # aircraft-file section
    key: str  # aircraft-file key
    get: Callable  # aircraft -> file-unit scalar
    set: Callable  # (aircraft, file-unit scalar) -> aircraft
    doc: str = ""
    lo: float | int | None = None  # the aircraft file's allowed range [file units] (None: unbounded)
    hi: float | int | None = None


def _leaf_parameter(section, attr, name, f, index=None) -> Parameter:
    def checked(leaf):
        if leaf is None:
            raise ValueError(f"design parameter {section}.{f.key}: this aircraft has none (absent from its file)")
        if index is not None and not -leaf.shape[0] <= index < leaf.shape[0]:
            raise IndexError(f"design parameter {section}.{f.key}[{index}]: the aircraft has {leaf.shape[0]} values")
        return leaf

    def path(ac):
        leaf = checked(getattr(getattr(ac, attr), name))
        return leaf if index is None else leaf[index]

    def get(ac):
        return path(ac) / f.scale

    def set_(ac, v):
        part = getattr(ac, attr)
        leaf = checked(getattr(part, name))
        new = jnp.asarray(v, dtype=jnp.result_type(leaf)) * f.scale
        if index is not None:
            new = leaf.at[index].set(new)
        return eqx.tree_at(lambda a: getattr(getattr(a, attr), name), ac, new)

    label = f"{section}.{f.key}" + ("" if index is None else f"[{index}]")
    return Parameter(label, f.unit or "-", section, f.key, get, set_, f.doc, f.lo, f.hi)


def _float_leaves() -> dict[str, tuple]:
    """file-key name -> (section, attribute, field name, Field) of every differentiable leaf."""
    out = {}
    for section, (attr, cls) in sections().items():
        for name, f in described_fields(cls):
            if not f.static and f.kind in ("float", "array"):
                out[f"{section}.{f.key}"] = (section, attr, name, f)
    return out


LEAVES = _float_leaves()


def _step_deadrise_get(ac):
    h = ac.hull
    return jnp.degrees(hermite_interp(h.step_x, h.station_x, h.deadrise))


def _step_deadrise_set(ac, v):
    shift = jnp.radians(v) - hermite_interp(ac.hull.step_x, ac.hull.station_x, ac.hull.deadrise)
    return eqx.tree_at(lambda a: a.hull.deadrise, ac, ac.hull.deadrise + shift)


#: Parameters that move several leaves; set after the leaf parameters of the same view.
DERIVED: dict[str, Parameter] = {
    "hull.step_deadrise_deg": Parameter(
        "hull.step_deadrise_deg", "deg", "hull", "deadrise_deg", _step_deadrise_get, _step_deadrise_set,
        "deadrise at the step; shifts the whole deadrise distribution",
        LEAVES["hull.deadrise_deg"][3].lo, LEAVES["hull.deadrise_deg"][3].hi),
}

_INDEXED = re.compile(r"^(?P<base>[a-z_]+\.[a-z0-9_]+)\[(?P<i>-?\d+)\]$")


def parameter(name: str) -> Parameter:
    """The design parameter called ``name`` (``section.key``, ``section.key[i]`` or derived).

    Raises:
        KeyError: with the nearest known names, for an unknown or non-scalar name.
    """
    if name in DERIVED:
        return DERIVED[name]
    m = _INDEXED.match(name)
    base = m.group("base") if m else name
    if base in LEAVES:
        section, attr, field_name, f = LEAVES[base]
        if f.kind == "array" and m is None:
            raise KeyError(f"design parameter {name!r} is an array: name one element, e.g. '{name}[0]'")
        if f.kind != "array" and m is not None:
            raise KeyError(f"design parameter {base!r} is a scalar: drop the index")
        return _leaf_parameter(section, attr, field_name, f, None if m is None else int(m.group("i")))
    near = difflib.get_close_matches(name, known_names(), n=3, cutoff=0.5)
    raise KeyError(f"unknown design parameter {name!r}" + (f"; did you mean {near}?" if near else "")
                   + " (names are aircraft-file keys, section.key, e.g. 'hull.step_x_m')")


def known_names(aircraft=None) -> list[str]:
    """Every scalar design name (array leaves listed by their base name with ``[i]``); with
    ``aircraft``, only those it has (optional fields absent from its file are left out)."""
    leaves = [n for n in LEAVES if aircraft is None or _present(aircraft, n)]
    names = [n + ("[i]" if LEAVES[n][3].kind == "array" else "") for n in leaves]
    return sorted(names + list(DERIVED))


def _present(aircraft, name) -> bool:
    _, attr, field_name, _ = LEAVES[name]
    return getattr(getattr(aircraft, attr), field_name) is not None


class DesignView(eqx.Module):
    """Named scalar parameters of an aircraft as one flat vector (file units).

    Args:
        names: design names (see the module docstring).
    """

    names: tuple = eqx.field(static=True, converter=tuple)

    def __check_init__(self):
        for n in self.names:
            parameter(n)  # raises KeyError naming the fix

    @property
    def parameters(self) -> tuple[Parameter, ...]:
        """The :class:`Parameter` of each name, in order."""
        return tuple(parameter(n) for n in self.names)

    @property
    def units(self) -> tuple[str, ...]:
        """File unit of each parameter."""
        return tuple(p.unit for p in self.parameters)

    def values(self, ac):
        """The parameters of ``ac`` as one vector [file units]."""
        return jnp.stack([jnp.asarray(p.get(ac)) for p in self.parameters])

    def apply(self, ac, vector):
        """``ac`` with the parameters set to ``vector`` [file units] (derived ones last)."""
        params = self.parameters
        order = sorted(range(len(params)), key=lambda i: params[i].name in DERIVED)
        for i in order:
            ac = params[i].set(ac, vector[i])
        return ac


def moves_hull_at_rest(names) -> bool:
    """Whether moving these parameters can change the hull's offsets or its rest attitude
    (and with them the Michell wave table built there)."""
    free_sections = ("pilot", "propulsion", "aerodynamics", "hydrodynamics", "run")
    return any(parameter(n).section not in free_sections for n in names)


def write_values(path, updates: dict[str, float]) -> None:
    """Rewrite scalar design values (``{"propulsion.thrust_scale": 1.02}``) in a TOML file in
    place, keeping its comments and layout."""
    import tomlkit

    doc = tomlkit.parse(Path(path).read_text(encoding="utf-8"))
    for name, value in updates.items():
        p = parameter(name)
        if name in DERIVED or _INDEXED.match(name) or p.key not in doc.get(p.section, {}):
            raise KeyError(f"{path}: {name} is not a scalar line of the file")
        doc[p.section][p.key] = float(f"{value:.6g}")
    Path(path).write_text(tomlkit.dumps(doc), encoding="utf-8")


__all__ = ["DERIVED", "DesignView", "Parameter", "known_names", "moves_hull_at_rest", "parameter",
           "write_values"]
