"""benchmarks/zoo_agent.py reads what a trained agent of rl-trained-agents left, and nothing runs it unasked."""

import json
import sys
import zipfile
from pathlib import Path

import numpy as np
import pytest

sys.path.insert(0, str(Path(__file__).resolve().parent.parent / "benchmarks"))
import zoo_agent  # noqa: E402


def test_the_zoos_task_names_map_to_ours():
    assert zoo_agent.task_of("LunarLanderContinuous-v2") == "LunarLanderContinuous"
    assert zoo_agent.task_of("Pendulum-v0") == "Pendulum"
    with pytest.raises(ValueError, match="HalfCheetahBulletEnv-v0"):
        zoo_agent.task_of("HalfCheetahBulletEnv-v0")


def test_a_folder_without_its_model_gives_the_training_record_only(tmp_path):
    folder = tmp_path / "ddpg" / "LunarLanderContinuous-v2_1"
    (folder / "LunarLanderContinuous-v2").mkdir(parents=True)
    (folder / "LunarLanderContinuous-v2" / "config.yml").write_text("gamma: 0.98\n")
    np.savez(folder / "evaluations.npz", timesteps=np.array([10_000, 20_000]),
             results=np.array([[1.0, 3.0], [10.0, 30.0]]), ep_lengths=np.ones((2, 2)))  # fmt: skip
    (folder / "0.monitor.csv").write_text('#{"t_start": 1614710446.5, "env_id": "LunarLanderContinuous-v2"}\n'
                                          "r,l,t\n-247.5,93,0.36\n12.0,1000,1.5\n")  # fmt: skip
    (folder / "LunarLanderContinuous-v2.zip").write_text("version https://git-lfs.github.com/spec/v1\n")  # a pointer
    result = zoo_agent.examine(folder)
    assert (result["algorithm"], result["task"], result["zoo_env_id"]) == ("ddpg", "LunarLanderContinuous",
                                                                           "LunarLanderContinuous-v2")
    assert result["evaluations"] == [{"steps": 10_000, "episodes": 2, "mean": 2.0},
                                     {"steps": 20_000, "episodes": 2, "mean": 20.0}]  # fmt: skip
    assert result["monitor"]["episodes"] == 2 and result["monitor"]["returns"] == [-247.5, 12.0]
    assert result["monitor"]["lengths"] == [93, 1000] and result["config"] == "gamma: 0.98\n"
    assert result["tests"] == {} and "saved_training" not in result


def test_the_saved_training_is_read_without_unpickling(tmp_path):
    data = {"num_timesteps": 300_131, "_episode_num": 881, "_n_updates": 290_148, "seed": 7, "batch_size": 100,
            "tau": 0.005, "gamma": 0.98, "remove_time_limit_termination": False, "policy_delay": 1,
            "target_noise_clip": 0.0, "action_noise": {":serialized:": "not base64 pickle at all"}}  # fmt: skip
    path = tmp_path / "model.zip"
    with zipfile.ZipFile(path, "w") as archive:
        archive.writestr("data", json.dumps(data))
        archive.writestr("_stable_baselines3_version", "1.0rc0")
    saved = zoo_agent.saved_training(path)
    assert saved["stable_baselines3"] == "1.0rc0" and saved["remove_time_limit_termination"] is False
    assert (saved["num_timesteps"], saved["episodes"], saved["gradient_steps"]) == (300_131, 881, 290_148)


def test_the_table_sets_stable_baselines3s_runs_beside_the_zoos(tmp_path):
    """Each SB3 run of the preset gets its row: its training, its late evaluations, its test, its handling of
    cut-offs; a TD3 preset gets none (sb3_zoo.py runs DDPG only)."""
    results, published, sb3 = tmp_path / "zoo", tmp_path / "ours", tmp_path / "sb3"
    for folder in (results, published, sb3):
        folder.mkdir()
    for algorithm in ("ddpg", "td3"):
        (results / f"{algorithm}-LunarLanderContinuous.json").write_text(json.dumps({
            "algorithm": algorithm, "task": "LunarLanderContinuous", "tests": {},
            "evaluations": [{"steps": 300_000, "episodes": 10, "mean": 150.0}],
            "monitor": {"returns": [100.0, 250.0], "lengths": [1000, 300]}}))  # fmt: skip
    for seed, handle, run in ((0, False, "sb3-ddpg-LunarLanderContinuous+terminal-timeouts"),
                              (1, True, "sb3-ddpg-LunarLanderContinuous")):  # fmt: skip
        (sb3 / f"run{seed}.json").write_text(json.dumps({
            "run": run, "preset": "zoo-ddpg-LunarLanderContinuous", "seed": seed,
            "sb3_settings": {"replay_buffer_kwargs": {"handle_timeout_termination": handle}},
            "machine": {"stable_baselines3": "2.9.2"}, "env_id": "LunarLander-v3", "total_steps": 300_000,
            "train_rewards": [-100.0, 210.0, 230.0], "curve_steps": [1000, 1300, 1500],
            "evaluations": [{"steps": 150_000, "mean": -50.0, "returns": [-50.0] * 5},
                            {"steps": 290_000, "mean": 200.0, "returns": [200.0] * 5}],
            "test_rewards": [100.0, 300.0]}))  # fmt: skip
    rows = [line for line in zoo_agent.table(results, published, sb3).splitlines() if "SB3 2.9.2" in line]
    assert rows == [  # by run name, then seed: bootstrapped first, as sb3_zoo.py's table
        "| zoo-ddpg-LunarLanderContinuous | SB3 2.9.2 seed 1 (5 episodes an evaluation) | "
        "113.3, 2 at 200 or more | 1 of 3, 1 | 200.0 (200.0 to 200.0), 1 | 200.0 | 200.0 ± 100.0 (2), LunarLander-v3 |",
        "| zoo-ddpg-LunarLanderContinuous | SB3 2.9.2 seed 0 (cut-offs terminal) (5 episodes an evaluation) | "
        "113.3, 2 at 200 or more | 1 of 3, 1 | 200.0 (200.0 to 200.0), 1 | 200.0 | 200.0 ± 100.0 (2), LunarLander-v3 |",
    ]
