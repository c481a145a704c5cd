"""Calls that must do what a user expects (issue: the library without traps).

Each test here failed on the code before the fix it checks.
"""


import gymnasium as gym
import keras
import numpy as np
import pytest

from ddpg_tf import Batch, DDPGAgent, PrioritizedReplayBuffer, ReplayBuffer, record_episode, test_agent, train
from ddpg_tf.experiments.cli import main
from ddpg_tf.hyperparameters import Hyperparameters


# --- 1. prioritized replay's sample() follows the priorities ---
def filled(buffer, n=100):
    for i in range(n):
        buffer.add([float(i), 0.0], [0.0], 0.0, [0.0, 0.0], False)
    return buffer


def test_prioritized_sample_draws_a_high_priority_transition_far_more_often():
    buffer = filled(PrioritizedReplayBuffer(128, 2, 1, seed=0))
    buffer.update_priorities(np.arange(100), np.ones(100))
    buffer.update_priorities([7], [1000.0])  # (1000 / 1) ** 0.6 ~ 63x the others' priority
    draws = np.concatenate([buffer.sample(32)[0][:, 0] for _ in range(50)])
    share = np.mean(draws == 7.0)
    assert share > 0.25, f"transition 7 was drawn in {share:.1%} of samples; uniform would give 1%"


def test_prioritized_batches_unpack_like_the_tutorial_and_come_with_weights_and_indices():
    buffer = filled(PrioritizedReplayBuffer(128, 2, 1, seed=0))
    states, actions, rewards, next_states, dones = buffer.sample(16)  # the tutorial's unpacking
    assert states.shape == (16, 2) and rewards.shape == (16, 1)
    batches, weights, indices = buffer.sample_prioritized(1, 16)
    assert weights.shape == (1, 16, 1) and indices.shape == (1, 16)
    np.testing.assert_array_equal(batches.states[0, :, 0], indices[0].astype(np.float32))  # row i holds state [i, 0]
    assert 0 < weights.min() <= weights.max() <= 1.0
    uniform = filled(ReplayBuffer(128, 2, 1, seed=0)).sample(16)
    assert isinstance(uniform, Batch) and len(uniform) == 5 and uniform.rewards.shape == (16, 1)


def test_uniform_sample_ignores_priorities():
    buffer = filled(PrioritizedReplayBuffer(128, 2, 1, seed=0))
    buffer.update_priorities([7], [1e6])
    draws = np.concatenate([buffer.uniform_sample(32)[0][:, 0] for _ in range(50)])
    assert np.mean(draws == 7.0) < 0.05


# --- 2. episodes run to the environment's own time limit ---
class StepCounter(gym.Wrapper):
    def __init__(self, env):
        super().__init__(env)
        self.steps = 0

    def step(self, action):
        self.steps += 1
        return self.env.step(action)


def test_train_test_and_record_default_to_the_environments_time_limit(tmp_path):
    env = StepCounter(gym.make("Pendulum-v1", max_episode_steps=260))
    agent = DDPGAgent.from_env(env, hidden_units=(8,), seed=0)
    train(agent, env, num_episodes=1, verbose=False, update_every=50)
    assert env.steps == 260, "train cut the episode before the environment's limit"
    env.steps = 0
    test_agent(agent, env, episodes=1, verbose=False)
    assert env.steps == 260
    render = StepCounter(gym.make("Pendulum-v1", max_episode_steps=230, render_mode="rgb_array"))
    record_episode(agent, render, tmp_path / "e.gif", every=10)
    assert render.steps == 230
    pendulum = StepCounter(gym.make("Pendulum-v1"))
    train(agent, pendulum, num_episodes=1, verbose=False, update_every=50)
    assert pendulum.steps == 200  # the tutorial's 200 steps, from Pendulum's own limit
    with pytest.raises(ValueError, match="max_steps"):
        train(agent, pendulum, num_episodes=1, max_steps=0, verbose=False)


# --- 3. keras.utils.set_random_seed reproduces a run without seed= ---
def seeded_run():
    keras.utils.set_random_seed(11)
    env = gym.make("Pendulum-v1")
    agent = DDPGAgent.from_env(env, hidden_units=(16,))  # no seed=
    history = train(agent, env, num_episodes=2, max_steps=50, batch_size=16, seed=4, verbose=False)
    return history, agent.buffer.sample(8)[0], agent.get_action(np.zeros(3, np.float32))


def test_keras_style_global_seeding_makes_a_run_repeat():
    first, second = seeded_run(), seeded_run()
    assert first[0] == second[0], "the training returns differ"
    np.testing.assert_array_equal(first[1], second[1])
    np.testing.assert_array_equal(first[2], second[2])
    draws = []
    for global_seed in (12, 12, 13):
        keras.utils.set_random_seed(global_seed)
        draws.append(DDPGAgent(3, 1, 2.0, hidden_units=(8,)).noise.sample()[0])
    assert draws[0] == draws[1] != draws[2]


def test_standalone_buffer_and_noise_follow_numpy_global_seed():
    from ddpg_tf import GaussianNoise

    draws = []
    for _ in range(2):
        np.random.seed(5)
        buffer = filled(ReplayBuffer(64))
        draws.append((buffer.sample(4)[0][:, 0].tolist(), GaussianNoise(2).sample().tolist()))
    assert draws[0] == draws[1]


# --- 4. the command line: one error line, validated counts, a plain --resume ---
def run_cli(capsys, *argv):
    with pytest.raises(SystemExit) as ended:
        main(list(argv))
    captured = capsys.readouterr()
    return ended.value.code, captured.out, captured.err


@pytest.mark.parametrize(
    ("argv", "expected"),
    [
        (["train", "--env", "CartPole-v1"], "continuous Box action space"),
        (["train", "--env", "NoSuchEnv-v0"], "doesn't exist"),
        (["test", "/nonexistent/agent"], "not a saved DDPGAgent"),
    ],
)
def test_bad_inputs_end_in_one_error_line_and_a_nonzero_exit(capsys, tmp_path, argv, expected):
    code, out, err = run_cli(capsys, *argv, *(["--out", str(tmp_path)] if argv[0] == "train" else []))
    assert code == 1
    lines = err.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("python -m ddpg_tf: error: ") and expected in lines[0], err
    assert "Traceback" not in err


def test_an_agent_that_does_not_fit_the_environment_is_one_error_line(capsys, tmp_path):
    DDPGAgent.from_env(gym.make("MountainCarContinuous-v0"), hidden_units=(8,), seed=0).save(tmp_path / "car")
    code, _, err = run_cli(capsys, "test", str(tmp_path / "car"), "--env", "Pendulum-v1")
    assert code == 1 and err.startswith("python -m ddpg_tf: error: the agent expects states of size 2")


def test_debug_shows_the_traceback(capsys, tmp_path):
    with pytest.raises(ValueError, match="continuous Box"):
        main(["train", "--env", "CartPole-v1", "--debug", "--out", str(tmp_path)])


@pytest.mark.parametrize("count", ["0", "-3", "two"])
def test_counts_are_checked_when_the_command_line_is_read(capsys, count):
    code, _, err = run_cli(capsys, "train", "--episodes", count)
    assert code == 2 and "argument --episodes" in err


def test_resume_without_a_checkpoint_says_it_starts_a_new_run(capsys, tmp_path):
    main(["train", "--episodes", "1", "--max-steps", "5", "--test-episodes", "0", "--no-gif", "--resume",
          "--hidden-units", "8", "--out", str(tmp_path)])  # fmt: skip
    out = capsys.readouterr().out
    assert f"--resume: no checkpoint in {tmp_path / 'checkpoint'}, so this is a new run" in out
    assert (tmp_path / "checkpoint" / "latest").is_dir()  # and it checkpoints, so a second --resume continues
    main(["train", "--episodes", "2", "--max-steps", "5", "--test-episodes", "0", "--no-gif", "--resume",
          "--hidden-units", "8", "--out", str(tmp_path)])  # fmt: skip
    assert "1 episodes done" in capsys.readouterr().out


# --- 5. hyperparameters from one definition ---
def test_train_help_lists_every_hyperparameter_with_its_default(capsys, monkeypatch):
    monkeypatch.setenv("COLUMNS", "400")  # argparse wraps the help at the terminal's width
    with pytest.raises(SystemExit) as exit_status:
        main(["train", "--help"])
    assert exit_status.value.code == 0
    lines: dict[str, str] = {}  # each option's whole entry, its wrapped help lines joined
    flag = None
    for line in capsys.readouterr().out.splitlines():
        if line.startswith("  -"):
            flag = line.split()[0].split(",")[0]
            lines[flag] = line
        elif flag is not None and line.startswith("      "):
            lines[flag] += " " + line.strip()
        else:
            flag = None
    for name, default in Hyperparameters.defaults().items():
        if name == "seed":
            assert "--seed" in lines and "--episodes" in lines  # the run's own options too
            continue
        flag = "--" + name.replace("_", "-")
        shown = " ".join(map(str, default)) if isinstance(default, tuple) else str(default)
        assert flag in lines and f"(default: {shown})" in lines[flag], f"{flag} is missing or lacks its default"


def test_command_line_hyperparameters_reach_the_agent(capsys, tmp_path):
    main(["train", "--episodes", "1", "--max-steps", "5", "--test-episodes", "0", "--no-gif", "--hidden-units", "8",
          "4", "--noise-type", "ou", "--actor-lr", "0.0003", "--layer-norm", "--out", str(tmp_path)])  # fmt: skip
    loaded = DDPGAgent.load(tmp_path / "agent")
    assert loaded.hyperparameters["hidden_units"] == [8, 4] and loaded.hyperparameters["noise_type"] == "ou"
    assert loaded.hyperparameters["actor_lr"] == 0.0003 and loaded.hyperparameters["layer_norm"] is True


def test_the_agent_the_saved_config_and_the_sweep_share_one_list_of_names():
    from ddpg_tf.experiments.sweep import sweep_trials

    agent = DDPGAgent(3, 1, 2.0, hidden_units=(8,))
    assert set(agent.hyperparameters) == set(Hyperparameters.names())
    sweep_trials({name: [Hyperparameters.defaults()[name]] for name in Hyperparameters.names() if name != "seed"},
                 [0])  # fmt: skip
    with pytest.raises(ValueError, match="unknown hyperparameter.*learning_rate"):
        DDPGAgent(3, 1, 2.0, learning_rate=0.1)
    with pytest.raises(ValueError, match="tau must be in"):
        DDPGAgent(3, 1, 2.0, tau=0.0)


def test_the_sweep_runs_each_distinct_setting_once(monkeypatch):
    from ddpg_tf.experiments import sweep as sweep_module

    calls = []

    def fake(hyperparameters, seed, **settings):
        calls.append((dict(hyperparameters), seed))
        return {"final_return": -float(len(calls)), "train_rewards": [], "train_seconds": 0.0}

    monkeypatch.setattr(sweep_module, "evaluate_config", fake)
    records = sweep_module.sweep({"tau": [0.001, 0.005], "actor_lr": [0.001, 0.01]}, seeds=[0, 1], verbose=False)
    assert len(records) == 8
    assert sorted(map(repr, calls)) == sorted(map(repr, [({"tau": 0.001}, 0), ({"tau": 0.001}, 1), ({"tau": 0.005}, 0),
                                                         ({"tau": 0.005}, 1), ({"actor_lr": 0.01}, 0),
                                                         ({"actor_lr": 0.01}, 1)]))  # fmt: skip
    default_tau = [r["final_return"] for r in records if r["parameter"] == "tau" and r["value"] == 0.005]
    default_lr = [r["final_return"] for r in records if r["parameter"] == "actor_lr" and r["value"] == 0.001]
    assert default_tau == default_lr  # the shared default run is recorded under both


# --- the agent's parts ---
def test_numpy_forward_refuses_what_it_cannot_mirror():
    from ddpg_tf.fast import numpy_forward

    agent = DDPGAgent(3, 1, 2.0, hidden_units=(8,))
    agent.actor.blocks[0][0].activation = keras.activations.tanh
    with pytest.raises(TypeError, match="activation tanh"):
        numpy_forward(agent.actor)


def test_parameter_noise_owns_its_perturbed_actor_and_is_not_action_noise():
    from ddpg_tf import GaussianNoise, ParameterNoise

    agent = DDPGAgent(3, 1, 2.0, hidden_units=(8,), noise_type="parameter", seed=0)
    assert isinstance(agent.noise, ParameterNoise) and not isinstance(agent.noise, GaussianNoise)
    assert agent.perturbed_actor is agent.noise.perturbed_actor is not None
    assert not hasattr(agent.noise, "sample")
    assert DDPGAgent(3, 1, 2.0, hidden_units=(8,)).perturbed_actor is None


def test_the_critic_keeps_one_block_for_the_state_alone():
    agent = DDPGAgent(3, 1, 2.0, hidden_units=(8, 4), layer_norm=True)
    assert [type(layer).__name__ for layer in agent.critic.state_layers] == [
        "Dense", "LayerNormalization", "Activation"]  # fmt: skip
    assert agent.critic.state_layers[0].kernel.shape == (3, 8)
    assert agent.critic.joint_layers[0].kernel.shape == (9, 4)  # 8 state features + 1 action
