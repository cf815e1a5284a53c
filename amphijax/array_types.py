"""The array types of amphijax's signatures, in one place (jaxtyping; checked with beartype in the
tests). Units are in the docstrings and field comments, not in the types."""

from jaxtyping import Array, Float, Int

#: A scalar float array (a parameter leaf, one state variable, one force) [SI].
Scalar = Float[Array, ""]
#: A float array of any leading shape: a state variable of one takeoff (shape ()), of a history
#: (shape [n]) or of a batch.
Batched = Float[Array, "*batch"]
#: Values along the hull's stations or quadrature points.
Stations = Float[Array, " n"]
#: An integer status value of :class:`amphijax.status.Status` (any leading shape).
StatusValue = Int[Array, "*batch"]

__all__ = ["Array", "Batched", "Float", "Int", "Scalar", "StatusValue", "Stations"]
