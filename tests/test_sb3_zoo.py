"""benchmarks/sb3_zoo.py: Stable-Baselines3's DDPG gets the zoo's settings from our presets, and resumes."""

import sys
from pathlib import Path

import pytest

sys.path.insert(0, str(Path(__file__).resolve().parent.parent / "benchmarks"))
import sb3_zoo  # noqa: E402


@pytest.mark.parametrize("task", ["LunarLanderContinuous", "BipedalWalker"])
def test_sb3_gets_the_zoo_v1_settings(task):
    # rl-baselines3-zoo v1.0's hyperparams/ddpg.yml (and its trained agents' config.yml) for both tasks,
    # with SB3 1.0's default batch size, 100 (SB3 2.x's default is 256)
    settings = sb3_zoo.sb3_settings(task, timeouts_as_terminal=False)
    assert settings == {"learning_rate": 1e-3, "buffer_size": 200_000, "learning_starts": 10_000, "batch_size": 100,
                        "tau": 0.005, "gamma": 0.98, "train_freq": (1, "episode"), "gradient_steps": -1,
                        "policy_kwargs": {"net_arch": [400, 300]},
                        "replay_buffer_kwargs": {"handle_timeout_termination": True}}  # fmt: skip
    assert sb3_zoo.sb3_settings(task, True)["replay_buffer_kwargs"] == {"handle_timeout_termination": False}
    assert sb3_zoo.noise_sigma(task) == 0.1
    assert sb3_zoo.run_name(task, True) == f"sb3-ddpg-{task}+terminal-timeouts"


def test_sb3_v1_runs_the_zoos_gym_task():
    job = sb3_zoo.v1_job("LunarLanderContinuous", 3, total_steps=1000)
    assert job["env_id"] == "LunarLanderContinuous-v2"  # gym 0.18's, as the zoo ran it
    assert "replay_buffer_kwargs" not in job["settings"]  # SB3 1.0 has no such switch: every done is terminal
    assert (job["test_seed"], job["eval_seed"], job["total_steps"]) == (10_003, 50_003, 1000)
    assert job["run"] == "sb3v1-ddpg-LunarLanderContinuous"


def test_a_resumed_sb3_run_goes_on_from_its_save(tmp_path):
    pytest.importorskip("stable_baselines3")
    small = {"learning_starts": 100, "policy_kwargs": {"net_arch": [8, 8]}, "test_episodes": 2,
             "save_every": 200, "checkpoints": tmp_path}  # fmt: skip
    first = sb3_zoo.run_one("Pendulum", 0, True, total_steps=600, **small)
    assert first["curve_steps"] == [200, 400, 600] and first["resumed_from_steps"] == []
    assert first["sb3_settings"]["replay_buffer_kwargs"] == {"handle_timeout_termination": False}
    resumed = sb3_zoo.run_one("Pendulum", 0, True, total_steps=1000, **small)  # from the save at 400 steps
    assert resumed["resumed_from_steps"] == [400]
    assert resumed["curve_steps"] == [200, 400, 600, 800, 1000]
    assert resumed["train_rewards"][:2] == first["train_rewards"][:2]
    assert len(resumed["test_rewards"]) == 2


def test_the_table_sets_each_side_against_ours_with_rliables_statistics(tmp_path):
    import json

    published, sb3 = tmp_path / "published", tmp_path / "sb3"
    published.mkdir(), sb3.mkdir()

    def ours(seed, mean, terminal=False):
        suffix = "+terminal-timeouts" if terminal else ""
        run = {"preset": "zoo-ddpg-LunarLanderContinuous", "seed": seed, "test_rewards": [mean - 1.0, mean + 1.0],
               "train_settings": {"timeouts_as_terminal": True} if terminal else {}, "train_seconds": 600.0,
               "machine": {"threads": 1}, "resumed_from_episode": 40 if seed == 1 else 0}  # fmt: skip
        (published / f"zoo-ddpg-LunarLanderContinuous{suffix}-seed{seed}.json").write_text(json.dumps(run))

    for seed in range(5):
        ours(seed, 100.0 + seed)
        ours(seed, 200.0 + seed, terminal=True)  # every run above every one of ours: five a side rank them
    for seed in range(2):
        run = {"run": sb3_zoo.run_name("LunarLanderContinuous", True, v1=True), "seed": seed,
               "test_rewards": [300.0], "train_seconds": 3000.0, "resumed_from_steps": [],
               "machine": {"threads": 1, **({"cpu_share": 0.55} if seed == 1 else {"cpu_share": 0.98})}}
        (sb3 / f"{run['run']}-seed{seed}.json").write_text(json.dumps(run))
    rows = {line.split(" | ")[1]: line for line in sb3_zoo.table(published, sb3).splitlines()[2:]}
    assert list(rows) == ["ddpg_tf, cut-offs bootstrapped", "ddpg_tf, cut-offs terminal",
                          "SB3 1.0 on gym 0.18 (terminal)"]
    assert "0: 100.0, 1: 101.0, 2: 102.0, 3: 103.0, 4: 104.0" in rows["ddpg_tf, cut-offs bootstrapped"]
    assert "| seed 1 |" in rows["ddpg_tf, cut-offs bootstrapped"]  # the resumed run is named
    assert "1.00 [1.00, 1.00] | ddpg_tf, cut-offs terminal beats ddpg_tf" in rows["ddpg_tf, cut-offs terminal"]
    assert "too few runs to rank (2 and 5" in rows["SB3 1.0 on gym 0.18 (terminal)"]
    assert "50.0 (1), 50.0 (1; contended: 55 % of its core)" in rows["SB3 1.0 on gym 0.18 (terminal)"]
