"""The one-at-a-time hyperparameter sweep: trials, records, summary, plot and command line."""

import json

import numpy as np
import pytest

from ddpg_tf.experiments.sweep import evaluate_config, plot_sweep, summarise, sweep, sweep_trials

TINY = {"episodes": 1, "test_episodes": 1, "update_every": 50}  # it updates from step 100 on


def test_trials_vary_one_hyperparameter_at_a_time_over_every_seed():
    trials = sweep_trials({"tau": [0.001, 0.01], "actor_lr": [1e-4]}, seeds=[0, 1])
    assert trials == [
        {"parameter": "tau", "value": 0.001, "seed": 0}, {"parameter": "tau", "value": 0.001, "seed": 1},
        {"parameter": "tau", "value": 0.01, "seed": 0}, {"parameter": "tau", "value": 0.01, "seed": 1},
        {"parameter": "actor_lr", "value": 1e-4, "seed": 0}, {"parameter": "actor_lr", "value": 1e-4, "seed": 1},
    ]  # fmt: skip


@pytest.mark.parametrize(
    ("values", "seeds", "message"),
    [({"learning_rate": [1e-3]}, [0], "not a DDPGAgent hyperparameter"), ({"tau": []}, [0], "no values"),
     ({}, [0], "values is empty"), ({"tau": [0.01]}, [], "seeds is empty")],
)  # fmt: skip
def test_bad_sweeps_are_refused_before_anything_trains(values, seeds, message):
    with pytest.raises(ValueError, match=message):
        sweep_trials(values, seeds)


def test_the_changed_hyperparameter_reaches_the_agent_and_changes_the_result():
    small = {"hidden_units": (16, 16)}  # the plumbing, not the networks' size, is tested
    slow = evaluate_config({"actor_lr": 1e-6, "critic_lr": 1e-6, **small}, seed=0, **TINY)
    default = evaluate_config(small, seed=0, **TINY)
    again = evaluate_config(small, seed=0, **TINY)
    assert default == {**again, "train_seconds": default["train_seconds"]}  # a seed gives one result
    assert slow["final_return"] != default["final_return"]


def test_sweep_records_and_summary():
    records = sweep({"tau": [0.005, 0.05]}, seeds=[0, 1], verbose=False, **TINY)
    assert [(r["value"], r["seed"]) for r in records] == [(0.005, 0), (0.005, 1), (0.05, 0), (0.05, 1)]
    assert all(np.isfinite(r["final_return"]) and len(r["train_rewards"]) == 1 for r in records)
    rows = summarise(records)
    assert [(row["value"], row["seeds"]) for row in rows] == [(0.005, 2), (0.05, 2)]
    first = [r["final_return"] for r in records[:2]]
    assert rows[0]["mean"] == pytest.approx(np.mean(first)) and rows[0]["std"] == pytest.approx(np.std(first))
    figure = plot_sweep(records)
    (axes,) = figure.axes
    assert axes.get_xlabel() == "tau" and axes.get_ylabel() == "Final test return"


def test_command_line_sweep_writes_records_and_plot(tmp_path, capsys):
    """The sweep command's main, in this process (``python -m ddpg_tf`` itself runs in test_training.py's
    and test_checkpoints.py's subprocesses: a process of its own here only added TensorFlow's import)."""
    from ddpg_tf.experiments.cli import main

    out = tmp_path / "sweep"
    main(["sweep", "--param", "noise_stddev=0.1,0.3", "--seeds", "0", "--episodes", "1", "--test-episodes", "1",
          "--out", str(out)])  # fmt: skip
    printed = capsys.readouterr().out
    assert "| noise_stddev | 0.1 |" in printed and "| noise_stddev | 0.3 |" in printed
    saved = json.loads((out / "sweep.json").read_text())
    assert [r["value"] for r in saved["records"]] == [0.1, 0.3] and (out / "sweep.png").is_file()


def test_command_line_sweep_refuses_a_parameter_without_values(capsys):
    from ddpg_tf.experiments.cli import main

    with pytest.raises(SystemExit) as exit_status:
        main(["sweep", "--param", "tau"])
    assert exit_status.value.code == 2 and "expected NAME=V1,V2" in capsys.readouterr().err


def test_a_sweep_on_workers_gives_each_trial_its_record_in_order():
    """``workers=2``: the settings run side by side (one thread each), and every trial keeps its place."""
    values = {"hidden_units": [(8, 8), (16, 8)]}  # small networks: this tests the plumbing, not learning
    side_by_side = sweep(values, [0], verbose=False, workers=2, **TINY)  # tests/test_runner.py: same numbers
    assert [r["value"] for r in side_by_side] == [(8, 8), (16, 8)]  # as in any order of workers
    assert side_by_side[0]["train_rewards"] != side_by_side[1]["train_rewards"]
    assert {r["threads"] for r in side_by_side} == {1}
