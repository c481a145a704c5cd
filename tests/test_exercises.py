"""The exercises are generated from the solutions, and their check cells judge fairly."""

import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from ddpg_tf.course.exercise import (
    agents_made,
    check,
    is_done,
    name_the_mistake,
    needs_numpy,
    runs_recorded,
    settings_of,
    shapes_in,
)
from ddpg_tf.course.exercise_agents import check_agent, fill, perturb_targets, stored

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT / "tools"))
from make_exercises import strip_solutions  # noqa: E402


def test_committed_exercises_are_generated_from_the_current_solutions():
    result = subprocess.run([sys.executable, "tools/make_exercises.py", "--check"], cwd=ROOT,
                            capture_output=True, text=True, timeout=120)  # fmt: skip
    assert result.returncode == 0, result.stdout + result.stderr


def test_every_solution_has_its_exercise():
    solutions = {p.name for p in (ROOT / "solutions").glob("[0-9]*.py")}
    exercises = {p.name for p in (ROOT / "exercises").glob("[0-9]*.py")}
    assert solutions == exercises


def test_solution_blocks_become_placeholders_at_their_indentation():
    source = "def f(x):\n    ### BEGIN SOLUTION\n    return x + 1\n    ### END SOLUTION\n\nprint(f)"
    assert strip_solutions(source) == (
        "def f(x):\n    # YOUR CODE HERE\n    raise NotImplementedError()\n\nprint(f)"
    )


@pytest.mark.parametrize(
    "source",
    ["### END SOLUTION", "### BEGIN SOLUTION\nx = 1", "### BEGIN SOLUTION\n### BEGIN SOLUTION"],
)
def test_unbalanced_markers_are_an_error(source):
    with pytest.raises(ValueError):
        strip_solutions(source)


def test_check_reports_each_outcome_in_one_line(capsys):
    def unfinished():
        raise NotImplementedError()

    def wrong():
        raise AssertionError("expected 3")  # a bare assert would get pytest's rewritten message

    assert check("task 1", lambda: None) is True
    assert check("task 2", unfinished) is False
    assert check("task 3", wrong) is False
    assert check("task 4", lambda: 1 / 0) is False
    lines = capsys.readouterr().out.splitlines()
    assert lines[0] == "[correct] task 1"
    assert lines[1].startswith("[not done yet] task 2")
    assert lines[2] == "[not right yet] task 3: expected 3"
    assert lines[3].startswith("[error] task 4: ZeroDivisionError")
    assert is_done(lambda: None) and not is_done(unfinished)


def test_agents_made_records_every_agent_built_in_the_block_and_then_lets_go():
    import gymnasium as gym

    import ddpg_tf
    from ddpg_tf.agent import DDPGAgent

    original = DDPGAgent.__init__
    with agents_made() as made:
        direct = DDPGAgent(3, 1, 2.0, hidden_units=(4,), seed=0, actor_lr=0.05)
        built = ddpg_tf.DDPGAgent.from_env(gym.make("Pendulum-v1"), hidden_units=(4,), seed=1)
    assert made == [direct, built] and made[0].hyperparameters["actor_lr"] == 0.05
    assert DDPGAgent.__init__ is original
    DDPGAgent(3, 1, 2.0, hidden_units=(4,))
    assert len(made) == 2, "an agent built after the block is not recorded"
    with pytest.raises(ValueError), agents_made():
        DDPGAgent(0, 1, 2.0)
    assert DDPGAgent.__init__ is original, "the class is restored when the block raises"


def test_check_turns_common_errors_into_one_sentence_without_escape_codes(capsys):
    def python_min_of_arrays():
        q1, q2 = np.zeros((4, 1)), np.ones((4, 1))
        return min(q1, q2)

    def coloured_keras_error():
        raise ValueError("\x1b[1mInput 0 of layer\x1b[0m is incompatible with the layer:\n  expected axis -1 of input "
                         "shape to have value 3\n\nArguments received by Critic.call():\n  • states=tf.Tensor(...)")

    def broadcast():
        return np.zeros((256, 3)) + np.zeros((256, 2))

    assert not check("task 1", python_min_of_arrays)
    assert not check("task 2", coloured_keras_error)
    assert not check("task 3", broadcast)
    lines = capsys.readouterr().out.splitlines()
    assert len(lines) == 3 and not any("\x1b" in line for line in lines)
    assert lines[0].startswith("[error] task 1: an `if`, `and`/`or`, or Python's `min()`/`max()`")
    assert "np.minimum" in lines[0] and "in python_min_of_arrays" in lines[0] and "min(q1, q2)" in lines[0]
    assert "a shape error" in lines[1] and "Arguments received" not in lines[1]
    assert "a shape error" in lines[2] and "(256,3) (256,2)" in lines[2] and "in broadcast" in lines[2]


def test_shapes_in_reads_numpy_and_tensorflow_shape_errors():
    assert shapes_in(ValueError("operands could not be broadcast together with shapes (256,3) (256,2) ")) == {
        (256, 3), (256, 2)}  # fmt: skip
    assert shapes_in(ValueError("Incompatible shapes: [256,3] vs. [256,2] [Op:AddV2]")) == {(256, 3), (256, 2)}


def test_name_the_mistake_returns_the_hint_of_the_variant_matched():
    variants = {"the larger one": np.array([2.0, 3.0]), "the first one": np.array([1.0, 3.0])}
    assert name_the_mistake(np.array([1.0, 3.0 + 1e-7]), variants) == "the first one"
    assert name_the_mistake(np.array([1.0, 2.0]), variants) is None
    assert name_the_mistake(np.array([[1.0, 3.0]]), variants) is None, "a different shape matches nothing"


def test_needs_numpy_says_how_to_convert_a_tensor():
    import tensorflow as tf

    assert needs_numpy(np.zeros(2), "x") is not None
    with pytest.raises(AssertionError, match=r"x should be a numpy array, got EagerTensor: call \.numpy\(\)"):
        needs_numpy(tf.zeros(2), "x")


def test_check_agents_differ_from_their_targets_and_keep_their_bounds():
    agent = perturb_targets(fill(check_agent(3, 2, [2.0, 1.0], [-2.0, 0.0], hidden_units=(8,), seed=0,
                                             twin_critics=True)))  # fmt: skip
    states, actions, rewards, next_states, dones = stored(agent)
    assert states.shape == (64, 3) and rewards.shape == dones.shape == (64, 1) and dones.sum() == 8
    assert np.all((actions >= [-2.0, 0.0]) & (actions <= [2.0, 1.0]))
    assert not np.allclose(agent.actor(states), agent.target_actor(states), atol=1e-3)
    for online, target in [(agent.critic, agent.target_critic), (agent.critic_2, agent.target_critic_2)]:
        assert not np.allclose(online(states, actions), target(states, actions), atol=1e-3)


def test_runs_recorded_keeps_every_reset_seed_and_action_and_then_lets_go():
    import gymnasium as gym

    original = gym.make
    with runs_recorded() as run:
        env = gym.make("Pendulum-v1")
        agent = check_agent(env=env, hidden_units=(4,), seed=0)
        env.reset(seed=5)
        for _ in range(3):
            state, *_ = env.step(np.array([0.5], np.float32))
            agent.buffer.add(state, [0.5], 0.0, state, False)
        env.reset(seed=7)
        env.step(np.array([-1.0], np.float32))
    assert gym.make is original and run.agents == [agent]
    assert [(e.seed, e.length, e.trained) for e in run.episodes] == [(5, 3, True), (7, 1, False)]
    assert run.tests() == [run.episodes[1]] and run.training() == [run.episodes[0]]
    assert np.allclose(run.episodes[1].actions, [[-1.0]]) and len(run.episodes[1].states) == 2
    assert env.spec.max_episode_steps == 200, "the wrapper passes the environment's own spec through"


def test_settings_of_reads_a_list_given_as_hidden_units_as_its_tuple():
    """A learner may pass hidden_units=[8]; the agent keeps it as given, and a check asking for (8,) accepts it."""
    from ddpg_tf import DDPGAgent

    agent = DDPGAgent(3, 1, 2.0, hidden_units=[8], noise_stddev=0.5)
    assert agent.hyperparameters["hidden_units"] == [8]
    assert settings_of(agent, ["hidden_units", "noise_stddev"]) == {"hidden_units": (8,), "noise_stddev": 0.5}
