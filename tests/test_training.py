import json
import re
import subprocess
import sys

import gymnasium as gym
import numpy as np

from ddpg_tf import DDPGAgent, moving_average, plot_rewards, test_agent, train

ROOT = __import__("pathlib").Path(__file__).resolve().parent.parent


def test_progress_line_every_ten_episodes(capsys, countdown_env):
    env = countdown_env(terminate_after=3)
    history = train(DDPGAgent.from_env(env, hidden_units=(8,), seed=0), env, num_episodes=21, seed=0)
    lines = capsys.readouterr().out.splitlines()
    assert len(history) == 21
    assert [line.split(",")[0] for line in lines] == ["Episode 0", "Episode 10", "Episode 20"]
    assert all(re.fullmatch(r"Episode \d+, Avg Reward: -?\d+\.\d\d", line) for line in lines)
    assert lines[1].endswith(f"{np.mean(history[1:11]):.2f}")  # the average of the last ten


def test_test_agent_prints_and_returns_noise_free_rewards(capsys):
    env = gym.make("Pendulum-v1")
    agent = DDPGAgent.from_env(env, hidden_units=(8,), seed=0)
    rewards = test_agent(agent, env, episodes=2, max_steps=20, seed=3)
    lines = capsys.readouterr().out.splitlines()
    assert [line.split(",")[0] for line in lines] == ["Test Episode 1", "Test Episode 2"]
    assert lines[0] == f"Test Episode 1, Total Reward: {rewards[0]:.2f}"
    assert rewards == test_agent(agent, env, episodes=2, max_steps=20, seed=3, verbose=False)


def test_update_every_does_the_same_number_of_updates(countdown_env):
    env = countdown_env(terminate_after=10)
    counts = {}
    for n in (1, 5):
        agent = DDPGAgent.from_env(env, hidden_units=(8,), seed=0)
        train(agent, env, num_episodes=10, batch_size=16, update_every=n, verbose=False)
        counts[n] = int(agent.critic_optimizer.iterations.numpy())
    # 100 env steps; updates start once 16 transitions are stored
    assert counts[1] == 100 - 15
    assert counts[5] == 85  # 17 calls of 5 steps, from step 20 on (steps 16-19 fall inside the first block)


def test_plot_rewards_draws_the_tutorial_figure(tmp_path):
    figure = plot_rewards([-1500.0, -1200.0, -800.0], tmp_path / "ddpg_training.png")
    axes = figure.axes[0]
    assert axes.get_title() == "DDPG Training on Pendulum-v1"
    assert (axes.get_xlabel(), axes.get_ylabel()) == ("Episode", "Total Reward")
    assert (tmp_path / "ddpg_training.png").stat().st_size > 1000


def test_moving_average_matches_the_progress_line():
    values = np.arange(25.0)
    np.testing.assert_allclose(moving_average(values, 10)[[0, 9, 24]], [0.0, 4.5, np.mean(values[15:25])])


def test_short_pendulum_run_learns():
    """30 episodes with the tutorial's settings: the pendulum goes from flailing to balancing."""
    env = gym.make("Pendulum-v1")
    agent = DDPGAgent.from_env(env, seed=0)
    history = train(agent, env, num_episodes=30, seed=0, verbose=False)
    test_rewards = test_agent(agent, env, episodes=5, seed=100, verbose=False)
    assert np.mean(history[-5:]) > np.mean(history[:5]) + 500
    assert np.mean(test_rewards) > -400  # untrained, noise-free: about -1200 here


def test_command_line_trains_saves_and_tests(tmp_path):
    out = tmp_path / "run"
    command = [sys.executable, "-m", "ddpg_tf", "train", "--episodes", "2", "--max-steps", "40",
               "--test-episodes", "1", "--seed", "0", "--out", str(out)]  # fmt: skip
    result = subprocess.run(command, cwd=ROOT, capture_output=True, text=True, timeout=300)
    assert result.returncode == 0, result.stderr
    assert "Episode 0, Avg Reward:" in result.stdout and "Test Episode 1, Total Reward:" in result.stdout
    assert (out / "ddpg_training.png").is_file() and (out / "agent" / "config.json").is_file()
    summary = json.loads((out / "results.json").read_text())
    assert len(summary["train_rewards"]) == 2 and len(summary["test_rewards"]) == 1

    tested = subprocess.run([sys.executable, "-m", "ddpg_tf", "test", str(out / "agent"), "--episodes", "1",
                             "--max-steps", "40"], cwd=ROOT, capture_output=True, text=True, timeout=300)  # fmt: skip
    assert tested.returncode == 0, tested.stderr
    assert tested.stdout.startswith("Test Episode 1, Total Reward:")


def test_command_line_help():
    result = subprocess.run([sys.executable, "-m", "ddpg_tf", "train", "--help"], cwd=ROOT,
                            capture_output=True, text=True, timeout=120)  # fmt: skip
    assert result.returncode == 0 and "--episodes" in result.stdout and "--seed" in result.stdout


def test_command_line_episode_limit_defaults_to_the_environments_time_limit():
    from ddpg_tf.cli import _episode_limit

    assert _episode_limit(gym.make("Pendulum-v1"), None) == 200  # the tutorial's max_steps
    assert _episode_limit(gym.make("LunarLander-v3", continuous=True), None) == 1000
    assert _episode_limit(gym.make("Pendulum-v1"), 50) == 50
