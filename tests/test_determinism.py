"""Determinism: the same inputs and seed give the same takeoffs whatever the batch size, the
chunking or the number of devices (per-sample keys from fold_in(seed, index)).

Known limit: the same batch composition is bit-identical, but a different grouping (a batch of
4 against two of 2, or the 2-device split) differs in the last digits (≈1e-11 relative): under
vmap the event's root find iterates until every element of the batch has converged, so an
element's refined liftoff time depends on its companions, and the hull quadrature is one dot
product whose CPU kernel sums in an order that depends on the batch width. The tests pin that
bound; ``amphijax.sweep`` feeds every batch through one fixed width (``lanes``), which is why its
results are bit-identical over batch size, chunking and devices (tests/test_sweep.py)."""

import equinox as eqx
import jax
import jax.numpy as jnp
import jax.random as jr
import numpy as np
import pytest
from jax.sharding import AxisType, NamedSharding
from jax.sharding import PartitionSpec as P

from amphijax import load_aircraft, simulate
from amphijax.solve import rest_wave_table

N = 4


@pytest.fixture(scope="module")
def setup():
    ac = load_aircraft("ag600-class")
    ac = eqx.tree_at(lambda a: a.pilot.dvarv, ac, jnp.asarray(0.02))
    table = rest_wave_table(ac)
    keys = jax.vmap(lambda i: jr.fold_in(jr.key(1234), i))(jnp.arange(N))

    @eqx.filter_jit
    def batch(ac, keys):
        return jax.vmap(lambda k: simulate(ac, key=k, table=table).liftoff_distance)(keys)

    return ac, keys, batch


def test_batch_size_and_chunks(setup):
    ac, keys, batch = setup
    whole = np.asarray(batch(ac, keys))
    chunks = np.concatenate([np.asarray(batch(ac, keys[i:i + 2])) for i in range(0, N, 2)])
    np.testing.assert_allclose(chunks, whole, rtol=1e-9, atol=0)
    again = np.concatenate([np.asarray(batch(ac, keys[i:i + 2])) for i in range(0, N, 2)])
    assert np.array_equal(chunks, again)  # the same grouping: bit for bit
    assert len(set(whole.tolist())) == N  # the noise really differs between samples


def test_two_devices(setup):
    ac, keys, batch = setup
    assert len(jax.devices()) >= 2
    mesh = jax.make_mesh((2,), ("batch",), axis_types=(AxisType.Auto,))
    sharded = jax.device_put(keys, NamedSharding(mesh, P("batch")))
    one = np.asarray(batch(ac, keys))
    two = batch(ac, sharded)
    assert len(two.sharding.device_set) == 2
    np.testing.assert_allclose(np.asarray(two), one, rtol=1e-9, atol=0)
