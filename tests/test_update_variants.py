"""benchmarks/update_variants.py times the agent's arithmetic: each variant ends at the agent's weights."""

import sys
from pathlib import Path

import numpy as np
import pytest
import tensorflow as tf

sys.path.insert(0, str(Path(__file__).resolve().parent.parent / "benchmarks"))
import update_variants  # noqa: E402


@pytest.fixture(scope="module")
def agents_steps():
    """The agent's own three steps, once (its XLA program compiled once for all the variants): the agent, its
    weights before and after them, the rows they were taken on and their losses."""
    agent = update_variants.filled_agent(seed=3)
    before = {name: net.get_weights() for name, net in agent.networks().items()}
    rows = tf.constant(agent.sample_rows(3, 64))
    losses = [float(x) for x in agent._compiled["learn"](rows)[:2]]
    after = {name: net.get_weights() for name, net in agent.networks().items()}
    return agent, before, after, rows, losses


@pytest.mark.parametrize("variant", update_variants.VARIANTS)
def test_variant_takes_the_agents_steps(variant, agents_steps):
    agent, before, after, rows, agent_losses = agents_steps
    for name, network in agent.networks().items():  # the variant starts where the agent's steps started
        network.set_weights(before[name])
    update = update_variants.PlainUpdate(agent, variant)
    variant_losses = update.learn(rows)
    # Without XLA the products are oneDNN's, and the split gradient sums in another order:
    # both round differently, and Adam's first steps, about the learning rate (1e-3, 2e-3)
    # each, amplify that. A wrong formula is off by a whole step.
    atol = 1e-4 if "graph" in variant or "alone" in variant else 1e-6

    np.testing.assert_allclose([float(x) for x in variant_losses], agent_losses, rtol=1e-4)
    for name in agent.networks():
        ours = update.networks[name].values()
        for start, expected, got in zip(before[name], after[name], ours, strict=True):
            assert np.abs(expected - start).max() > 1e-5  # three steps moved every weight array
            np.testing.assert_allclose(got, expected, rtol=1e-4, atol=atol)


def test_unknown_variant_is_refused():
    with pytest.raises(ValueError, match="unknown variant"):
        update_variants.PlainUpdate(update_variants.filled_agent(), "bfloat16")
