"""The porpoising monitor: two pitch lags whose combination shows only an oscillation.

Part of the state (two first-order lags of the pitch, time constant :data:`PORPOISING_LAG`), so
that porpoising is an event of the solve (:mod:`amphijax.solve`).
"""

import equinox as eqx

from .array_types import Batched

PORPOISING_LAG = 0.5  # time constant of the two pitch lags of the porpoising detector [s]


class Monitors(eqx.Module):
    """Two lags of the pitch [rad]."""

    pitch_lag1: Batched
    pitch_lag2: Batched


def monitor_rates(m: Monitors, pitch) -> Monitors:
    """d/dt of the lags: lag₁ follows θ, lag₂ follows lag₁ (time constant PORPOISING_LAG)."""
    return Monitors(pitch_lag1=(pitch - m.pitch_lag1) / PORPOISING_LAG,
                    pitch_lag2=(m.pitch_lag1 - m.pitch_lag2) / PORPOISING_LAG)


def pitch_oscillation(m: Monitors, pitch):
    """θ − 2·lag₁(θ) + lag₂(θ) [rad]: zero for constant or steadily ramping pitch, so that only
    an oscillation (porpoising, periods of 1-3 s) or a sharp reversal shows."""
    return pitch - 2.0 * m.pitch_lag1 + m.pitch_lag2
