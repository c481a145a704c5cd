"""train(eval_every=N): noise-free evaluation episodes during training, apart from the training run."""

import gymnasium as gym
import numpy as np
import pytest
from test_tensorboard import scalars

from ddpg_tf import DDPGAgent, plot_rewards, test_agent, train
from ddpg_tf.training import History


def run(**options):
    env = gym.make("Pendulum-v1")
    agent = DDPGAgent.from_env(env, hidden_units=(32, 32), seed=0)
    history = train(agent, env, num_episodes=4, max_steps=50, batch_size=32, seed=0, verbose=False, **options)
    return agent, history


def test_evaluating_does_not_change_the_training_run():
    _, plain = run()
    _, evaluated = run(eval_every=2, eval_episodes=2)
    assert list(evaluated) == list(plain) and isinstance(evaluated, History)
    assert [(r["episode"], r["steps"], len(r["returns"])) for r in evaluated.evaluations] == [(1, 100, 2), (3, 200, 2)]
    assert plain.evaluations == []


def test_evaluation_episodes_are_noise_free_and_on_their_own_start_states():
    agent, history = run(eval_every=4, eval_episodes=3, eval_seed=123)
    last = history.evaluations[-1]
    # the last evaluation ran on the final agent: replaying it without noise gives the same returns
    assert last["returns"] == test_agent(agent, gym.make("Pendulum-v1"), 3, seed=123, verbose=False)
    assert last["mean"] == pytest.approx(np.mean(last["returns"]))
    noisy = []
    env = gym.make("Pendulum-v1")
    for i in range(3):
        state, _ = env.reset(seed=123 + i)
        total = 0.0
        for _ in range(200):
            state, reward, terminated, truncated, _ = env.step(agent.get_action(state, add_noise=True))
            total += reward
        noisy.append(total)
    assert noisy != last["returns"]  # so the equality above is not one that noise would also give


def test_evaluations_go_to_tensorboard_and_the_plot(tmp_path):
    _, history = run(eval_every=2, eval_episodes=1, logdir=tmp_path / "logs")
    logged = scalars(tmp_path / "logs")
    assert [step for step, _ in logged["eval/return"]] == [1, 3]
    np.testing.assert_allclose([v for _, v in logged["eval/return"]], [r["mean"] for r in history.evaluations],
                               rtol=1e-5)  # fmt: skip
    figure = plot_rewards(history, None)
    labels = [line.get_label() for line in figure.axes[0].get_lines()]
    assert "noise-free evaluation: mean of 1" in labels
    np.testing.assert_array_equal(figure.axes[0].get_lines()[-1].get_xdata(), [1, 3])


def test_evaluations_survive_a_resumed_run(tmp_path):
    env = gym.make("Pendulum-v1")
    agent = DDPGAgent.from_env(env, hidden_units=(16,), seed=0)
    train(agent, env, 2, 30, 16, seed=0, verbose=False, eval_every=1, eval_episodes=1, checkpoint_dir=tmp_path,
          checkpoint_every=1)  # fmt: skip
    resumed = train(DDPGAgent.from_env(env, hidden_units=(16,), seed=0), env, 3, 30, 16, seed=0, verbose=False,
                    eval_every=1, eval_episodes=1, checkpoint_dir=tmp_path, resume=True)  # fmt: skip
    assert [r["episode"] for r in resumed.evaluations] == [0, 1, 2]


def test_bad_evaluation_settings_are_refused():
    with pytest.raises(ValueError, match="eval_every"):
        run(eval_every=0)


def test_train_and_test_measures_evaluations_and_bias_without_changing_the_run():
    from ddpg_tf.analysis.evaluation import train_and_test

    settings = dict(hyperparameters={"hidden_units": (32, 32)}, episodes=4, test_episodes=2, batch_size=32)
    plain = train_and_test("Pendulum-v1", 3, **settings)
    measured = train_and_test("Pendulum-v1", 3, eval_every=2, eval_episodes=2, probe_every=3,
                              probe_seeds=[7, 8], probe_horizon=30, **settings)  # fmt: skip
    assert measured["train_rewards"] == plain["train_rewards"]
    assert measured["test_rewards"] == plain["test_rewards"]
    assert plain["evaluations"] == [] and plain["probes"] == [] and plain["measure_seconds"] == 0
    evaluations = [(e["episode"], e["steps"], len(e["returns"])) for e in measured["evaluations"]]
    assert evaluations == [(1, 400, 2), (3, 800, 2)]
    assert [(p["episode"], len(p["estimates"])) for p in measured["probes"]] == [(2, 2)]
    assert measured["measure_seconds"] > 0
