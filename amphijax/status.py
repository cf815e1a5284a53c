"""How a takeoff ended: :class:`Status`, an enumeration that carries its words.

Traced code returns the integer value of a member (a status per takeoff, as diffrax returns its
``RESULTS``); :class:`Status` turns it back into its label, what happened and what to change. This
module is the only place a status message is written.
"""

from __future__ import annotations

import enum


class Status(enum.IntEnum):
    """The outcome of one takeoff, with ``label`` (short), ``message`` (what happened) and
    ``advice`` (what to change)."""

    LIFTED_OFF = (0, "lifted off", "liftoff and screen height reached", "")
    NO_LIFTOFF = (1, "no liftoff by the end time", "the aircraft was still on the water at the end time",
                  "more thrust, less weight or drag, a higher pitch reference, or a later end time")
    PORPOISING = (2, "porpoising", "pitch oscillated more than 1° about its 2 s mean on the water",
                  "move the CG, fly a trim inside the porpoising limits, or lower the pilot's gains")
    DIVERGED = (3, "diverged", "pitch beyond ±20° or the hull more than 4 m under water (nose-in, stall or "
                "sinking)", "check the CG, the pitch reference and the elevator limits")
    NON_FINITE = (4, "non-finite state", "the state became NaN or infinite",
                  "check the aircraft's numbers for values far outside their usual range")
    STEP_LIMIT = (5, "step limit reached", "the integrator or the event root find hit its step limit "
                  "(stiff or chattering dynamics)", "raise Accuracy.max_steps or look for a chattering input")
    NO_SCREEN = (6, "no screen height", "lifted off but pitched beyond ±20° in the climb or did not reach the "
                 "screen height within 30 s", "more thrust or a different climb pitch")
    BOUNCED = (7, "bounced", "lifted off, then the hull touched the water (or a wave) again before the screen "
               "height", "a higher liftoff speed or pitch, a steeper climb, or calmer water")
    BOW_IMMERSED = (8, "bow immersed", "the bow's deck edge went under the (local) water surface on the water run "
                    "(green water over the bow)", "a higher bow deck, the CG further aft, a higher pitch reference at "
                    "low speed, or calmer water")

    def __new__(cls, value: int, label: str, message: str, advice: str):
        """A member with its integer value and its words."""
        member = int.__new__(cls, value)
        member._value_ = value
        member.label = label
        member.message = message
        member.advice = advice
        return member

    @property
    def lifted_off(self) -> bool:
        """Whether the water run ended in a liftoff (the liftoff quantities exist)."""
        return bool(reached_liftoff(self))

    def describe(self, *, speed_mps=None, resistance_n=None, thrust_n=None, end_time_s=None) -> str:
        """One line on why the takeoff did not end well and what to change ('' when it lifted off).

        For :attr:`NO_LIFTOFF`, the speed reached [m/s], the water and air resistance [N] against
        the thrust [N] there and the end time [s] are given when known.
        """
        if self is Status.LIFTED_OFF:
            return ""
        if self is Status.NO_LIFTOFF and speed_mps is not None:
            what = (f"reached {speed_mps:.1f} m/s by {end_time_s:g} s; water and air resistance "
                    f"{resistance_n / 1e3:.0f} kN against thrust {thrust_n / 1e3:.0f} kN there")
        else:
            what = self.message
        return f"{what}: {self.advice}"


def reached_liftoff(code):
    """Whether a status (a member, or the integer values in traced code) reached liftoff: the
    liftoff quantities exist. The one definition, for :attr:`Status.lifted_off` and the solve."""
    return (code == Status.LIFTED_OFF) | (code == Status.NO_SCREEN) | (code == Status.BOUNCED)


#: Statuses that say nothing about the aircraft (the solver stopped): neither safe nor unsafe.
UNRESOLVED = (Status.STEP_LIMIT, Status.NON_FINITE)

#: Labels by integer value, for tables of many takeoffs.
LABELS = tuple(s.label for s in Status)


def status_fractions(status) -> dict[str, float]:
    """The share of an array of status values in each status, by label (every status listed,
    zeros included; all zeros for an empty array)."""
    import numpy as np

    st = np.asarray(status).astype(np.int64).ravel()
    counts = np.bincount(st, minlength=len(LABELS))
    n = max(st.size, 1)
    return {LABELS[i]: float(counts[i]) / n for i in range(len(LABELS))}
