"""The error mode of equinox's runtime checks inside amphijax's own calls, and nowhere else.

Errors are values in amphijax: a takeoff that fails gets a status, never an exception. The
runtime checks that diffrax, optimistix and lineax make (``equinox.error_if``) are therefore
traced in equinox's ``"nan"`` mode inside amphijax's calls: a failing check returns NaN, which
the status reports, and the compiled programs carry no host callbacks, so JAX's persistent
compilation cache can keep them (measured: with ``"raise"`` a takeoff's program holds two
``pure_callback`` s and a gradient's are not cached).

The mode is set only while amphijax traces its own functions (:func:`scoped`), and restored
after: importing amphijax changes no environment variable and no other package's behaviour. An
``EQX_ON_ERROR`` set in the environment wins (``EQX_ON_ERROR=raise`` to debug). A gradient the
caller takes of :func:`amphijax.simulate` with ``jax.grad`` traces its backward pass after
amphijax's call has returned, so that part follows the caller's own mode; amphijax's own gradient
functions (:mod:`amphijax.sensitivity`, :mod:`amphijax.montecarlo`) trace both passes inside.
"""

import contextlib
import functools
import os

#: equinox's error mode inside amphijax's calls
MODE = "nan"


@contextlib.contextmanager
def package_error_mode():
    """Inside: equinox's runtime checks traced in :data:`MODE` (unless ``EQX_ON_ERROR`` is set in
    the environment); the previous mode is restored on exit."""
    if "EQX_ON_ERROR" in os.environ:
        yield
        return
    import equinox._errors as errors  # the module global equinox reads when it traces a check

    old = errors.EQX_ON_ERROR
    errors.EQX_ON_ERROR = MODE
    try:
        yield
    finally:
        errors.EQX_ON_ERROR = old


def scoped(fn):
    """``fn`` run (and so traced) inside :func:`package_error_mode`."""
    @functools.wraps(fn)
    def wrapper(*args, **kwargs):
        with package_error_mode():
            return fn(*args, **kwargs)

    return wrapper
