"""Cost of one full design gradient against one forward takeoff (float64).

The gradient of the liftoff distance with respect to every design parameter of
amphijax.sensitivity.DEFAULT_DESIGN (8), with its value, against the forward takeoff alone, all
jitted and warm, in both AD modes: reverse (jax.value_and_grad, RecursiveCheckpointAdjoint with
a checkpoint per step) and forward (jax.jacfwd, diffrax.ForwardMode: the mode
amphijax.sensitivity.design_jacobian uses). ``grad_cost_ratio`` is the cheaper of the two (measured:
reverse 4.0x, forward 4.5x at 8 parameters); both are saved. Writes benchmarks/results/grad_cost.json.
"""

import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
from _common import save, timed  # noqa: E402

import jax  # noqa: E402

jax.config.update("jax_enable_x64", True)

import equinox as eqx  # noqa: E402
import numpy as np  # noqa: E402

from amphijax import Accuracy, Differentiation, load_aircraft, simulate  # noqa: E402
from amphijax.design import DesignView  # noqa: E402
from amphijax.sensitivity import DEFAULT_DESIGN  # noqa: E402


def main():
    ac = load_aircraft("ag600-class")
    view = DesignView(DEFAULT_DESIGN)
    v0 = view.values(ac)
    rows = {}
    for label, accuracy in (("default", Accuracy()), ("tight", Accuracy(rtol=1e-10, atol=1e-12, max_steps=16384))):
        def distance(v, a=accuracy, mode="reverse"):
            return simulate(view.apply(ac, v), accuracy=a, differentiation=Differentiation(mode=mode)).liftoff_distance

        fwd = eqx.filter_jit(distance)
        rev = eqx.filter_jit(jax.value_and_grad(distance))
        jfw = eqx.filter_jit(jax.jacfwd(lambda v: (lambda d: (d, d))(distance(v, mode="forward")), has_aux=True))
        c_f, t_f = timed(fwd, v0)
        c_r, t_r = timed(rev, v0)
        c_j, t_j = timed(jfw, v0)
        g_r, g_j = np.asarray(rev(v0)[1]), np.asarray(jfw(v0)[0])
        agree = float(np.max(np.abs(g_r - g_j) / np.abs(g_r)))
        rows[label] = {"forward_s": t_f, "reverse_gradient_s": t_r, "forward_mode_gradient_s": t_j,
                       "reverse_ratio": t_r / t_f, "forward_mode_ratio": t_j / t_f, "ratio": min(t_r, t_j) / t_f,
                       "reverse_vs_forward_mode_max_rel_diff": agree,
                       "forward_compile_s": c_f, "reverse_compile_s": c_r, "forward_mode_compile_s": c_j,
                       "parameters": list(view.names)}
        print(f"{label:8s} takeoff {1e3 * t_f:7.1f} ms   reverse value+grad {1e3 * t_r:7.1f} ms ({t_r / t_f:4.2f}x)   "
              f"forward-mode jacfwd {1e3 * t_j:7.1f} ms ({t_j / t_f:4.2f}x)   modes agree to {agree:.1e}   "
              f"(compile {c_f:4.1f} / {c_r:4.1f} / {c_j:4.1f} s)")
    return save("grad_cost", {"grad_cost_ratio": rows["default"]["ratio"],
                              "grad_cost_mode": "forward" if rows["default"]["forward_mode_ratio"]
                              <= rows["default"]["reverse_ratio"] else "reverse", "cases": rows})


if __name__ == "__main__":
    main()
