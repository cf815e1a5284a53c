"""The paper's §5 indicators of a takeoff, from its result and histories (Fig. 7), and the
flight-test numbers they are compared with."""

import tomllib
from importlib import resources

import numpy as np

INDICATORS = (
    ("liftoff_time_s", "liftoff time", "s"),
    ("liftoff_velocity_mps", "liftoff velocity", "m/s"),
    ("liftoff_distance_m", "liftoff distance", "m"),
    ("screen_time_s", "time to screen height", "s"),
    ("screen_velocity_mps", "velocity at screen height", "m/s"),
    ("pitch_peak_time_s", "time of pitch peak", "s"),
    ("pitch_peak_deg", "peak pitch", "deg"),
    ("pitch_rate_max_dps", "max pitch rate (water run)", "deg/s"),
    ("pitch_liftoff_deg", "pitch at liftoff", "deg"),
    ("nx_max", "max load factor n_x (body axis)", "-"),
    ("nx_max_time_s", "time of max n_x", "s"),
    ("ny_min", "min load factor n_y (water run)", "-"),
)


def flight_test(name: str = "wang2020") -> dict:
    """A packaged flight test's numbers (amphijax/data/flight_test/NAME.toml; ``wang2020``: the
    paper's flight test and its own simulation)."""
    text = (resources.files("amphijax") / "data" / "flight_test" / f"{name}.toml").read_text(encoding="utf-8")
    return tomllib.loads(text)


def compute_indicators(result, hist) -> dict[str, float]:
    """The 12 indicators of the paper's §5, from the result and its histories.

    Pitch peak, maximum pitch rate and the load-factor extremes are taken over the water run
    (the paper's hump-phase quantities); n_y's minimum skips the first 2 s of start transient.
    A quantity over saved rows that do not exist (a run that failed before its first saved
    row) is NaN, which :func:`amphijax.takeoffs.takeoff` reports as absent.
    """
    t = hist["time"]
    water = hist["on_water"]
    th = np.degrees(hist["pitch"])
    q = np.degrees(hist["pitch_rate"])
    nan = float("nan")

    def at_max(values, mask):
        """(time, value) at the maximum of ``values`` over ``mask``, NaN where the mask is empty."""
        if not mask.any():
            return nan, nan
        i = int(np.argmax(np.where(mask, values, -np.inf)))
        return float(t[i]), float(values[i])

    pitch_peak_time, pitch_peak = at_max(th, water)
    nx_time, nx_max = at_max(hist["nx"], water)
    ny_mask = water & (t > 2.0)
    return {
        "liftoff_time_s": float(result.liftoff_time),
        "liftoff_velocity_mps": float(result.liftoff_speed),
        "liftoff_distance_m": float(result.liftoff_distance),
        "screen_time_s": float(result.screen_time),
        "screen_velocity_mps": float(result.screen_speed),
        "pitch_peak_time_s": pitch_peak_time,
        "pitch_peak_deg": pitch_peak,
        "pitch_rate_max_dps": at_max(q, water)[1],
        "pitch_liftoff_deg": float(np.degrees(result.liftoff_pitch)),
        "nx_max": nx_max,
        "nx_max_time_s": nx_time,
        "ny_min": float(np.min(np.where(ny_mask, hist["ny"], np.inf))) if ny_mask.any() else nan,
    }
