"""Resumable training: checkpoints written atomically, a killed run continued, damage reported."""

import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest

from ddpg_tf import DDPGAgent, train
from ddpg_tf.checkpoints import load_checkpoint, save_checkpoint

ROOT = Path(__file__).resolve().parent.parent


def small_agent(env):
    return DDPGAgent.from_env(env, hidden_units=(16, 16), seed=0)


def test_resume_continues_from_the_checkpoint(tmp_path, countdown_env):
    env = countdown_env(terminate_after=20)
    agent = small_agent(env)
    first = train(agent, env, num_episodes=4, batch_size=16, seed=0, verbose=False,
                  checkpoint_dir=tmp_path, checkpoint_every=2)  # fmt: skip
    resumed_agent = small_agent(env)  # a fresh process would start from a fresh agent
    history = train(resumed_agent, env, num_episodes=7, batch_size=16, verbose=False,
                    checkpoint_dir=tmp_path, checkpoint_every=2, resume=True)  # fmt: skip
    assert history[:4] == first and len(history) == 7
    assert json.loads((tmp_path / "latest" / "progress.json").read_text())["rewards"] == history
    assert resumed_agent.buffer.size() == 7 * 20


def test_checkpoint_restores_the_agent_exactly(tmp_path, countdown_env):
    env = countdown_env(terminate_after=20)
    agent = small_agent(env)
    train(agent, env, num_episodes=3, batch_size=16, seed=0, verbose=False, checkpoint_dir=tmp_path)
    restored = small_agent(env)
    restored.actor.set_weights([w + 1 for w in restored.actor.get_weights()])
    assert load_checkpoint(restored, tmp_path)["total_steps"] == 60
    for a, b in zip(agent.actor.get_weights(), restored.actor.get_weights()):
        np.testing.assert_array_equal(a, b)
    assert agent.update(16) == restored.update(16)


def test_no_checkpoint_yet_and_bad_arguments(tmp_path, countdown_env):
    env = countdown_env()
    assert load_checkpoint(small_agent(env), tmp_path) is None
    with pytest.raises(ValueError, match="needs the checkpoint_dir"):
        train(small_agent(env), env, num_episodes=1, resume=True)


def test_a_crash_between_the_renames_keeps_the_previous_checkpoint(tmp_path, countdown_env):
    env = countdown_env()
    agent = small_agent(env)
    save_checkpoint(agent, tmp_path, {"rewards": [1.0], "total_steps": 5})
    os.replace(tmp_path / "latest", tmp_path / ".old-123")  # as if killed after the first rename
    assert load_checkpoint(small_agent(env), tmp_path)["rewards"] == [1.0]


@pytest.mark.parametrize("damage", ["progress", "weights", "missing_agent"])
def test_damaged_checkpoint_is_a_clear_error(tmp_path, countdown_env, damage):
    env = countdown_env()
    latest = save_checkpoint(small_agent(env), tmp_path, {"rewards": [], "total_steps": 0})
    if damage == "progress":
        (latest / "progress.json").write_text('{"format": "ddpg_tf-checkpoint", "rew')
    elif damage == "weights":
        data = (latest / "agent" / "weights.npz").read_bytes()
        (latest / "agent" / "weights.npz").write_bytes(data[: len(data) // 2])  # a partial write
    else:
        (latest / "agent" / "config.json").unlink()
    with pytest.raises(ValueError, match="checkpoint in .* (is damaged or partial|cannot be restored)"):
        load_checkpoint(small_agent(env), tmp_path)


def test_a_killed_training_process_resumes_and_loses_no_finished_episode(tmp_path, capsys):
    out = tmp_path / "run"
    command = [sys.executable, "-m", "ddpg_tf", "train", "--episodes", "20", "--max-steps", "60", "--seed", "0",
               "--checkpoint-every", "1", "--test-episodes", "0", "--hidden-units", "32", "32",
               "--out", str(out)]  # fmt: skip
    progress_file = out / "checkpoint" / "latest" / "progress.json"
    process = subprocess.Popen(command, cwd=ROOT, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    deadline = time.time() + 240
    while time.time() < deadline and process.poll() is None:
        if progress_file.is_file() and len(json.loads(progress_file.read_text())["rewards"]) >= 3:
            break
        time.sleep(0.2)
    assert process.poll() is None, "training finished before it could be killed"
    process.send_signal(signal.SIGKILL)
    process.wait()
    done_before = json.loads(progress_file.read_text())["rewards"]
    assert 3 <= len(done_before) < 20

    # Resumed by the train command's main in this process: the killed run above was the fresh interpreter.
    from ddpg_tf.experiments.cli import main

    main(command[3:] + ["--resume"])
    assert f"{len(done_before)} episodes done" in capsys.readouterr().out
    rewards = json.loads((out / "results.json").read_text())["train_rewards"]
    assert len(rewards) == 20 and rewards[: len(done_before)] == done_before


def test_ctrl_c_saves_the_finished_episodes(tmp_path):
    out = tmp_path / "run"
    command = [sys.executable, "-m", "ddpg_tf", "train", "--episodes", "60", "--max-steps", "60", "--seed", "0",
               "--checkpoint-every", "1000", "--test-episodes", "0", "--hidden-units", "32", "32",
               "--out", str(out)]  # fmt: skip
    # A shell that starts the test run in the background (`make test &`) hands every child
    # SIGINT ignored, and Python then keeps ignoring it (no KeyboardInterrupt): the run
    # would finish normally. The CLI's child gets the default disposition back, as it has
    # when a user presses Ctrl-C in a terminal. Signalled after episode 10, once the
    # update is compiled.
    process = subprocess.Popen(command, cwd=ROOT, stdout=subprocess.PIPE, stderr=subprocess.DEVNULL, text=True,
                               preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL))  # fmt: skip
    for line in process.stdout:
        if line.startswith("Episode 10,"):
            break
    time.sleep(0.5)
    process.send_signal(signal.SIGINT)
    remaining, _ = process.communicate(timeout=120)
    assert process.returncode != 0 and "Interrupted:" in remaining
    rewards = json.loads((out / "checkpoint" / "latest" / "progress.json").read_text())["rewards"]
    assert 11 <= len(rewards) < 60  # only the interrupt wrote it: checkpoint_every is 1000
