import io
import json
import os
import re
import subprocess
import sys

import gymnasium as gym
import imageio.v2 as imageio
import numpy as np
import pytest
from helpers import with_flipped_actor_loss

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


@pytest.mark.xla  # a long run: XLA's compiled steps repay their compile time
@pytest.mark.parametrize("agent_class, learns", [(DDPGAgent, True), (with_flipped_actor_loss(DDPGAgent), False)],
                         ids=["intact", "broken-update"])  # fmt: skip
def test_short_pendulum_run_learns(agent_class, learns):
    """30 episodes in the tutorial's settings: the pendulum goes from flailing to balancing.

    The networks have 64 and 64 units instead of 400 and 300: the test is about the algorithm
    learning, not capacity, and the run costs a third. The updates come as 10 steps every 10
    environment steps: as many gradient steps as the tutorial's one per step (test_agent.py and
    test_fast_agent.py hold the grouped call to the single steps), with fewer calls. Seeds 1 and
    2 pass too, with margin on both criteria (one per step, too); at 20 episodes seed 0 fails the
    test criterion. The broken update is the check's own mutation test: the same run with the
    actor's gradient reversed must fail both criteria, or they would pass whatever the update did.
    """
    env = gym.make("Pendulum-v1")
    agent = agent_class.from_env(env, seed=0, hidden_units=(64, 64))
    history = train(agent, env, num_episodes=30, seed=0, update_every=10, verbose=False)
    test_rewards = test_agent(agent, env, episodes=5, seed=100, verbose=False)
    assert (np.mean(history[-5:]) > np.mean(history[:5]) + 500) == learns
    assert (np.mean(test_rewards) > -400) == learns  # untrained, noise-free: about -1200 here


def test_command_line_trains_saves_and_tests(tmp_path, capsys):
    out = tmp_path / "run"
    command = [sys.executable, "-m", "ddpg_tf", "train", "--episodes", "2", "--max-steps", "40",
               "--test-episodes", "1", "--seed", "0", "--out", str(out)]  # fmt: skip
    # As on a fresh headless machine: no display, no XDG_RUNTIME_DIR, none of TensorFlow's log settings.
    unset = {"DISPLAY", "WAYLAND_DISPLAY", "XDG_RUNTIME_DIR", "SDL_VIDEODRIVER", "TF_CPP_MIN_LOG_LEVEL",
             "DDPG_TF_STARTUP_LOG"}  # fmt: skip
    env = {name: value for name, value in os.environ.items() if name not in unset}
    result = subprocess.run(command, cwd=ROOT, env=env, capture_output=True, text=True, timeout=300)
    assert result.returncode == 0, result.stderr
    # Nothing that looks like an error: TensorFlow's start-up block, XLA's lines, SDL's complaint while rendering.
    for noise in ("absl::InitializeLog", "oneDNN custom operations", "cpu_feature_guard", "XLA service",
                  "Compiled cluster using XLA", "XDG_RUNTIME_DIR"):  # fmt: skip
        assert noise not in result.stderr, result.stderr
    assert "Episode 0, Avg Reward:" in result.stdout and "Test Episode 1, Total Reward:" in result.stdout
    assert (out / "ddpg_training.png").is_file() and (out / "agent" / "config.json").is_file()
    # Beside the plot: a noise-free episode, every 2nd of its 41 frames (Pillow merges identical ones).
    gif = imageio.mimread(out / "episode.gif")
    assert 10 < len(gif) <= 21 and gif[0].shape[:2] == (500, 500)
    assert "GIF of a noise-free episode" in result.stdout
    summary = json.loads((out / "results.json").read_text())
    assert len(summary["train_rewards"]) == 2 and len(summary["test_rewards"]) == 1

    # The saved agent, tested by the test command's main in this process (the train command above already
    # ran ``python -m ddpg_tf`` in a fresh interpreter; a second one would only add TensorFlow's import).
    from ddpg_tf.experiments.cli import main

    capsys.readouterr()
    main(["test", str(out / "agent"), "--episodes", "1", "--max-steps", "40"])
    assert capsys.readouterr().out.startswith("Test Episode 1, Total Reward:")


def test_episode_limit_defaults_to_the_environments_time_limit():
    from ddpg_tf.episodes import episode_limit

    assert episode_limit(gym.make("Pendulum-v1")) == 200  # the tutorial's max_steps
    assert episode_limit(gym.make("LunarLander-v3", continuous=True), None) == 1000
    assert episode_limit(gym.make("BipedalWalker-v3")) == 1600
    assert episode_limit(gym.make("Pendulum-v1"), 50) == 50


def test_max_total_steps_ends_the_run_after_the_episode_that_reaches_the_budget():
    env = gym.make("Pendulum-v1")
    agent = DDPGAgent.from_env(env, seed=0, hidden_units=(16,))  # the budget's bookkeeping, not the networks
    steps = []
    history = train(agent, env, 100, 50, seed=0, update_every=25, max_total_steps=120, verbose=False,
                    on_episode_end=lambda episode, reward, info: steps.append(info["steps"]))  # fmt: skip
    assert len(history) == 3 and steps == [50, 100, 150]
    with pytest.raises(ValueError, match="max_total_steps"):
        train(agent, env, 1, 10, max_total_steps=0, verbose=False)


def test_progress_bar_goes_to_stderr_and_the_tutorial_lines_stay_on_stdout(capsys):
    env = gym.make("Pendulum-v1")
    agent = DDPGAgent.from_env(env, seed=0, hidden_units=(16,))
    train(agent, env, 3, 20, seed=0, update_every=20, log_every=1, progress=True)
    out, err = capsys.readouterr()
    assert out.splitlines() == [f"Episode {i}, Avg Reward: {line.split(': ')[1]}"
                                for i, line in enumerate(out.splitlines())]  # fmt: skip
    assert len(out.splitlines()) == 3
    assert "3/3" in err and "avg1=" in err and "steps=60" in err  # the window is log_every, as in the lines


def test_progress_bar_is_off_by_default_in_a_log_file(monkeypatch):
    from ddpg_tf.progress import progress_bar_wanted

    monkeypatch.setattr("sys.stderr", io.StringIO())  # not a terminal
    monkeypatch.delitem(sys.modules, "ipykernel", raising=False)
    assert not progress_bar_wanted()
    monkeypatch.setitem(sys.modules, "ipykernel", sys)  # as inside a Jupyter kernel
    assert progress_bar_wanted()


def test_callbacks_see_every_episode_and_the_end_also_after_ctrl_c(countdown_env):
    from ddpg_tf.callbacks import Callback

    class Recorder(Callback):
        def __init__(self):
            self.seen, self.ended = [], None

        def on_episode_end(self, episode, reward, info):
            self.seen.append((episode, reward, info["steps"], len(info["rewards"])))
            if episode == 2 and stop_at_two:
                raise KeyboardInterrupt

        def on_train_end(self, interrupted):
            self.ended = interrupted

    env = countdown_env(terminate_after=4)
    agent = DDPGAgent.from_env(env, hidden_units=(8,), seed=0)
    stop_at_two = False
    recorder = Recorder()
    history = train(agent, env, num_episodes=3, batch_size=4, verbose=False, callbacks=[recorder])
    assert recorder.seen == [(i, history[i], 4 * (i + 1), i + 1) for i in range(3)] and recorder.ended is False
    stop_at_two, recorder = True, Recorder()
    with pytest.raises(KeyboardInterrupt):
        train(agent, env, num_episodes=5, batch_size=4, verbose=False, callbacks=[recorder])
    assert len(recorder.seen) == 3 and recorder.ended is True
