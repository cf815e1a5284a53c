"""amphijax: differentiable water-takeoff simulation of flying boats, in JAX.

The method is the "digital virtual flight" of Wang et al. (2020), Chinese Journal of
Aeronautics 33(12), doi:10.1016/j.cja.2020.03.019. :func:`takeoff` runs one takeoff with its
histories and indicators; :func:`simulate` is the pure, jittable solve underneath (for
gradients and batches, :mod:`amphijax.sweep`). Enable float64
(``jax.config.update("jax_enable_x64", True)``) for gradient checks; float32 is fine for large
sweeps.
"""

# Importing amphijax changes no environment variable and no other package's settings: the
# error mode of equinox's runtime checks is set only inside amphijax's own calls
# (amphijax.error_mode).

from .aircraft import Aircraft as Aircraft  # noqa: E402
from .aircraft import load_aircraft as load_aircraft  # noqa: E402
from .aircraft import save_aircraft as save_aircraft  # noqa: E402
from .design import DesignView as DesignView  # noqa: E402
from .hull import Hull as Hull  # noqa: E402
from .hull import flotation as flotation  # noqa: E402
from .hull import hydrostatics as hydrostatics  # noqa: E402
from .options import Accuracy as Accuracy  # noqa: E402
from .options import Differentiation as Differentiation  # noqa: E402
from .options import Output as Output  # noqa: E402
from .solve import TakeoffResult as TakeoffResult  # noqa: E402
from .solve import simulate as simulate  # noqa: E402
from .state import State as State  # noqa: E402
from .status import Status as Status  # noqa: E402
from .steady import PlaningCase as PlaningCase  # noqa: E402
from .steady import solve_planing as solve_planing  # noqa: E402
from .takeoffs import Takeoff as Takeoff  # noqa: E402
from .takeoffs import takeoff as takeoff  # noqa: E402
from .validation import InputError as InputError  # noqa: E402

__version__ = "0.1.0"

__all__ = [
    "Accuracy", "Aircraft", "DesignView", "Differentiation", "Hull", "InputError", "Output", "PlaningCase", "State",
    "Status", "Takeoff", "TakeoffResult", "flotation", "hydrostatics", "load_aircraft", "save_aircraft", "simulate",
    "solve_planing", "takeoff",
]
